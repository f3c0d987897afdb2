//! φ ∘ T on exact maps: the fixtures themselves, the pulled-back gradient against finite
//! differences, boundary and goal values, and that moving the goal evaluates T once.

use conav::C64;
use conav::navigation::testing::{CountingMap, EccentricAnnulus, IdentityMap, QuadraticImage};
use conav::navigation::{NavigationError, PulledBack};
use conav::transform::{Location, Transformation};
use rand::{Rng, SeedableRng, rngs::StdRng};

const TAU: f64 = std::f64::consts::TAU;

fn annulus() -> EccentricAnnulus {
    EccentricAnnulus::new(0.3, 0.4)
}

fn quadratic() -> QuadraticImage {
    QuadraticImage::new(
        C64::new(0.2, 0.1),
        &[(C64::new(0.45, 0.1), 0.2), (C64::new(-0.4, -0.3), 0.25)],
    )
}

fn min_clearance<T: Transformation + ?Sized>(map: &T, z: C64) -> f64 {
    let mut out = Vec::new();
    map.clearances(z, &mut out);
    out.into_iter().fold(f64::INFINITY, f64::min)
}

fn random_points<T: Transformation + ?Sized>(
    map: &T,
    n: usize,
    margin: f64,
    seed: u64,
) -> Vec<C64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let z = C64::new(rng.random_range(-1.3..1.3), rng.random_range(-1.3..1.3));
        if map.locate(z) == Location::Inside && min_clearance(map, z) > margin {
            out.push(z);
        }
    }
    out
}

/// Sixth-order central difference gradient.
fn fd_gradient<F: Fn(C64) -> f64>(f: F, z: C64, h: f64) -> C64 {
    let dir = |e: C64| {
        let d = |j: f64| f(z + j * h * e) - f(z - j * h * e);
        (45.0 * d(1.0) - 9.0 * d(2.0) + d(3.0)) / (60.0 * h)
    };
    C64::new(dir(C64::new(1.0, 0.0)), dir(C64::new(0.0, 1.0)))
}

#[test]
fn annulus_fixture_is_exact() {
    let m = annulus();
    assert!(
        (m.rho - 0.449296053825474).abs() < 1e-14,
        "rho {} vs 0.449296053825474",
        m.rho
    );
    for j in 0..64 {
        let t = j as f64 * TAU / 64.0;
        let outer = m.eval(C64::from_polar(1.0, t)).unwrap().w.norm();
        let inner = m
            .eval(C64::new(m.c, 0.0) + C64::from_polar(m.r, t))
            .unwrap()
            .w
            .norm();
        assert!((outer - 1.0).abs() < 1e-14, "|T| on outer circle {outer}");
        assert!(
            (inner - m.rho).abs() < 1e-14,
            "|T| on inner circle {inner} vs {}",
            m.rho
        );
    }
    // T′ against a central difference of T.
    for z in random_points(&m, 50, 0.05, 1) {
        let h = 1e-6;
        let fd = (m.eval(z + h).unwrap().w - m.eval(z - h).unwrap().w) / (2.0 * h);
        let dw = m.eval(z).unwrap().dw;
        assert!(
            (fd - dw).norm() < 1e-8 * dw.norm(),
            "T′({z}) = {dw} vs FD {fd}"
        );
    }
}

#[test]
fn pulled_back_gradient_matches_finite_differences() {
    let a = annulus();
    let q = quadratic();
    let maps: [(&str, &dyn Transformation, C64); 3] = [
        ("annulus", &a, C64::new(-0.5, 0.3)),
        ("annulus, goal right", &a, C64::new(0.85, -0.1)),
        ("quadratic", &q, C64::new(0.05, 0.55)),
    ];
    for (name, map, goal) in maps {
        for k in [2, 6] {
            let nav = PulledBack::new(map, goal, k).unwrap();
            let mut worst = 0.0f64;
            for z in random_points(map, 300, 0.01, 5) {
                let dist = (z - goal).norm();
                if dist < 0.01 {
                    continue;
                }
                let h = 1e-2 * min_clearance(map, z).min(dist);
                let num = fd_gradient(|p| nav.value(p).unwrap(), z, h);
                let v = nav.eval(z).unwrap();
                let rel = (num - v.grad_z).norm() / v.grad_z.norm();
                worst = worst.max(rel);
                assert!(
                    rel <= 1e-6,
                    "{name} k={k} z={z}: analytic {} vs FD {num}, rel err {rel:.2e}",
                    v.grad_z
                );
                // The complex form conj(T′)·∇φ is J_Tᵀ∇φ.
                let (a, b) = (v.map.dw.re, v.map.dw.im);
                let jt = C64::new(
                    a * v.grad_w.re + b * v.grad_w.im,
                    -b * v.grad_w.re + a * v.grad_w.im,
                );
                assert!(
                    (jt - v.grad_z).norm() <= 1e-15 * jt.norm().max(1e-300),
                    "J_Tᵀ∇φ {jt} vs {}",
                    v.grad_z
                );
            }
            println!("{name} k={k}: worst relative gradient error {worst:.2e}");
        }
    }
}

