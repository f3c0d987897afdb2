//! The Koebe iteration against exact multiply connected maps: images of circle domains under
//! univalent functions (T = φ⁻¹, circles known exactly) and the eccentric annulus.

mod support;

use conav::C64;
use conav::conformal::{ComposedMap, Domain, KoebeParams, NodeCount, Termination};
use conav::geometry::Curve;
use support::{CircleDomain, ImageCircle, Rng, Univalent};

fn build(dom: &CircleDomain, params: &KoebeParams) -> ComposedMap {
    let outer = dom.outer();
    let obstacles = dom.obstacles();
    let refs: Vec<&dyn Curve> = obstacles.iter().map(|c| c as &dyn Curve).collect();
    let domain = Domain {
        outer: &outer,
        obstacles: refs,
        obstacle_points: dom.holes.iter().map(|&(c, _)| dom.phi.f(c)).collect(),
        center: C64::new(0.0, 0.0),
    };
    ComposedMap::compute(&domain, params, &mut |_| {}).expect("map converges")
}

/// Checks circles, T and T′ against the exact inverse at random points and near every boundary.
fn check_exact(dom: &CircleDomain, map: &ComposedMap, label: &str) {
    let rep = map.report();
    for (k, (&(c, r), disk)) in dom.holes.iter().zip(&rep.circles).enumerate() {
        let err = (disk.center - c).norm().max((disk.radius - r).abs());
        assert!(err < 1e-10, "{label}: circle {k} err {err:.2e}");
    }
    let mut rng = Rng(0x9e3779b97f4a7c15);
    let mut pts: Vec<C64> = Vec::new();
    while pts.len() < 300 {
        let w = rng.in_disk();
        if dom.contains(w, 1e-3) {
            pts.push(w);
        }
    }
    // Points within 1e-3 (and 1e-6) of every boundary, in the preimage circle domain.
    for &d in &[1e-3, 1e-6] {
        for k in 0..40 {
            let t = 0.157 * k as f64;
            let e = C64::from_polar(1.0, t);
            pts.push((1.0 - d) * e);
            for &(c, r) in &dom.holes {
                pts.push(c + (r + d) * e);
            }
        }
    }
    let (mut err, mut err_d) = (0.0f64, 0.0f64);
    for w in pts {
        let z = dom.phi.f(w);
        let (t, dt) = map.eval(z);
        let exact_d = 1.0 / dom.phi.df(w);
        err = err.max((t - w).norm());
        err_d = err_d.max((dt - exact_d).norm() / exact_d.norm());
    }
    println!(
        "{label}: sweeps {}, change {:.2e}, nodes {:?}, circularity {:.2e}, T err {err:.2e}, T' rel err {err_d:.2e}",
        rep.sweeps,
        rep.change(),
        rep.nodes,
        rep.max_circularity()
    );
    assert!(err < 1e-10, "{label}: T err {err:.2e}");
    assert!(err_d < 1e-8, "{label}: T' rel err {err_d:.2e}");
}

fn holes(n: usize) -> Vec<(C64, f64)> {
    let all = [
        (C64::new(0.45, 0.1), 0.18),
        (C64::new(-0.4, 0.35), 0.15),
        (C64::new(-0.25, -0.5), 0.2),
        (C64::new(0.3, -0.55), 0.12),
        (C64::new(0.0, 0.62), 0.1),
        (C64::new(-0.7, -0.1), 0.1),
    ];
    all[..n].to_vec()
}

#[test]
fn circle_domain_images_two_to_six_holes() {
    let maps = [
        Univalent::Quadratic(C64::new(0.25, 0.1)),
        Univalent::Koebe(C64::new(0.2, -0.15)),
        Univalent::ExpTimes(C64::new(0.3, 0.4)),
    ];
    for (i, m) in (2..=6).enumerate() {
        let dom = CircleDomain {
            phi: maps[i % 3],
            holes: holes(m),
        };
        let map = build(&dom, &KoebeParams::default());
        check_exact(&dom, &map, &format!("{m} holes, {:?}", dom.phi));
        assert!(
            map.report().change() < 1e-13,
            "change {:.2e}",
            map.report().change()
        );
    }
}

