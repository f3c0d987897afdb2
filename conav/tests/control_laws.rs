//! The feedback laws: u against an independent computation, the speed profile's magnitude,
//! direction and path preservation, the normalised dynamic law's force against the gradient
//! of its potential and its runs (energy, speed, arrival), and parameter validation.

use conav::C64;
use conav::control::{
    ControlError, DEFAULT_BARRIER_OFFSET, DEFAULT_SPEED_FLOOR, Dynamic, Kinematic, SpeedProfile,
};
use conav::navigation::testing::EccentricAnnulus;
use conav::navigation::{FunctionKind, PulledBack};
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

/// Ψ(φ̃(z)) = ln((1 + δ)/(1 − φ̃ + δ)), with 1 − φ̃ computed without cancellation (checked
/// against 1 − φ̃ where that has all its digits).
fn potential(nav: &PulledBack<'_, EccentricAnnulus>, z: C64) -> f64 {
    let (value, complement) = nav.eval_complement(z).unwrap();
    if value.phi < 0.5 {
        assert!(
            (complement - (1.0 - value.phi)).abs() <= 4e-16,
            "1 − φ̃ = {complement} vs {} at {z}",
            1.0 - value.phi
        );
    }
    ((1.0 + DEFAULT_BARRIER_OFFSET) / (complement + DEFAULT_BARRIER_OFFSET)).ln()
}

#[test]
fn normalised_dynamic_force_is_the_potential_gradient_plus_damping() {
    let map = annulus();
    let goal = C64::new(-0.5, 0.3);
    for kind in [FunctionKind::KoditschekRimon, FunctionKind::Harmonic] {
        let nav = PulledBack::with_function(&map, goal, kind, 6).unwrap();
        let (m, v, r) = (2.0, 0.5, 0.05);
        let law = Dynamic::new(1.5, m, 0.0)
            .unwrap()
            .with_speed(SpeedProfile::new(v, r).unwrap());
        let c = nav.goal_curvature();
        let k = law.stiffness(c);
        // The well K c |x − x_d|²/2 of mass m rings at the rate v/r (times √gain).
        assert!(
            (k * c - 1.5 * m * (v / r) * (v / r)).abs() <= 1e-13 * k * c,
            "{kind}: K c = {} vs {}",
            k * c,
            1.5 * m * (v / r) * (v / r)
        );
        let mut worst = 0.0f64;
        for z in random_points(&map, 200, 7) {
            let mut out = Vec::new();
            map.clearances(z, &mut out);
            if out.iter().copied().fold(f64::INFINITY, f64::min) < 0.02 {
                continue;
            }
            // At rest the force is −K ∇Ψ(φ̃): central differences of Ψ(φ̃).
            let h = 1e-5;
            let grad = C64::new(
                potential(&nav, z + h) - potential(&nav, z - h),
                potential(&nav, z + C64::new(0.0, h)) - potential(&nav, z - C64::new(0.0, h)),
            ) / (2.0 * h);
            let f = law.query(&nav, z, C64::new(0.0, 0.0)).unwrap().u;
            let err = (f + k * grad).norm() / (k * grad.norm()).max(1e-300);
            worst = worst.max(err);
            // Moving, the rest of the force is a damping: (F + K∇Ψ)·v = −λ|v|² < 0, and
            // λ ≥ K|∇Ψ|/v (the cruise balance).
            let vel = C64::new(0.3, -0.1);
            let extra = law.query(&nav, z, vel).unwrap().u - f;
            let lambda = -(extra.conj() * vel).re / vel.norm_sqr();
            assert!(
                (extra + lambda * vel).norm() <= 1e-12 * extra.norm(),
                "{kind}: the velocity part {extra} is not along −v at {z}"
            );
            assert!(
                lambda >= k * grad.norm() / v * (1.0 - 1e-6),
                "{kind}: λ = {lambda} below K|∇Ψ|/v = {} at {z}",
                k * grad.norm() / v
            );
        }
        assert!(
            worst < 1e-5,
            "{kind}: force vs −K∇Ψ: relative error {worst:.2e}"
        );
    }
}

#[test]
fn normalised_dynamic_robots_cruise_arrive_and_never_gain_energy() {
    let map = annulus();
    let goal = C64::new(-0.5, 0.3);
    let (v, r) = (0.5, 0.05);
    // Starts with the goal in plain sight (the segment to the goal is free), so the shortest
    // path is the segment and the ideal time is its length / v.
    let starts = [
        C64::new(-0.5, -0.6),
        C64::new(0.2, 0.8),
        C64::new(-0.9, 0.0),
    ];
    for kind in [FunctionKind::KoditschekRimon, FunctionKind::Harmonic] {
        let nav = PulledBack::with_function(&map, goal, kind, 6).unwrap();
        for &x in &starts {
            let seg_free = (0..=200).all(|i| {
                let p = x + (goal - x) * (i as f64 / 200.0);
                map.locate(p) == Location::Inside
            });
            assert!(seg_free, "test setup: {x} does not see the goal");
            let law = Dynamic::new(1.0, 1.0, 0.0)
                .unwrap()
                .with_speed(SpeedProfile::new(v, r).unwrap());
            let sim = Simulator::new(&nav, law, SimParams::default()).unwrap();
            let rec = sim.run(x).unwrap();
            let label = format!("{kind} from {x}");
            assert!(
                rec.reached_goal(),
                "{label}: {:?} at t {}",
                rec.stop,
                rec.final_time
            );
            assert!(rec.overall_min_clearance() > 0.0, "{label}");
            let e0 = rec.samples[0].lyapunov;
            for w in rec.samples.windows(2) {
                assert!(
                    w[1].lyapunov <= w[0].lyapunov + 1e-10 * e0,
                    "{label}: energy rose from {} to {} at t = {}",
                    w[0].lyapunov,
                    w[1].lyapunov,
                    w[1].t
                );
            }
            let top = rec.samples.iter().fold(0.0f64, |a, s| a.max(s.v.norm()));
            let ideal = (x - goal).norm() / v;
            let near = rec
                .samples
                .iter()
                .find(|s| (s.x - goal).norm() <= r)
                .map_or(f64::NAN, |s| s.t);
            eprintln!(
                "{label}: t {:.3} (within r at {near:.3}), ideal {ideal:.3}, top speed {top:.3}, {} samples",
                rec.final_time,
                rec.samples.len()
            );
            assert!(
                top <= 1.2 * v && top >= 0.8 * v,
                "{label}: top speed {top} for a cruise speed {v}"
            );
            // Cruise at v to within r of the goal, then a critically damped stop at the rate
            // v/r (from r to 1e-6: about 14 r/v).
            assert!(
                near <= 1.25 * ideal,
                "{label}: within r of the goal at t = {near} for an ideal {ideal}"
            );
            assert!(
                rec.final_time - near <= 20.0 * r / v,
                "{label}: the stop took {} > 20 r/v",
                rec.final_time - near
            );
        }
    }
}
