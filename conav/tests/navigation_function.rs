//! The sphere-world navigation function: gradient and Hessian against finite differences,
//! boundary values, behaviour at the goal and on boundaries.

use conav::C64;
use conav::navigation::testing::IdentityMap;
use conav::navigation::{NavigationError, NavigationFunction, ObstacleDefect};
use conav::transform::{BoundaryRole, Disk, SphereWorld, Transformation};
use rand::{Rng, SeedableRng, rngs::StdRng};

fn three_disks() -> IdentityMap {
    IdentityMap::new(&[
        (C64::new(0.5, 0.0), 0.2),
        (C64::new(-0.4, 0.3), 0.15),
        (C64::new(-0.1, -0.55), 0.2),
    ])
}

/// Random points of the free space with clearance ≥ `margin` and ≥ `margin` from `avoid`.
fn random_free_points(nav: &NavigationFunction, n: usize, margin: f64, seed: u64) -> Vec<C64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let q = C64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        if nav.min_clearance(q).1 >= margin && (q - nav.goal()).norm() >= margin {
            out.push(q);
        }
    }
    out
}

/// Sixth-order central difference of f along direction e with step h.
fn fd<F: Fn(C64) -> f64>(f: &F, q: C64, e: C64, h: f64) -> f64 {
    let d = |j: f64| f(q + j * h * e) - f(q - j * h * e);
    (45.0 * d(1.0) - 9.0 * d(2.0) + d(3.0)) / (60.0 * h)
}

fn fd_gradient<F: Fn(C64) -> f64>(f: &F, q: C64, h: f64) -> C64 {
    C64::new(
        fd(f, q, C64::new(1.0, 0.0), h),
        fd(f, q, C64::new(0.0, 1.0), h),
    )
}

#[test]
fn gradient_matches_finite_differences() {
    let map = three_disks();
    for k in [1, 2, 4, 6, 10] {
        for goal in [C64::new(0.1, 0.4), C64::new(0.75, -0.3), C64::new(0.0, 0.0)] {
            let nav = NavigationFunction::new(map.sphere_world(), goal, k).unwrap();
            let mut worst = 0.0f64;
            for q in random_free_points(&nav, 400, 0.01, 7) {
                let h = 1e-2 * nav.min_clearance(q).1.min((q - goal).norm());
                let num = fd_gradient(&|p| nav.value(p), q, h);
                let g = nav.eval(q).grad;
                let rel = (num - g).norm() / g.norm();
                worst = worst.max(rel);
                assert!(
                    rel <= 1e-6,
                    "k={k} goal={goal} q={q}: analytic {g} vs FD {num}, rel err {rel:.2e}"
                );
            }
            println!("gradient k={k} goal={goal}: worst relative error {worst:.2e}");
        }
    }
}

#[test]
fn hessian_matches_finite_differences_of_gradient() {
    let map = three_disks();
    for k in [1, 2, 3, 6, 10] {
        let goal = C64::new(0.1, 0.4);
        let nav = NavigationFunction::new(map.sphere_world(), goal, k).unwrap();
        let mut worst = 0.0f64;
        for q in random_free_points(&nav, 400, 0.01, 11) {
            let h = 1e-3 * nav.min_clearance(q).1.min((q - goal).norm());
            let gx = fd_gradient(&|p| nav.eval(p).grad.re, q, h);
            let gy = fd_gradient(&|p| nav.eval(p).grad.im, q, h);
            let hess = nav.jet(q).hessian;
            let scale = (hess.xx * hess.xx + 2.0 * hess.xy * hess.xy + hess.yy * hess.yy).sqrt();
            let err = ((gx.re - hess.xx).powi(2)
                + (gx.im - hess.xy).powi(2)
                + (gy.re - hess.xy).powi(2)
                + (gy.im - hess.yy).powi(2))
            .sqrt();
            worst = worst.max(err / scale);
            assert!(
                err <= 1e-6 * scale,
                "k={k} q={q}: Hessian {hess:?} vs FD [[{}, {}], [{}, {}]], rel err {:.2e}",
                gx.re,
                gx.im,
                gy.re,
                gy.im,
                err / scale
            );
        }
        println!("Hessian k={k}: worst relative error {worst:.2e}");
    }
}

#[test]
fn jet_agrees_with_eval() {
    let map = three_disks();
    let nav = NavigationFunction::new(map.sphere_world(), C64::new(0.1, 0.4), 6).unwrap();
    for q in random_free_points(&nav, 200, 1e-6, 3) {
        let (v, j) = (nav.eval(q), nav.jet(q));
        assert!(
            (v.phi - j.phi).abs() <= 1e-15,
            "phi {} vs {} at {q}",
            v.phi,
            j.phi
        );
        assert!(
            (v.grad - j.grad).norm() <= 1e-14 * v.grad.norm(),
            "grad {} vs {} at {q}",
            v.grad,
            j.grad
        );
        assert!(
            (v.phi - nav.value(q)).abs() <= 1e-15,
            "value() disagrees at {q}"
        );
    }
}