#[test]
fn eccentric_annulus() {
    // {|z| < 1, |z − 0.3| > 0.4}: M(z) = (z − λ)/(1 − λz) maps it onto ρ < |w| < 1 (λ lies in
    // the hole). With z_c = −0.5 in the domain, a = M(z_c) real, the normalised map is
    // T = B∘M with the disk automorphism B(w) = (w − a)/(1 − a w) (T′(z_c) > 0 as a is real),
    // and the inner circle is B(|w| = ρ): symmetric about the real axis through B(±ρ).
    let (c, r) = (0.3f64, 0.4f64);
    let s = 1.0 + c * c - r * r;
    let lambda = (s - (s * s - 4.0 * c * c).sqrt()) / (2.0 * c);
    let rho = 0.449296053825474;
    let mobius = |z: C64| (z - lambda) / (1.0 - lambda * z);
    assert!(
        (mobius(C64::new(c + r, 0.0)).norm() - rho).abs() < 1e-14,
        "ρ from MATH-NOTES"
    );
    let zc = C64::new(-0.5, 0.0);
    let a = mobius(zc).re;
    let b = |w: C64| (w - a) / (1.0 - a * w);
    let (p, q) = (b(C64::new(rho, 0.0)).re, b(C64::new(-rho, 0.0)).re);
    let (center, radius) = ((p + q) / 2.0, (p - q).abs() / 2.0);

    let phi = Univalent::Quadratic(C64::new(0.0, 0.0));
    let outer = ImageCircle {
        phi,
        center: C64::new(0.0, 0.0),
        radius: 1.0,
        sense: 1.0,
    };
    let hole = ImageCircle {
        phi,
        center: C64::new(c, 0.0),
        radius: r,
        sense: -1.0,
    };
    let domain = Domain {
        outer: &outer,
        obstacles: vec![&hole],
        obstacle_points: vec![C64::new(c, 0.0)],
        center: zc,
    };
    let map =
        ComposedMap::compute(&domain, &KoebeParams::default(), &mut |_| {}).expect("converges");
    let disk = map.report().circles[0];
    let err_c = (disk.center - center).norm();
    let err_r = (disk.radius - radius).abs();
    assert!(
        err_c < 1e-12 && err_r < 1e-12,
        "circle centre err {err_c:.2e}, radius err {err_r:.2e}"
    );
    let (mut err, mut err_d) = (0.0f64, 0.0f64);
    for k in 0..200 {
        let z = C64::from_polar(0.05 + 0.95 * ((k % 11) as f64 / 10.0), 0.7 + 0.1 * k as f64);
        if (z - c).norm() <= r + 1e-6 {
            continue;
        }
        let (w, dw) = map.eval(z);
        let m = mobius(z);
        let exact = b(m);
        let dm = (1.0 - lambda * lambda) / ((1.0 - lambda * z) * (1.0 - lambda * z));
        let exact_d = (1.0 - a * a) / ((1.0 - a * m) * (1.0 - a * m)) * dm;
        err = err.max((w - exact).norm());
        err_d = err_d.max((dw - exact_d).norm() / exact_d.norm());
    }
    assert!(err < 1e-12, "T err {err:.2e}");
    assert!(err_d < 1e-10, "T' rel err {err_d:.2e}");
}

#[test]
fn permuting_obstacles_changes_nothing() {
    let dom = CircleDomain {
        phi: Univalent::Quadratic(C64::new(0.2, 0.2)),
        holes: holes(4),
    };
    let map = build(&dom, &KoebeParams::default());
    let mut rev = dom.holes.clone();
    rev.reverse();
    let dom_rev = CircleDomain {
        phi: dom.phi,
        holes: rev,
    };
    let map_rev = build(&dom_rev, &KoebeParams::default());
    let a = &map.report().circles;
    let b = &map_rev.report().circles;
    for k in 0..a.len() {
        let other = b[a.len() - 1 - k];
        let err = (a[k].center - other.center)
            .norm()
            .max((a[k].radius - other.radius).abs());
        assert!(
            err < 1e-12,
            "circle {k} differs by {err:.2e} after permutation"
        );
    }
    let z = dom.phi.f(C64::new(0.1, -0.05));
    let diff = (map.eval(z).0 - map_rev.eval(z).0).norm();
    assert!(diff < 1e-12, "T differs by {diff:.2e} after permutation");
}