#[test]
fn one_on_every_boundary_and_zero_at_goal() {
    let a = annulus();
    let q = quadratic();
    let goal_a = C64::new(-0.5, 0.3);
    let nav_a = PulledBack::new(&a as &dyn Transformation, goal_a, 6).unwrap();
    let mut boundary_a = Vec::new();
    for j in 0..720 {
        let t = j as f64 * TAU / 720.0;
        boundary_a.push(("outer", C64::from_polar(1.0, t)));
        boundary_a.push(("inner", C64::new(a.c, 0.0) + C64::from_polar(a.r, t)));
    }
    let goal_q = C64::new(0.05, 0.55);
    let nav_q = PulledBack::new(&q as &dyn Transformation, goal_q, 6).unwrap();
    let mut boundary_q = Vec::new();
    let world = q.sphere_world().clone();
    for j in 0..720 {
        let t = j as f64 * TAU / 720.0;
        boundary_q.push(("outer", q.forward(C64::from_polar(1.0, t))));
        for d in &world.obstacles {
            boundary_q.push((
                "obstacle",
                q.forward(d.center + C64::from_polar(d.radius, t)),
            ));
        }
    }
    for (nav, pts) in [(&nav_a, &boundary_a), (&nav_q, &boundary_q)] {
        for &(which, z) in pts {
            let v = nav
                .eval(z)
                .unwrap_or_else(|e| panic!("{which} boundary point {z}: {e}"));
            let tol = 1e-14 + 1e-15 * v.grad_w.norm();
            assert!(
                (v.phi - 1.0).abs() <= tol,
                "{which} boundary point {z}: phi = {} (|grad| {:.1e})",
                v.phi,
                v.grad_w.norm()
            );
        }
    }
    for (phi, name) in [
        (nav_a.value(goal_a).unwrap(), "annulus"),
        (nav_q.value(goal_q).unwrap(), "quadratic"),
    ] {
        assert_eq!(phi, 0.0, "{name}: phi(goal) = {phi}");
    }
    // Hessian of φ∘T at the goal is goal_curvature · I: check via the gradient near the goal.
    let d = C64::new(1e-7, 2e-7);
    let g = nav_a.eval(goal_a + d).unwrap().grad_z;
    let expect = nav_a.goal_curvature() * d;
    assert!(
        (g - expect).norm() < 1e-5 * expect.norm(),
        "grad near goal {g} vs {expect}"
    );
}

#[test]
fn moving_the_goal_evaluates_the_map_once() {
    let map = CountingMap::new(annulus());
    let mut nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    assert_eq!(
        map.evals(),
        1,
        "construction should evaluate T once (at the goal)"
    );
    let z = C64::new(0.2, -0.7);
    let before = nav.value(z).unwrap();
    assert_eq!(map.evals(), 2);
    for (i, goal) in [
        C64::new(0.85, -0.1),
        C64::new(-0.2, -0.8),
        C64::new(0.0, 0.9),
    ]
    .into_iter()
    .enumerate()
    {
        nav.set_goal(goal).unwrap();
        assert_eq!(
            map.evals(),
            3 + 2 * i,
            "set_goal #{i} should evaluate T exactly once"
        );
        assert_eq!(nav.value(goal).unwrap(), 0.0, "phi at new goal {goal}");
        assert_eq!(map.evals(), 4 + 2 * i);
    }
    // The result equals a freshly built pull-back with the same goal.
    let fresh = PulledBack::new(&map, C64::new(0.0, 0.9), 6).unwrap();
    assert_eq!(
        fresh.value(z).unwrap(),
        nav.value(z).unwrap(),
        "reused vs fresh at {z}"
    );
    assert_ne!(before, nav.value(z).unwrap());
    // A goal outside the workspace is refused and the old goal kept, with no evaluation.
    let evals = map.evals();
    let err = nav.set_goal(C64::new(0.3, 0.0)).unwrap_err();
    assert!(
        matches!(err, NavigationError::GoalNotInWorkspace { .. }),
        "{err:?}"
    );
    assert_eq!(map.evals(), evals);
    assert_eq!(nav.goal(), C64::new(0.0, 0.9));
}

#[test]
fn identity_pull_back_equals_sphere_function() {
    let map = IdentityMap::new(&[(C64::new(0.4, 0.0), 0.2)]);
    let nav = PulledBack::new(&map, C64::new(-0.3, 0.2), 6).unwrap();
    for z in random_points(&map, 100, 1e-3, 9) {
        let v = nav.eval(z).unwrap();
        let s = nav.sphere_function().eval(z);
        assert_eq!((v.phi, v.grad_z), (s.phi, s.grad), "at {z}");
    }
}