#[test]
fn equals_one_on_every_boundary_and_outside() {
    let map = three_disks();
    let world = map.sphere_world().clone();
    let nav = NavigationFunction::new(&world, C64::new(0.1, 0.4), 6).unwrap();
    let mut circles = vec![(C64::new(0.0, 0.0), 1.0)];
    circles.extend(world.obstacles.iter().map(|d| (d.center, d.radius)));
    for (b, &(c, r)) in circles.iter().enumerate() {
        for j in 0..360 {
            let t = j as f64 * std::f64::consts::TAU / 360.0;
            let q = c + C64::from_polar(r, t);
            let v = nav.eval(q);
            // q is on the circle only up to rounding (~1e-16), amplified by |∇φ| there.
            let tol = 1e-14 + 1e-15 * v.grad.norm();
            assert!(
                (v.phi - 1.0).abs() <= tol,
                "boundary {b}: phi({q}) = {}, |grad| {:.2e}, tol {tol:.2e}",
                v.phi,
                v.grad.norm()
            );
            // Just outside: clamped to exactly 1, gradient finite and pointing out of the free space.
            let out = c + C64::from_polar(if b == 0 { r + 1e-3 } else { r - 1e-3 }, t);
            let vo = nav.eval(out);
            assert_eq!(
                vo.phi, 1.0,
                "boundary {b}: phi outside at {out} = {}",
                vo.phi
            );
            let outward = if b == 0 { out - c } else { c - out };
            assert!(
                vo.grad.is_finite() && (vo.grad.conj() * outward).re > 0.0,
                "boundary {b}: gradient {} at {out} does not point outward",
                vo.grad
            );
        }
    }
}

#[test]
fn robust_at_and_near_the_goal() {
    let map = three_disks();
    // Offsets are representable relative to the goal: tiny ones only around goal 0.
    for (goal, k, offsets) in [1, 2, 6, 20, 100].into_iter().flat_map(|k| {
        [
            (C64::new(0.0, 0.0), k, vec![1e-300, 1e-160, 1e-20, 1e-8]),
            (C64::new(0.1, 0.4), k, vec![1e-12, 1e-8]),
        ]
    }) {
        let nav = NavigationFunction::new(map.sphere_world(), goal, k).unwrap();
        let at = nav.jet(goal);
        assert_eq!(at.phi, 0.0, "k={k}: phi(goal) = {}", at.phi);
        assert_eq!(
            at.grad,
            C64::new(0.0, 0.0),
            "k={k}: grad(goal) = {}",
            at.grad
        );
        let expect = nav.goal_curvature();
        let [l1, l2] = at.hessian.eigenvalues();
        assert!(
            (l1 - expect).abs() <= 1e-12 * expect && (l2 - expect).abs() <= 1e-12 * expect,
            "k={k}: Hessian eigenvalues at goal {l1}, {l2}, expected {expect}"
        );
        for d in offsets {
            let q = goal + C64::new(d, -d);
            let j = nav.jet(q);
            assert!(
                j.phi.is_finite() && j.grad.is_finite() && j.hessian.det().is_finite(),
                "k={k}: non-finite jet at distance {d}: {j:?}"
            );
            let g_expect = expect * (q - goal);
            assert!(
                (j.grad - g_expect).norm() <= 1e-6 * g_expect.norm(),
                "k={k} d={d}: grad {} vs linearisation {g_expect}",
                j.grad
            );
        }
    }
}

#[test]
fn rejects_bad_input() {
    let map = three_disks();
    let world = map.sphere_world();
    let bad_k = NavigationFunction::new(world, C64::new(0.1, 0.4), 0).unwrap_err();
    assert_eq!(bad_k, NavigationError::InvalidExponent { k: 0 });
    let inside = NavigationFunction::new(world, C64::new(0.5, 0.05), 6).unwrap_err();
    assert!(
        matches!(
            inside,
            NavigationError::GoalNotInFreeSpace {
                boundary: BoundaryRole::Obstacle(0),
                ..
            }
        ),
        "{inside:?}"
    );
    let overlap = IdentityMap::new(&[(C64::new(0.3, 0.0), 0.2), (C64::new(-0.05, 0.0), 0.2)]);
    let err = NavigationFunction::new(overlap.sphere_world(), C64::new(0.0, 0.6), 6).unwrap_err();
    assert!(
        matches!(
            err,
            NavigationError::InvalidObstacle {
                obstacle: 1,
                defect: ObstacleDefect::Overlaps(0),
                ..
            }
        ),
        "{err:?}"
    );
    println!("{err}");
}

#[test]
fn the_complement_keeps_its_digits_where_phi_rounds_near_one() {
    // 1 − φ against 40-digit values (mpmath, from the formula φ = γ/(γᵏ + β)^{1/k}) at points
    // 1e-4 and 1e-7 from a boundary, where 1 − φ from φ keeps only 9 or 10 digits. (At 1e-7
    // the factor |q − c|² − r² of β itself is rounded to 2e-10 relative: the tolerance.)
    let world = SphereWorld {
        obstacles: vec![Disk {
            center: C64::new(0.3, 0.0),
            radius: 0.2,
        }],
    };
    let f = NavigationFunction::new(&world, C64::new(-0.5, 0.3), 6).unwrap();
    for (q, exact, tol) in [
        (C64::new(0.9999, 0.0), 9.140568721181464e-8, 1e-11),
        (C64::new(0.3, 0.2000001), 7.690381869798574e-8, 2e-10),
    ] {
        let (value, complement) = f.eval_complement(q);
        let err = (complement - exact).abs() / exact;
        assert!(
            err < tol,
            "1 − φ at {q}: {complement:e} vs {exact:e} ({err:.1e})"
        );
        let naive = (1.0 - value.phi - exact).abs() / exact;
        assert!(
            naive > 2.0 * tol,
            "the test point is too easy: 1 − φ is off by {naive:.1e}"
        );
    }
    // Where φ is small the complement is 1 − φ itself.
    let (value, complement) = f.eval_complement(C64::new(-0.45, 0.25));
    assert_eq!(complement, 1.0 - value.phi);
}
