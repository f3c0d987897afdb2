//! Unicycle robots on exact maps: the steering Hessian against differences of the gradient,
//! runs that arrive with their limits kept and φ never increasing, the final-pose hand-over,
//! reversing, an acceleration limit, a start facing a wall, and the control-loop API.

use conav::C64;
use conav::control::{
    Command, Controller, ControllerError, Kinematic, Phase, Pose, RobotState, SteeringField,
    Unicycle,
};
use conav::navigation::PulledBack;
use conav::navigation::testing::{EccentricAnnulus, QuadraticImage};
use conav::sim::{RunRecord, SimParams, Simulator};
use conav::transform::Transformation;
use std::f64::consts::PI;

fn annulus_nav(map: &EccentricAnnulus) -> PulledBack<'_, EccentricAnnulus> {
    PulledBack::new(map, C64::new(-0.5, 0.3), 6).unwrap()
}

#[test]
fn steering_hessian_matches_differences_of_the_gradient() {
    let annulus = EccentricAnnulus::new(0.3, 0.4);
    let quadratic = QuadraticImage::new(C64::new(0.2, 0.1), &[(C64::new(0.4, 0.1), 0.15)]);
    let a = annulus_nav(&annulus);
    let q = PulledBack::new(&quadratic, C64::new(-0.4, -0.2), 6).unwrap();
    let fields: [&dyn SteeringField; 2] = [&a, &q];
    for (k, field) in fields.into_iter().enumerate() {
        let mut worst = 0.0f64;
        let h = 1e-5;
        for j in 0..100 {
            let x = C64::from_polar(0.85 * ((j % 10) as f64 + 0.5) / 10.0, 0.61 * j as f64);
            let (Ok(jet), Ok(_)) = (field.steering(x), field.steering(x + h)) else {
                continue;
            };
            let g = |d: C64| field.steering(x + d).map(|j| j.grad);
            let (Ok(xp), Ok(xm), Ok(yp), Ok(ym)) = (
                g(C64::new(h, 0.0)),
                g(C64::new(-h, 0.0)),
                g(C64::new(0.0, h)),
                g(C64::new(0.0, -h)),
            ) else {
                continue;
            };
            let (dx, dy) = ((xp - xm) / (2.0 * h), (yp - ym) / (2.0 * h));
            let hs = jet.hessian;
            let scale = hs.xx.abs().max(hs.yy.abs()).max(hs.xy.abs()).max(1e-3);
            let err = [dx.re - hs.xx, dx.im - hs.xy, dy.re - hs.xy, dy.im - hs.yy]
                .iter()
                .fold(0.0f64, |m, e| m.max(e.abs()))
                / scale;
            worst = worst.max(err);
        }
        eprintln!("field {k}: Hessian vs differences of ∇φ̃: {worst:.2e}");
        assert!(worst < 1e-5, "field {k}: {worst:.2e}");
    }
}

/// The checks every unicycle run must pass: limits at every sample, clearance, φ
/// non-increasing in the descent phase (with a tolerance for rounding), and the returns.
fn check_run(record: &RunRecord, u: &Unicycle, label: &str) -> (f64, f64) {
    assert_eq!(record.poses.len(), record.samples.len(), "{label}");
    let (mut vmax, mut wmax) = (0.0f64, 0.0f64);
    for p in &record.poses {
        vmax = vmax.max(p.v.abs());
        wmax = wmax.max(p.omega.abs());
        if !u.reverses() {
            assert!(p.v >= 0.0, "{label}: reversed v = {}", p.v);
        }
    }
    assert!(vmax <= u.max_speed() * (1.0 + 1e-12), "{label}: |v| {vmax}");
    assert!(
        wmax <= u.max_turn_rate() * (1.0 + 1e-12),
        "{label}: |ω| {wmax}"
    );
    assert!(record.overall_min_clearance() > 0.0, "{label}");
    let v0 = record.samples[0].lyapunov;
    for w in record.samples.windows(2) {
        assert!(
            w[1].lyapunov <= w[0].lyapunov + 1e-10 * v0,
            "{label}: V rose from {} to {} at t = {}",
            w[0].lyapunov,
            w[1].lyapunov,
            w[1].t
        );
    }
    (vmax, wmax)
}

