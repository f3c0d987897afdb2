//! The harmonic navigation function against exact Green's functions (disk, annulus, eccentric
//! annulus), its invariants (φ_H = 1 on the boundaries, one minimum, M saddles, symmetry
//! g(x, y) = g(y, x), conformal invariance) and its errors.

mod support;

use conav::C64;
use conav::navigation::testing::{EccentricAnnulus, IdentityMap};
use conav::navigation::{
    CriticalPointParams, FunctionKind, HarmonicFunction, NavigationError, PulledBack,
    check_critical_points,
};
use conav::transform::{Disk, SphereWorld, Transformation};

fn world(disks: &[(f64, f64, f64)]) -> SphereWorld {
    SphereWorld {
        obstacles: disks
            .iter()
            .map(|&(x, y, r)| Disk {
                center: C64::new(x, y),
                radius: r,
            })
            .collect(),
    }
}

/// Deterministic points of the unit disk (a low-discrepancy spiral).
fn points(n: usize) -> impl Iterator<Item = C64> {
    (0..n).map(move |j| {
        let r = ((j as f64 + 0.5) / n as f64).sqrt() * 0.999;
        C64::from_polar(r, 2.399963229728653 * j as f64)
    })
}

/// P(ζ) = (1 − ζ) Π_{k≥1} (1 − ρ^{2k} ζ)(1 − ρ^{2k}/ζ).
fn p_annulus(z: C64, rho: f64) -> C64 {
    let mut p = C64::new(1.0, 0.0) - z;
    let mut q = rho * rho;
    while q > 1e-18 {
        p *= (C64::new(1.0, 0.0) - q * z) * (C64::new(1.0, 0.0) - q / z);
        q *= rho * rho;
    }
    p
}

/// The annulus ρ < |w| < 1: g_A(w, b) = −log| |b| P(w/b) / P(w b̄) | + log|b| log|w| / log ρ.
fn g_annulus(w: C64, b: C64, rho: f64) -> f64 {
    -(b.norm() * p_annulus(w / b, rho) / p_annulus(w * b.conj(), rho))
        .norm()
        .ln()
        + b.norm().ln() * w.norm().ln() / rho.ln()
}

/// P′(ζ)/P(ζ).
fn dlog_p(z: C64, rho: f64) -> C64 {
    let one = C64::new(1.0, 0.0);
    let mut d = -(one - z).inv();
    let mut q = rho * rho;
    while q > 1e-18 {
        d += -q / (one - q * z) + (q / (z * z)) / (one - q / z);
        q *= rho * rho;
    }
    d
}

/// Φ′ with ∇g_A = conj(Φ′): the complex derivative of the annulus Green's function in w.
fn dg_annulus(w: C64, b: C64, rho: f64) -> C64 {
    -(dlog_p(w / b, rho) / b - b.conj() * dlog_p(w * b.conj(), rho))
        + b.norm().ln() / (rho.ln() * w)
}

/// The zero of f in [lo, hi] by bisection (f changes sign there).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if f(mid) * flo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn disk_green_function_is_exact() {
    let empty = world(&[]);
    let mut worst = [0.0f64; 3];
    for goal in [C64::new(0.0, 0.0), C64::new(0.3, 0.2), C64::new(0.0, -0.7)] {
        let h = HarmonicFunction::new(&empty, goal).unwrap();
        for z in points(400).filter(|z| (z - goal).norm() > 0.02) {
            let m = (z - goal) / (1.0 - goal.conj() * z);
            let g = -m.norm().ln();
            let dphi = -1.0 / (z - goal) - goal.conj() / (1.0 - goal.conj() * z);
            let phi = m.norm_sqr();
            worst[0] = worst[0].max((h.green(z) - g).abs());
            worst[1] = worst[1].max((h.green_derivative(z) - dphi).norm() / dphi.norm());
            worst[2] = worst[2].max((h.value(z) - phi).abs());
        }
    }
    eprintln!(
        "exact: disk |Δg| {:.1e} |ΔΦ′|rel {:.1e} |Δφ| {:.1e}",
        worst[0], worst[1], worst[2]
    );
    assert!(
        worst.iter().all(|&e| e < 1e-12),
        "disk: |Δg| {:.2e}, |ΔΦ′|/|Φ′| {:.2e}, |Δφ| {:.2e}",
        worst[0],
        worst[1],
        worst[2]
    );
}

