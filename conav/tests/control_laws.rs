//! The feedback laws: u against an independent computation, the speed profile's magnitude,
//! direction and path preservation, and parameter validation.

use conav::C64;
use conav::control::{ControlError, DEFAULT_SPEED_FLOOR, Dynamic, Kinematic, SpeedProfile};
use conav::navigation::PulledBack;
use conav::navigation::testing::EccentricAnnulus;
use conav::sim::{RunRecord, SimParams, Simulator};
use conav::transform::{Location, Transformation};
use rand::{Rng, SeedableRng, rngs::StdRng};

fn annulus() -> EccentricAnnulus {
    EccentricAnnulus::new(0.3, 0.4)
}

fn random_points(map: &EccentricAnnulus, n: usize, seed: u64) -> Vec<C64> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let z = C64::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        if map.locate(z) == Location::Inside {
            out.push(z);
        }
    }
    out
}

#[test]
fn kinematic_and_dynamic_laws_match_the_formulas() {
    let map = annulus();
    let goal = C64::new(-0.5, 0.3);
    let nav = PulledBack::new(&map, goal, 6).unwrap();
    let kin = Kinematic::new(2.5).unwrap();
    let dyn_ = Dynamic::new(2.5, 3.0, 0.7).unwrap();
    for z in random_points(&map, 200, 1) {
        let mv = map.eval(z).unwrap();
        let g = nav.sphere_function().eval(mv.w).grad;
        let expect = -2.5 * mv.dw.conj() * g;
        let q = kin.query(&nav, z).unwrap();
        assert_eq!((q.map, q.grad_w), (mv, g), "at {z}");
        assert!(
            (q.u - expect).norm() <= 1e-15 * expect.norm(),
            "u {} vs {expect} at {z}",
            q.u
        );
        assert!((q.grad_z - mv.dw.conj() * g).norm() <= 1e-15 * q.grad_z.norm());
        let v = C64::new(0.1, -0.2);
        let qd = dyn_.query(&nav, z, v).unwrap();
        let force = expect - 0.7 * v;
        assert!(
            (qd.u - force).norm() <= 1e-15 * force.norm(),
            "force {} vs {force} at {z}",
            qd.u
        );
    }
    assert!(
        kin.query(&nav, C64::new(0.3, 0.0)).is_err(),
        "inside the obstacle must be an error"
    );
}

#[test]
fn speed_profile_cruises_and_slows_near_the_goal() {
    let map = annulus();
    let goal = C64::new(-0.5, 0.3);
    let nav = PulledBack::new(&map, goal, 6).unwrap();
    let (v, r) = (0.5, 0.05);
    let raw = Kinematic::new(1.0).unwrap();
    let norm = Kinematic::new(1.0)
        .unwrap()
        .with_speed(SpeedProfile::new(v, r).unwrap());
    let c = nav.goal_curvature();
    // Same direction everywhere, speed v wherever the raw field is well above the floor.
    for z in random_points(&map, 500, 2) {
        let (ur, un) = (
            raw.query(&nav, z).unwrap().u,
            norm.query(&nav, z).unwrap().u,
        );
        let cross = (ur.conj() * un).im / (ur.norm() * un.norm());
        assert!(
            (ur.conj() * un).re > 0.0 && cross.abs() < 1e-14,
            "direction {ur} vs {un} at {z}"
        );
        let d = (z - goal).norm();
        if d > 4.0 * r && ur.norm() > 1e3 * DEFAULT_SPEED_FLOOR * c * r {
            assert!(
                (un.norm() - v).abs() <= 1e-3 * v,
                "speed {} at {z} (raw {:.2e})",
                un.norm(),
                ur.norm()
            );
        }
        assert!(
            un.norm() <= v * (1.0 + 1e-12),
            "speed {} above v at {z}",
            un.norm()
        );
    }
    // Near the goal: speed ≈ v d / √(d² + r² e^{−d²/r²} + r²η²).
    for d in [1e-6, 1e-4, 1e-3, 0.01, 0.05] {
        for angle in [0.0, 2.0, 4.0] {
            let z = goal + C64::from_polar(d, angle);
            let un = norm.query(&nav, z).unwrap().u;
            let x = d / r;
            let expect =
                v * d / (d * d + r * r * ((-x * x).exp() + DEFAULT_SPEED_FLOOR.powi(2))).sqrt();
            // The raw field is c·(z − x_d) only to first order in d.
            let rel = (un.norm() - expect).abs() / expect;
            assert!(
                rel <= 5.0 * d,
                "d={d}: speed {} vs {expect}, rel {rel:.2e}",
                un.norm()
            );
        }
    }
    let f = SpeedProfile::new(v, r).unwrap();
    assert!(
        f.factor(0.0, 0.0, c) > 0.0 && f.factor(0.0, 10.0, c).is_finite(),
        "factor must stay positive and finite"
    );
}