#[test]
fn unicycles_arrive_with_limits_kept_and_phi_never_rising() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let starts = [
        (C64::new(0.85, 0.01), 0.0),
        (C64::new(0.85, 0.01), PI),
        (C64::new(0.2, -0.8), 1.0),
        (C64::new(-0.1, 0.8), -2.5),
    ];
    let params = SimParams {
        goal_tolerance: 1e-6,
        ..SimParams::default()
    };
    for reverse in [false, true] {
        for final_heading in [None, Some(0.5), Some(-3.0)] {
            let mut u = Unicycle::new(0.5, 2.0).unwrap().reversing(reverse);
            if let Some(h) = final_heading {
                u = u.with_final_heading(h).unwrap();
            }
            let sim = Simulator::new(&nav, u, params.clone()).unwrap();
            for &(x, heading) in &starts {
                let label =
                    format!("reverse {reverse}, final {final_heading:?}, from {x} θ {heading}");
                let record = sim
                    .run_pose(
                        Pose {
                            position: x,
                            heading,
                        },
                        0.0,
                    )
                    .unwrap();
                assert!(
                    record.reached_goal(),
                    "{label}: {:?} at t {}",
                    record.stop,
                    record.final_time
                );
                check_run(&record, &u, &label);
                let last = record.poses.last().unwrap();
                if let Some(h) = final_heading {
                    let err = conav::control::unicycle::wrap(last.theta - h).abs();
                    assert!(err <= 1e-3, "{label}: heading error {err:.2e}");
                }
                assert!(record.final_distance <= 1e-6, "{label}");
            }
        }
    }
}

#[test]
fn a_start_facing_the_wall_turns_on_the_spot_and_arrives() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let u = Unicycle::new(0.5, 1.0).unwrap();
    let sim = Simulator::new(&nav, u, SimParams::default()).unwrap();
    // 2e-3 from the outer circle, facing straight out.
    let x = C64::from_polar(0.998, 2.0);
    let record = sim
        .run_pose(
            Pose {
                position: x,
                heading: 2.0,
            },
            0.0,
        )
        .unwrap();
    assert!(record.reached_goal(), "{:?}", record.stop);
    check_run(&record, &u, "facing the wall");
    // It does not move until it has turned away: the first samples keep |x| ≤ 0.998.
    let moved_out = record
        .samples
        .iter()
        .map(|s| s.x.norm())
        .fold(0.0, f64::max);
    assert!(
        moved_out <= 0.998 + 1e-12,
        "moved towards the wall: {moved_out}"
    );
    assert!(record.overall_min_clearance() > 1e-3);
}

#[test]
fn an_acceleration_limit_is_kept_between_samples() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let a = 0.4;
    let u = Unicycle::new(0.5, 2.0)
        .unwrap()
        .with_max_acceleration(a)
        .unwrap();
    let sim = Simulator::new(&nav, u, SimParams::default()).unwrap();
    let record = sim
        .run_pose(
            Pose {
                position: C64::new(0.85, 0.01),
                heading: 1.0,
            },
            0.0,
        )
        .unwrap();
    assert!(record.reached_goal(), "{:?}", record.stop);
    assert!(record.overall_min_clearance() > 0.0);
    let mut worst = 0.0f64;
    for (s, p) in record.samples.windows(2).zip(record.poses.windows(2)) {
        let rate = (p[1].v - p[0].v).abs() / (s[1].t - s[0].t);
        worst = worst.max(rate);
    }
    assert!(worst <= a * (1.0 + 1e-6), "|v̇| reached {worst} > {a}");
    assert!(worst > 0.5 * a, "the limit was never active: {worst}");
}

#[test]
fn the_control_api_applies_limits_and_names_wrong_states() {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let u = Unicycle::new(0.5, 2.0)
        .unwrap()
        .with_max_acceleration(1.0)
        .unwrap()
        .with_final_heading(0.3)
        .unwrap();
    let controller = Controller::new(&nav, u.into()).unwrap();
    // A fixed-rate loop at 1 kHz with explicit Euler: arrives near the goal pose.
    let (mut pose, mut speed, dt) = (
        Pose {
            position: C64::new(0.85, 0.01),
            heading: PI,
        },
        0.0,
        1e-3,
    );
    for _ in 0..60_000 {
        let Command::Unicycle { v, omega } = controller
            .command(RobotState::Pose { pose, speed }, dt)
            .unwrap()
        else {
            panic!("not a unicycle command");
        };
        assert!(
            (v - speed).abs() <= 1.0 * dt * (1.0 + 1e-9),
            "acceleration {v} after {speed}"
        );
        assert!(v.abs() <= 0.5 && omega.abs() <= 2.0);
        pose.position += dt * v * C64::from_polar(1.0, pose.heading);
        pose.heading += dt * omega;
        speed = v;
        assert!(map.locate(pose.position) == conav::transform::Location::Inside);
    }
    let err = (pose.position - nav.goal()).norm();
    let herr = conav::control::unicycle::wrap(pose.heading - 0.3).abs();
    assert!(
        err < 1e-3 && herr < 1e-2,
        "loop ended {err:.2e} from the goal, heading off {herr:.2e}"
    );
    let Controller::Unicycle(law) = &controller else {
        unreachable!()
    };
    assert_eq!(law.law(pose).unwrap().phase, Phase::FinalPose);
    // Wrong state kinds are errors, not panics.
    let point = RobotState::Point {
        position: C64::new(0.85, 0.01),
        velocity: C64::new(0.0, 0.0),
    };
    assert!(matches!(
        controller.command(point, dt),
        Err(ControllerError::WrongState { .. })
    ));
    let kinematic = Controller::new(&nav, Kinematic::new(1.0).unwrap().into())
        .unwrap()
        .with_max_speed(0.01);
    let Command::Velocity(u) = kinematic.command(point, dt).unwrap() else {
        panic!()
    };
    assert!(
        u.norm() <= 0.01 * (1.0 + 1e-12) && u.norm() > 0.0,
        "|u| = {}",
        u.norm()
    );
    let pose_state = RobotState::Pose { pose, speed: 0.0 };
    assert!(matches!(
        kinematic.command(pose_state, dt),
        Err(ControllerError::WrongState { .. })
    ));
}