#[test]
fn annulus_green_function_and_saddle_are_exact() {
    let rho = 0.3;
    let b = C64::new(0.55, 0.0);
    let h = HarmonicFunction::new(&world(&[(0.0, 0.0, rho)]), b).unwrap();
    let (mut worst, mut worst_d): (f64, f64) = (0.0, 0.0);
    for w in points(600).filter(|w| w.norm() > rho + 1e-3 && (w - b).norm() > 0.02) {
        worst = worst.max((h.green(w) - g_annulus(w, b, rho)).abs());
        let exact = dg_annulus(w, b, rho);
        worst_d = worst_d.max((h.green_derivative(w) - exact).norm() / exact.norm().max(1.0));
    }
    eprintln!("exact: annulus |Δg| {worst:.1e} |ΔΦ′| {worst_d:.1e}");
    assert!(
        worst < 1e-12 && worst_d < 1e-12,
        "annulus: max |Δg| {worst:.2e}, |ΔΦ′| {worst_d:.2e}"
    );
    let report = check_critical_points(&h, &CriticalPointParams::default());
    assert!(report.ok, "{report:?}");
    assert_eq!(report.saddles.len(), 1, "{:?}", report.saddles);
    let s = report.saddles[0].w;
    // The exact saddle: ∂g_A/∂x = Re Φ′ = 0 on the negative axis. (NAVIGATION-NOTES prints
    // −0.547723638479, 1.7e-7 off; −0.547723808989836 by mpmath. Its g is right.)
    let exact = bisect(|x| dg_annulus(C64::new(x, 0.0), b, rho).re, -0.56, -0.54);
    assert!(
        (exact + 0.547723808989836).abs() < 1e-12,
        "the exact annulus saddle is at {exact:.15}, not −0.547723808989836"
    );
    let (ds, dg) = (
        (s - C64::new(exact, 0.0)).norm(),
        (h.green(s) - 0.001101265654).abs(),
    );
    eprintln!("exact: annulus saddle |Δw| {ds:.1e} |Δg| {dg:.1e}");
    assert!(
        ds < 1e-12 && dg < 1e-12,
        "saddle {s}: |Δw| {ds:.2e}, |Δg| {dg:.2e}"
    );
}

#[test]
fn eccentric_annulus_green_function_saddle_and_harmonic_measure() {
    // |z| < 1, |z − 0.35| > 0.25 is itself a sphere world; M(z) = (z − λ)/(1 − λz) maps it onto
    // the annulus ρ < |w| < 1.
    let exact = EccentricAnnulus::new(0.35, 0.25);
    let (lambda, rho) = (exact.lambda, exact.rho);
    assert!((lambda - 0.377157214735).abs() < 1e-12 && (rho - 0.288020100629).abs() < 1e-12);
    let mobius = |z: C64| (z - lambda) / (1.0 - lambda * z);
    let ecc = world(&[(0.35, 0.0, 0.25)]);
    let goal = C64::new(-0.4, 0.0);
    let h = HarmonicFunction::new(&ecc, goal).unwrap();
    // Φ′_Ω(z) = Φ′_A(M(z)) M′(z), M′(z) = (1 − λ²)/(1 − λz)².
    let dg = |z: C64| {
        dg_annulus(mobius(z), mobius(goal), rho) * (1.0 - lambda * lambda)
            / ((1.0 - lambda * z) * (1.0 - lambda * z))
    };
    let (mut worst, mut worst_d): (f64, f64) = (0.0, 0.0);
    for z in points(600).filter(|z| (z - 0.35).norm() > 0.251 && (z - goal).norm() > 0.02) {
        worst = worst.max((h.green(z) - g_annulus(mobius(z), mobius(goal), rho)).abs());
        worst_d = worst_d.max((h.green_derivative(z) - dg(z)).norm() / dg(z).norm().max(1.0));
    }
    eprintln!("exact: eccentric |Δg| {worst:.1e} |ΔΦ′| {worst_d:.1e}");
    assert!(
        worst < 1e-12 && worst_d < 1e-12,
        "eccentric annulus: max |Δg| {worst:.2e}, |ΔΦ′| {worst_d:.2e}"
    );
    let report = check_critical_points(&h, &CriticalPointParams::default());
    assert!(report.ok && report.saddles.len() == 1, "{report:?}");
    let s = report.saddles[0].w;
    // NAVIGATION-NOTES prints x = 0.760049854785 (7.5e-8 off; mpmath: 0.760049779910228).
    let exact = bisect(|x| dg(C64::new(x, 0.0)).re, 0.7, 0.8);
    assert!(
        (exact - 0.760049779910228).abs() < 1e-12,
        "the exact eccentric-annulus saddle is at {exact:.15}, not 0.760049779910228"
    );
    let (ds, dg) = (
        (s - C64::new(exact, 0.0)).norm(),
        (h.green(s) - 0.001204947466).abs(),
    );
    eprintln!("exact: eccentric saddle |Δx| {ds:.1e} |Δg| {dg:.1e}");
    assert!(
        ds < 1e-12 && dg < 1e-12,
        "saddle {s}: |Δx| {ds:.2e}, |Δg| {dg:.2e}"
    );

    let off_axis = HarmonicFunction::new(&ecc, C64::new(-0.4, 0.3)).unwrap();
    let a1 = off_axis.harmonic_measures()[0];
    eprintln!(
        "exact: eccentric a1 |Δ| {:.1e}",
        (a1 - 0.263498028061).abs()
    );
    assert!((a1 - 0.263498028061).abs() < 1e-12, "a₁ = {a1:.15}");
}