fn distance_to_polyline(p: C64, path: &[C64]) -> f64 {
    path.windows(2)
        .map(|w| {
            let ab = w[1] - w[0];
            let t = if ab.norm_sqr() == 0.0 {
                0.0
            } else {
                (((p - w[0]) * ab.conj()).re / ab.norm_sqr()).clamp(0.0, 1.0)
            };
            (w[0] + t * ab - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

fn max_deviation(a: &RunRecord, b: &RunRecord) -> f64 {
    let path: Vec<C64> = b.samples.iter().map(|s| s.x).collect();
    a.samples
        .iter()
        .map(|s| distance_to_polyline(s.x, &path))
        .fold(0.0, f64::max)
}

#[test]
fn speed_normalisation_preserves_the_path() {
    let map = annulus();
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    // Dense samples of the raw path (short steps), tight tolerances for both.
    let params = SimParams {
        t_max: 1e4,
        rtol: 1e-10,
        atol: 1e-13,
        ..SimParams::default()
    };
    for start in [
        C64::new(0.85, 0.01),
        C64::new(0.0, -0.8),
        C64::new(0.3, 0.6),
    ] {
        let raw = Simulator::new(
            &nav,
            Kinematic::new(1.0).unwrap(),
            SimParams {
                max_step: 0.2,
                ..params.clone()
            },
        )
        .unwrap()
        .run(start)
        .unwrap();
        let norm = Simulator::new(
            &nav,
            Kinematic::new(1.0)
                .unwrap()
                .with_speed(SpeedProfile::new(0.5, 0.05).unwrap()),
            SimParams {
                max_step: 0.01,
                ..params.clone()
            },
        )
        .unwrap()
        .run(start)
        .unwrap();
        assert!(
            raw.reached_goal() && norm.reached_goal(),
            "{:?} {:?}",
            raw.stop,
            norm.stop
        );
        let dev = max_deviation(&norm, &raw).max(max_deviation(&raw, &norm));
        assert!(
            dev <= 1e-4,
            "from {start}: paths differ by {dev:.2e} (raw t {:.1}, {} steps; normalised t {:.2}, {} steps)",
            raw.final_time,
            raw.accepted_steps,
            norm.final_time,
            norm.accepted_steps
        );
        assert!(
            norm.final_time < raw.final_time,
            "normalised {} vs raw {}",
            norm.final_time,
            raw.final_time
        );
        println!(
            "from {start}: deviation {dev:.2e}, raw t {:.1}, normalised t {:.2}",
            raw.final_time, norm.final_time
        );
    }
}

#[test]
fn invalid_parameters_name_the_field() {
    let cases: [(Result<(), ControlError>, &str); 7] = [
        (Kinematic::new(0.0).map(|_| ()), "gain"),
        (Kinematic::new(f64::NAN).map(|_| ()), "gain"),
        (SpeedProfile::new(-1.0, 0.1).map(|_| ()), "speed"),
        (SpeedProfile::new(1.0, 0.0).map(|_| ()), "slowdown_radius"),
        (
            SpeedProfile::new(1.0, 0.1)
                .and_then(|p| p.with_floor(0.0))
                .map(|_| ()),
            "floor",
        ),
        (Dynamic::new(1.0, 0.0, 1.0).map(|_| ()), "mass"),
        (Dynamic::new(1.0, 1.0, -0.1).map(|_| ()), "damping"),
    ];
    for (result, field) in cases {
        let e = result.unwrap_err();
        assert_eq!(e.name, field, "{e}");
        println!("{e}");
    }
    assert!(
        Dynamic::new(1.0, 1.0, 0.0).is_ok(),
        "λ = 0 is allowed (no convergence)"
    );
}