#[test]
fn bad_limits_are_named() {
    for (v, w, name) in [
        (0.0, 1.0, "max_speed"),
        (-1.0, 1.0, "max_speed"),
        (f64::NAN, 1.0, "max_speed"),
        (1.0, 0.0, "max_turn_rate"),
        (1.0, f64::INFINITY, "max_turn_rate"),
    ] {
        let e = Unicycle::new(v, w).unwrap_err();
        assert_eq!(e.name, name, "{v}, {w}");
    }
    assert_eq!(
        Unicycle::new(1.0, 1.0)
            .unwrap()
            .with_final_heading(f64::NAN)
            .unwrap_err()
            .name,
        "final_heading"
    );
    assert_eq!(
        Unicycle::new(1.0, 1.0)
            .unwrap()
            .with_max_acceleration(-2.0)
            .unwrap_err()
            .name,
        "max_acceleration"
    );
    // The simulator refuses a point start for a unicycle and a pose for a point robot.
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let sim = Simulator::new(&nav, Unicycle::new(1.0, 1.0).unwrap(), SimParams::default()).unwrap();
    assert!(sim.run(C64::new(0.85, 0.01)).is_err());
    assert!(
        sim.run_pose(
            Pose {
                position: C64::new(0.85, 0.01),
                heading: f64::NAN
            },
            0.0
        )
        .is_err()
    );
    let k = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), SimParams::default()).unwrap();
    assert!(
        k.run_pose(
            Pose {
                position: C64::new(0.85, 0.01),
                heading: 0.0
            },
            0.0
        )
        .is_err()
    );
}

#[test]
fn with_an_acceleration_limit_phi_never_rises_either() {
    // With max_acceleration, v is a state that lags the law. The heading feed-forward uses that
    // measured speed (ė = −k e while |ω| is within its limit), the slow-down radius is at least
    // v_max²/a and the speed at most √(2 a d), so v cos e stays ≥ 0: φ̃ never rises
    // (check_run), from headings all round, down to a = 0.1 ≪ v_max ω_max = 1. (With the first
    // two alone, a = 0.1 let φ̃ rise by up to 9e-4 within 0.06 of the goal.)
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = annulus_nav(&map);
    let mut worst_rise = 0.0f64;
    let mut runs = 0;
    for a in [0.1, 0.5, 3.0] {
        for reverse in [false, true] {
            let u = Unicycle::new(0.5, 2.0)
                .unwrap()
                .reversing(reverse)
                .with_max_acceleration(a)
                .unwrap();
            let sim = Simulator::new(&nav, u, SimParams::default()).unwrap();
            for (x, heading) in [
                (C64::new(0.85, 0.01), 0.0),
                (C64::new(0.85, 0.01), 2.0),
                (C64::new(0.2, -0.8), 1.0),
                (C64::new(-0.1, 0.8), -2.5),
                (C64::new(0.55, 0.6), 0.7),
                (C64::from_polar(0.998, 2.0), 2.0),
            ] {
                let label = format!("a {a}, reverse {reverse}, from {x} θ {heading}");
                let record = sim
                    .run_pose(
                        Pose {
                            position: x,
                            heading,
                        },
                        0.0,
                    )
                    .unwrap();
                assert!(
                    record.reached_goal(),
                    "{label}: {:?} at t {}",
                    record.stop,
                    record.final_time
                );
                for w in record.samples.windows(2) {
                    worst_rise = worst_rise.max(w[1].lyapunov - w[0].lyapunov);
                }
                check_run(&record, &u, &label);
                runs += 1;
            }
        }
    }
    eprintln!("acceleration-limited unicycles: {runs} runs, largest rise of φ̃ {worst_rise:.1e}");
}