#[test]
fn conformal_invariance_through_an_exact_map() {
    // g of the eccentric annulus computed on its own (identity map) and through the Möbius map
    // onto the centred annulus: two different sphere worlds, one Green's function.
    let ecc = IdentityMap::new(&[(C64::new(0.35, 0.0), 0.25)]);
    let mobius = EccentricAnnulus::new(0.35, 0.25);
    let mut worst: f64 = 0.0;
    for goal in [
        C64::new(-0.4, 0.3),
        C64::new(0.75, -0.1),
        C64::new(0.0, 0.9),
    ] {
        let direct = PulledBack::with_function(&ecc, goal, FunctionKind::Harmonic, 6).unwrap();
        let mapped = PulledBack::with_function(&mobius, goal, FunctionKind::Harmonic, 6).unwrap();
        for z in points(300).filter(|z| (z - 0.35).norm() > 0.251) {
            let (a, b) = (direct.eval(z).unwrap(), mapped.eval(z).unwrap());
            worst = worst
                .max((a.phi - b.phi).abs())
                .max((a.grad_z - b.grad_z).norm());
        }
    }
    assert!(
        worst < 1e-12,
        "eccentric annulus, direct vs mapped: {worst:.2e}"
    );
}

#[test]
fn paper_scene_green_function_is_symmetric_and_vanishes_on_the_workspace_boundary() {
    let scene = support::shipped_scene("paper-fig2.toml");
    let map = support::default_map(&scene);
    let world = map.sphere_world();
    let (x, y) = (C64::new(0.0, 0.0), C64::new(-1.1, -0.4));
    let (tx, ty) = (map.eval(x).unwrap().w, map.eval(y).unwrap().w);
    let from_x = HarmonicFunction::new(world, tx).unwrap();
    let from_y = HarmonicFunction::new(world, ty).unwrap();
    let asym = (from_x.green(ty) - from_y.green(tx)).abs();
    eprintln!("exact: paper-fig2 symmetry {asym:.1e}");
    assert!(asym < 1e-12, "g(x, y) − g(y, x) = {asym:.2e}");
    // On the workspace boundary g_Ω = g_D ∘ T vanishes up to the map's boundary accuracy.
    let region = map.region();
    let mut worst: f64 = 0.0;
    for role in region.roles() {
        for j in 0..200 {
            let t = std::f64::consts::TAU * (j as f64 + 0.37) / 200.0;
            let w = map.eval_unchecked(region.boundary(role).point(t)).w;
            worst = worst.max(from_x.green(w).abs());
        }
    }
    let circ = support::boundary_residual(&map, 200);
    eprintln!("exact: paper-fig2 max|g| on boundary {worst:.1e} (map residual {circ:.1e})");
    assert!(
        worst < 1e-12 && worst < 100.0 * circ.max(1e-15),
        "max |g| on ∂Ω {worst:.2e} (map boundary residual {circ:.2e})"
    );
}