#[test]
fn too_few_nodes_is_reported_not_returned() {
    let dom = CircleDomain {
        phi: Univalent::Koebe(C64::new(0.35, 0.0)),
        holes: holes(3),
    };
    let outer = dom.outer();
    let obstacles = dom.obstacles();
    let refs: Vec<&dyn Curve> = obstacles.iter().map(|c| c as &dyn Curve).collect();
    let domain = Domain {
        outer: &outer,
        obstacles: refs,
        obstacle_points: dom.holes.iter().map(|&(c, _)| dom.phi.f(c)).collect(),
        center: C64::new(0.0, 0.0),
    };
    let params = KoebeParams {
        nodes: NodeCount::Fixed(16),
        ..KoebeParams::default()
    };
    match ComposedMap::compute(&domain, &params, &mut |_| {}) {
        Err(conav::conformal::KoebeError::NoConvergence { report, .. }) => {
            assert_ne!(report.termination, Termination::Converged);
            assert!(
                report.best_change().is_finite(),
                "best change {}",
                report.best_change()
            );
            let msg = conav::conformal::KoebeError::NoConvergence {
                report,
                tolerance: 1e-13,
            }
            .to_string();
            assert!(msg.contains("did not converge"), "{msg}");
        }
        Ok(map) => panic!(
            "16 nodes cannot reach 1e-13, yet got change {:.2e}",
            map.report().change()
        ),
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// `max_nodes` caps the automatic counts, at the start and at every refinement: a domain whose
/// boundaries need more than the cap gets no more, and fails honestly rather than refining.
#[test]
fn automatic_node_counts_keep_to_max_nodes() {
    let dom = CircleDomain {
        phi: Univalent::Koebe(C64::new(0.35, 0.0)),
        holes: holes(3),
    };
    let free = build(&dom, &KoebeParams::default());
    let needed = free
        .report()
        .nodes
        .iter()
        .copied()
        .max()
        .expect("boundaries");
    assert!(needed > 64, "the domain needs {needed} nodes");
    let outer = dom.outer();
    let obstacles = dom.obstacles();
    let refs: Vec<&dyn Curve> = obstacles.iter().map(|c| c as &dyn Curve).collect();
    let domain = Domain {
        outer: &outer,
        obstacles: refs,
        obstacle_points: dom.holes.iter().map(|&(c, _)| dom.phi.f(c)).collect(),
        center: C64::new(0.0, 0.0),
    };
    let capped = KoebeParams {
        max_nodes: 64,
        ..KoebeParams::default()
    };
    let report = match ComposedMap::compute(&domain, &capped, &mut |_| {}) {
        Ok(map) => map.report().clone(),
        Err(conav::conformal::KoebeError::NoConvergence { report, .. }) => *report,
        Err(e) => panic!("unexpected error {e}"),
    };
    assert!(
        report.nodes.iter().all(|&n| n <= 64),
        "nodes {:?} above the cap of 64",
        report.nodes
    );
}

#[test]
fn compact_evaluator_agrees_with_composition_and_exact_map() {
    let dom = CircleDomain {
        phi: Univalent::Koebe(C64::new(0.2, -0.15)),
        holes: holes(4),
    };
    let map = build(&dom, &KoebeParams::default());
    for &d in &[0.3, 1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-9] {
        let (mut err, mut err_d, mut diff) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..100 {
            let e = C64::from_polar(1.0, 0.0628 * k as f64 + 0.01);
            let mut ws = vec![(1.0 - d) * e];
            for &(c, r) in &dom.holes {
                ws.push(c + (r + d) * e);
            }
            for w in ws.into_iter().filter(|&w| dom.contains(w, 0.5 * d)) {
                let z = dom.phi.f(w);
                let (t, dt) = map.eval(z);
                let (tc, _) = map.eval_composed(z);
                let exact_d = 1.0 / dom.phi.df(w);
                err = err.max((t - w).norm());
                err_d = err_d.max((dt - exact_d).norm() / exact_d.norm());
                diff = diff.max((t - tc).norm());
            }
        }
        assert!(err < 1e-12, "compact T err {err:.2e} at distance {d:.0e}");
        assert!(
            err_d < 1e-10,
            "compact T' rel err {err_d:.2e} at distance {d:.0e}"
        );
        assert!(
            diff < 1e-12,
            "compact vs composition {diff:.2e} at distance {d:.0e}"
        );
    }
}
