//! Dynamic runs (Proposition 5): arrival at rest with positive clearance, monotone energy,
//! energy conservation without damping, heavy damping approaching the kinematic path.

use conav::C64;
use conav::control::{Dynamic, Kinematic};
use conav::navigation::PulledBack;
use conav::navigation::testing::{EccentricAnnulus, IdentityMap};
use conav::sim::{RunRecord, SimParams, Simulator, Start, StopReason};
use conav::transform::{Location, Transformation};

fn describe(r: &RunRecord) -> String {
    format!(
        "start {} stop {:?} t {:.3} dist {:.2e} |v| {:.2e} clear {:?} steps {}/{}/{}",
        r.start.position,
        r.stop,
        r.final_time,
        r.final_distance,
        r.last().v.norm(),
        r.min_clearance,
        r.accepted_steps,
        r.rejected_steps,
        r.unsafe_steps
    )
}

fn worst_increase(r: &RunRecord) -> f64 {
    r.samples
        .windows(2)
        .map(|w| w[1].lyapunov - w[0].lyapunov)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn check_arrival<T: Transformation + ?Sized>(map: &T, robot: &Dynamic, r: &RunRecord, what: &str) {
    assert_eq!(r.stop, StopReason::GoalReached, "{what}: {}", describe(r));
    assert!(
        r.final_distance <= 1e-6 && r.last().v.norm() <= 1e-6,
        "{what}: {}",
        describe(r)
    );
    assert!(
        r.min_clearance.iter().all(|&c| c > 0.0),
        "{what}: {}",
        describe(r)
    );
    for s in &r.samples {
        assert_eq!(map.locate(s.x), Location::Inside, "{what}: sample {s:?}");
        // The plain law's energy K φ̃ + ½ m |v|² (the goal curvature and 1 − φ̃ are the
        // normalised law's).
        assert!(robot.speed_profile().is_none(), "{what}: a plain-law test");
        let e = robot.energy(1.0, s.phi, 1.0 - s.phi, s.v);
        assert!(
            (e - s.lyapunov).abs() <= 1e-15 * e.max(1e-300),
            "{what}: energy {e} vs {}",
            s.lyapunov
        );
    }
    let v0 = r.samples[0].lyapunov;
    let inc = worst_increase(r);
    assert!(
        inc <= 1e-10 * v0,
        "{what}: energy increased by {inc:.2e} (V0 {v0}): {}",
        describe(r)
    );
    // Energy bound of Proposition 5: K φ(x(t)) ≤ V(0) < K, so φ stays below its boundary value 1.
    let max_phi = r.samples.iter().map(|s| s.phi).fold(0.0, f64::max);
    assert!(
        robot.gain() * max_phi <= v0 * (1.0 + 1e-10),
        "{what}: K max φ {} above V0 {v0}",
        robot.gain() * max_phi
    );
}

#[test]
fn annulus_and_three_disk_runs_arrive_at_rest() {
    let annulus = EccentricAnnulus::new(0.3, 0.4);
    let disks = IdentityMap::new(&[
        (C64::new(0.5, 0.0), 0.2),
        (C64::new(-0.4, 0.3), 0.15),
        (C64::new(-0.1, -0.55), 0.2),
    ]);
    let cases: [(&str, &dyn Transformation, C64, Vec<C64>); 2] = [
        (
            "annulus",
            &annulus,
            C64::new(-0.5, 0.3),
            vec![
                C64::new(0.85, 0.01),
                C64::new(0.0, -0.8),
                C64::new(0.95, 0.0),
            ],
        ),
        (
            "three disks",
            &disks,
            C64::new(0.1, 0.4),
            vec![
                C64::new(0.85, -0.1),
                C64::new(-0.75, 0.45),
                C64::new(-0.45, -0.2),
            ],
        ),
    ];
    // Under-damped (λ = 0.5, 1) and well damped (λ = 2) robots, K = 1, m = 1 (the paper's
    // m = 1 kg, K = 1).
    for (name, map, goal, starts) in cases {
        let nav = PulledBack::new(map, goal, 6).unwrap();
        for damping in [0.5, 1.0, 2.0] {
            let robot = Dynamic::new(1.0, 1.0, damping).unwrap();
            let params = SimParams {
                t_max: 2000.0,
                ..SimParams::default()
            };
            let sim = Simulator::new(&nav, robot, params).unwrap();
            for &start in &starts {
                let r = sim.run(start).unwrap();
                println!("{name} λ={damping}: {}", describe(&r));
                check_arrival(map, &robot, &r, &format!("{name} λ={damping} from {start}"));
            }
        }
    }
}

#[test]
fn energy_is_conserved_without_damping() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let robot = Dynamic::new(1.0, 1.0, 0.0).unwrap();
    let params = SimParams {
        t_max: 50.0,
        rtol: 1e-9,
        atol: 1e-12,
        ..SimParams::default()
    };
    let r = Simulator::new(&nav, robot, params)
        .unwrap()
        .run(C64::new(0.0, -0.8))
        .unwrap();
    assert_eq!(r.stop, StopReason::TimeLimit, "{}", describe(&r));
    let v0 = r.samples[0].lyapunov;
    let drift = r
        .samples
        .iter()
        .map(|s| (s.lyapunov - v0).abs())
        .fold(0.0, f64::max);
    println!(
        "λ = 0: energy drift {drift:.2e} of V0 {v0} over t = 50; {}",
        describe(&r)
    );
    assert!(
        drift <= 1e-6 * v0,
        "energy drift {drift:.2e} of V0 {v0}: {}",
        describe(&r)
    );
    assert!(r.min_clearance.iter().all(|&c| c > 0.0), "{}", describe(&r));
}