#[test]
fn boundaries_minimum_and_saddles_on_worlds_where_small_k_fails() {
    let worlds = [
        world(&[(0.5, 0.0, 0.2), (-0.4, 0.3, 0.15), (-0.1, -0.55, 0.2)]),
        world(&[(0.0, 0.5, 0.3), (0.0, -0.5, 0.3)]),
        world(&[
            (-0.35, 0.35, 0.26),
            (0.3, 0.45, 0.15),
            (0.35, -0.35, 0.2),
            (-0.3, -0.45, 0.11),
        ]),
    ];
    let goals = [
        C64::new(0.1, 0.1),
        C64::new(0.9, 0.0),
        C64::new(0.62, -0.05),
    ];
    for (wi, (w, &goal)) in worlds.iter().zip(&goals).enumerate() {
        let h = HarmonicFunction::new(w, goal).unwrap();
        // φ_H = 1 on every circle.
        let mut off: f64 = 0.0;
        for j in 0..256 {
            let e = C64::from_polar(1.0, std::f64::consts::TAU * (j as f64 + 0.5) / 256.0);
            off = off.max((h.value(e) - 1.0).abs());
            for d in &w.obstacles {
                off = off.max((h.value(d.center + d.radius * e) - 1.0).abs());
            }
        }
        assert!(
            off < 1e-12,
            "world {wi}: max |φ_H − 1| on the boundaries {off:.2e}"
        );
        let report = check_critical_points(&h, &CriticalPointParams::default());
        assert!(
            report.ok && report.saddles.len() == w.obstacles.len(),
            "world {wi}: {} minima, {} saddles, {} maxima, {} degenerate, descent {:?}",
            report.minima.len(),
            report.saddles.len(),
            report.maxima.len(),
            report.degenerate.len(),
            report.descent
        );
        // Non-degenerate minimum: Hess φ_H(goal) = goal_curvature · I.
        let jet = h.jet(goal);
        let c = h.goal_curvature();
        let err = (jet.hessian.xx - c).abs() + (jet.hessian.yy - c).abs() + jet.hessian.xy.abs();
        assert!(
            jet.phi == 0.0 && err < 1e-12 * c && c > 0.0,
            "world {wi}: {jet:?} vs {c}"
        );
        // Measures: positive, and with the outer boundary's they sum to 1 (< 1 here).
        let a = h.harmonic_measures();
        let sum: f64 = a.iter().sum();
        assert!(a.iter().all(|&x| x > 0.0) && sum < 1.0, "world {wi}: {a:?}");
    }
}

#[test]
fn gradient_and_hessian_match_finite_differences() {
    let w = world(&[(0.5, 0.0, 0.2), (-0.4, 0.3, 0.15), (-0.1, -0.55, 0.2)]);
    let h = HarmonicFunction::new(&w, C64::new(0.1, 0.1)).unwrap();
    let e = 1e-6;
    let (mut worst_g, mut worst_h) = (0.0f64, 0.0f64);
    for q in points(200).filter(|&q| h.min_clearance(q).1 > 0.01) {
        let v = h.eval(q);
        let jet = h.jet(q);
        let dx = (h.value(q + e) - h.value(q - e)) / (2.0 * e);
        let dy = (h.value(q + C64::new(0.0, e)) - h.value(q - C64::new(0.0, e))) / (2.0 * e);
        worst_g = worst_g.max((C64::new(dx, dy) - v.grad).norm());
        let gx = (h.eval(q + e).grad - h.eval(q - e).grad) / (2.0 * e);
        let gy =
            (h.eval(q + C64::new(0.0, e)).grad - h.eval(q - C64::new(0.0, e)).grad) / (2.0 * e);
        let hs = jet.hessian;
        worst_h = worst_h
            .max((gx - C64::new(hs.xx, hs.xy)).norm() + (gy - C64::new(hs.xy, hs.yy)).norm());
        assert!((jet.phi - v.phi).abs() < 1e-15 && (jet.grad - v.grad).norm() < 1e-14);
    }
    assert!(
        worst_g < 1e-8 && worst_h < 1e-6,
        "∇ {worst_g:.2e}, Hess {worst_h:.2e}"
    );
}

#[test]
fn moving_the_goal_equals_building_anew() {
    let w = world(&[(0.5, 0.0, 0.2), (-0.4, 0.3, 0.15)]);
    let mut h = HarmonicFunction::new(&w, C64::new(0.1, 0.1)).unwrap();
    h.set_goal(C64::new(-0.6, -0.3)).unwrap();
    let fresh = HarmonicFunction::new(&w, C64::new(-0.6, -0.3)).unwrap();
    let worst = points(100)
        .filter(|&q| h.min_clearance(q).1 > 0.0)
        .map(|q| (h.eval(q).grad - fresh.eval(q).grad).norm())
        .fold(0.0f64, f64::max);
    assert!(worst < 1e-13, "set_goal vs new: {worst:.2e}");
}

#[test]
fn bad_goals_and_worlds_are_typed_errors() {
    let w = world(&[(0.5, 0.0, 0.2)]);
    for goal in [
        C64::new(0.5, 0.2),
        C64::new(0.5, 0.1),
        C64::new(1.0, 0.0),
        C64::new(f64::NAN, 0.0),
    ] {
        match HarmonicFunction::new(&w, goal) {
            Err(NavigationError::GoalNotInFreeSpace { .. }) => {}
            other => panic!("goal {goal}: {other:?}"),
        }
    }
    let overlapping = world(&[(0.3, 0.0, 0.2), (-0.05, 0.0, 0.2)]);
    assert!(matches!(
        HarmonicFunction::new(&overlapping, C64::new(0.0, 0.7)),
        Err(NavigationError::InvalidObstacle { obstacle: 1, .. })
    ));
    let mut h = HarmonicFunction::new(&w, C64::new(0.0, 0.5)).unwrap();
    assert!(h.set_goal(C64::new(0.5, 0.0)).is_err());
    assert_eq!(
        h.goal(),
        C64::new(0.0, 0.5),
        "a failed set_goal keeps the goal"
    );
    // Outside the free space φ_H = 1 and −∇φ_H points back in.
    let inside_disk = h.eval(C64::new(0.55, 0.0));
    assert!(
        inside_disk.phi == 1.0 && inside_disk.grad.re < 0.0,
        "{inside_disk:?}"
    );
}

#[test]
fn truncated_queries_match_the_full_series() {
    // eval sums only the series terms its radius bucket needs; jet sums every term. On the
    // paper's first sphere world and on one with the office's tiny circle close to the outer
    // one, the two agree to rounding everywhere, near the circles included.
    let scene = support::shipped_scene("paper-fig2.toml");
    let map = support::default_map(&scene);
    let worlds = [
        map.sphere_world().clone(),
        world(&[(0.9045, -0.3987, 0.0096), (-0.0347, -0.5, 0.2742)]),
    ];
    for (i, w) in worlds.iter().enumerate() {
        let h = HarmonicFunction::new(w, C64::new(0.05, 0.1)).unwrap();
        let mut worst = (0.0f64, 0.0f64);
        let mut count = 0;
        let near = w.obstacles.iter().flat_map(|d| {
            (0..400).map(move |j| {
                let t = std::f64::consts::TAU * (j as f64 + 0.5) / 400.0;
                d.center + (d.radius * (1.0 + 1e-3 * (1 + j % 7) as f64)) * C64::from_polar(1.0, t)
            })
        });
        for q in points(800).chain(near).chain(
            (0..400).map(|j| C64::from_polar(0.9995, std::f64::consts::TAU * j as f64 / 400.0)),
        ) {
            if h.min_clearance(q).1 <= 0.0 || (q - h.goal()).norm() < 1e-3 {
                continue;
            }
            let (a, b) = (h.eval(q), h.jet(q));
            worst.0 = worst.0.max((a.phi - b.phi).abs());
            worst.1 = worst
                .1
                .max((a.grad - b.grad).norm() / b.grad.norm().max(1.0));
            count += 1;
        }
        eprintln!(
            "exact: world {i} truncated vs full series over {count} points: |Δφ| {:.1e} |Δ∇φ| {:.1e}",
            worst.0, worst.1
        );
        assert!(
            worst.0 < 1e-14 && worst.1 < 1e-13,
            "world {i}: |Δφ| {:.2e}, |Δ∇φ|/max(|∇φ|, 1) {:.2e}",
            worst.0,
            worst.1
        );
    }
}