#[test]
fn heavy_damping_tracks_the_kinematic_path() {
    // m ẍ = −K∇φ̃ − λẋ with K = λ approaches ẋ = −∇φ̃ as λ grows (the paper's Fig. 4).
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let start = C64::new(0.0, -0.8);
    let tight = SimParams {
        t_max: 1e4,
        rtol: 1e-9,
        atol: 1e-12,
        max_step: 0.5,
        ..SimParams::default()
    };
    let kin = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), tight.clone())
        .unwrap()
        .run(start)
        .unwrap();
    assert!(kin.reached_goal(), "{}", describe(&kin));
    let path: Vec<C64> = kin.samples.iter().map(|s| s.x).collect();
    let mut deviations = Vec::new();
    for lambda in [3.0, 10.0, 30.0] {
        let robot = Dynamic::new(lambda, 1.0, lambda).unwrap();
        let r = Simulator::new(&nav, robot, tight.clone())
            .unwrap()
            .run(start)
            .unwrap();
        assert!(r.reached_goal(), "λ={lambda}: {}", describe(&r));
        let dev = r
            .samples
            .iter()
            .map(|s| distance_to_polyline(s.x, &path))
            .fold(0.0, f64::max);
        deviations.push(dev);
    }
    println!("deviation from the kinematic path for λ = K = 3, 10, 30: {deviations:?}");
    assert!(
        deviations.windows(2).all(|w| w[1] < w[0]) && deviations[2] < 0.01,
        "path deviation from the kinematic path for λ = 3, 10, 30: {deviations:?}"
    );
}

#[test]
fn nonzero_initial_velocity_is_accepted() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let robot = Dynamic::new(1.0, 1.0, 1.0).unwrap();
    let start = Start {
        position: C64::new(0.0, -0.8),
        velocity: C64::new(0.05, 0.02),
    };
    let r = Simulator::new(
        &nav,
        robot,
        SimParams {
            t_max: 2000.0,
            ..SimParams::default()
        },
    )
    .unwrap()
    .run(start)
    .unwrap();
    check_arrival(&map, &robot, &r, "initial velocity");
    assert_eq!(r.samples[0].v, start.velocity);
}

#[test]
fn start_on_a_saddles_stable_manifold_stalls() {
    let map = IdentityMap::new(&[(C64::new(0.0, 0.0), 0.3)]);
    let nav = PulledBack::new(&map, C64::new(0.7, 0.0), 6).unwrap();
    let robot = Dynamic::new(1.0, 1.0, 2.0).unwrap();
    let params = SimParams {
        t_max: 2000.0,
        ..SimParams::default()
    };
    let r = Simulator::new(&nav, robot, params)
        .unwrap()
        .run(C64::new(-0.7, 0.0))
        .unwrap();
    assert_eq!(r.stop, StopReason::Stalled, "{}", describe(&r));
    assert!(
        r.final_distance > 1.0 && r.last().x.im == 0.0,
        "{}",
        describe(&r)
    );
}

fn distance_to_polyline(p: C64, path: &[C64]) -> f64 {
    path.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let ab = b - a;
            let t = if ab.norm_sqr() == 0.0 {
                0.0
            } else {
                (((p - a) * ab.conj()).re / ab.norm_sqr()).clamp(0.0, 1.0)
            };
            (a + t * ab - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}
