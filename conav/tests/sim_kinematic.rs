//! Kinematic runs (Proposition 4): arrival with positive clearance, monotone Lyapunov function,
//! stall at a saddle, safety and error handling, observers and work counts.

use conav::C64;
use conav::control::{Kinematic, RobotModel, SpeedProfile};
use conav::navigation::testing::{CountingMap, EccentricAnnulus, IdentityMap};
use conav::navigation::{CriticalPointParams, PulledBack, check_critical_points};
use conav::sim::{Flow, Progress, RunRecord, SimError, SimParams, Simulator, Start, StopReason};
use conav::transform::{BoundaryRole, EvalError, Location, MapValue, SphereWorld, Transformation};

fn annulus() -> EccentricAnnulus {
    EccentricAnnulus::new(0.3, 0.4)
}

fn three_disks() -> IdentityMap {
    IdentityMap::new(&[
        (C64::new(0.5, 0.0), 0.2),
        (C64::new(-0.4, 0.3), 0.15),
        (C64::new(-0.1, -0.55), 0.2),
    ])
}

/// The raw field (slow: |u| ~ 1e-3 in large regions, hence t_max 10⁴) and a speed-normalised one.
fn robots() -> [(&'static str, RobotModel, SimParams); 2] {
    [
        (
            "raw K=1",
            Kinematic::new(1.0).unwrap().into(),
            SimParams {
                t_max: 1e4,
                ..SimParams::default()
            },
        ),
        (
            "speed 0.5, r 0.05",
            speed_robot().into(),
            SimParams::default(),
        ),
    ]
}

fn speed_robot() -> Kinematic {
    Kinematic::new(1.0)
        .unwrap()
        .with_speed(SpeedProfile::new(0.5, 0.05).unwrap())
}

fn describe(r: &RunRecord) -> String {
    format!(
        "start {} stop {:?} t {:.3} dist {:.2e} clear {:?} steps {}/{}/{} evals {}",
        r.start.position,
        r.stop,
        r.final_time,
        r.final_distance,
        r.min_clearance,
        r.accepted_steps,
        r.rejected_steps,
        r.unsafe_steps,
        r.evaluations
    )
}

/// Largest increase of the Lyapunov function between consecutive samples.
fn worst_increase(r: &RunRecord) -> f64 {
    r.samples
        .windows(2)
        .map(|w| w[1].lyapunov - w[0].lyapunov)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn check_arrival<T: Transformation + ?Sized>(map: &T, r: &RunRecord, what: &str) {
    assert_eq!(r.stop, StopReason::GoalReached, "{what}: {}", describe(r));
    assert!(r.reached_goal());
    assert!(r.final_distance <= 1e-6, "{what}: {}", describe(r));
    assert_eq!(
        r.min_clearance.len(),
        map.sphere_world().obstacles.len() + 1
    );
    assert!(
        r.min_clearance.iter().all(|&c| c > 0.0),
        "{what}: clearance {:?}",
        r.min_clearance
    );
    assert_eq!(
        r.samples.len(),
        r.accepted_steps + 1,
        "{what}: one sample per accepted step"
    );
    for s in &r.samples {
        assert_eq!(
            map.locate(s.x),
            Location::Inside,
            "{what}: sample {s:?} not inside"
        );
        assert!(
            s.phi < 1.0 && s.phi >= 0.0,
            "{what}: phi {} at {}",
            s.phi,
            s.x
        );
    }
    // V = φ∘T decreases monotonically up to integration error.
    let (first, last) = (r.samples[0].lyapunov, r.last().lyapunov);
    let inc = worst_increase(r);
    assert!(
        inc <= 1e-10 * first,
        "{what}: Lyapunov function increased by {inc:.2e}: {}",
        describe(r)
    );
    assert!(
        last < 1e-10 * first.max(1e-300) + 1e-10,
        "{what}: V {first} -> {last}"
    );
}

#[test]
fn annulus_runs_reach_the_goal_safely() {
    let map = annulus();
    let goal = C64::new(-0.5, 0.3);
    let nav = PulledBack::new(&map, goal, 6).unwrap();
    let starts = [
        C64::new(0.85, 0.01),
        C64::new(0.0, -0.8),
        C64::new(0.95, 0.0),
        C64::new(-0.9, -0.2),
        C64::new(0.3, 0.6),
        C64::new(0.72, -0.4),
    ];
    for (name, robot, params) in robots() {
        let sim = Simulator::new(&nav, robot, params).unwrap();
        for start in starts {
            let r = sim.run(start).unwrap();
            check_arrival(&map, &r, &format!("annulus {name} from {start}"));
            // The sample velocity is the control input at the sample.
            let s = r.samples[r.samples.len() / 2];
            let RobotModel::Kinematic(k) = robot else {
                unreachable!()
            };
            let u = k.query(&nav, s.x).unwrap().u;
            assert!(
                (s.v - u).norm() <= 1e-12 * u.norm(),
                "sample v {} vs u {u}",
                s.v
            );
        }
    }
}

#[test]
fn three_disk_runs_reach_the_goal_safely() {
    let map = three_disks();
    let goal = C64::new(0.1, 0.4);
    let nav = PulledBack::new(&map, goal, 6).unwrap();
    let starts = [
        C64::new(0.85, -0.1),
        C64::new(-0.75, 0.45),
        C64::new(-0.1, -0.85),
        C64::new(-0.45, -0.2),
        C64::new(0.5, -0.4),
    ];
    for (name, robot, params) in robots() {
        let sim = Simulator::new(&nav, robot, params).unwrap();
        for start in starts {
            let r = sim.run(start).unwrap();
            check_arrival(&map, &r, &format!("three disks {name} from {start}"));
        }
    }
}

#[test]
fn start_on_a_saddles_stable_manifold_stalls() {
    // One disk on the real axis, goal on the right, start on the left: the real axis is the
    // stable manifold of the saddle behind the disk.
    let map = IdentityMap::new(&[(C64::new(0.0, 0.0), 0.3)]);
    let goal = C64::new(0.7, 0.0);
    let nav = PulledBack::new(&map, goal, 6).unwrap();
    let report = check_critical_points(nav.sphere_function(), &CriticalPointParams::default());
    assert!(report.ok && report.saddles.len() == 1, "{report:?}");
    let saddle = report.saddles[0].w;
    assert!(
        saddle.re < 0.0 && saddle.im.abs() < 1e-12,
        "saddle {saddle}"
    );
    for (name, robot, params) in robots() {
        let sim = Simulator::new(&nav, robot, params).unwrap();
        let r = sim.run(C64::new(-0.7, 0.0)).unwrap();
        let end = r.last().x;
        assert_eq!(r.stop, StopReason::Stalled, "{name}: {}", describe(&r));
        assert!(!r.reached_goal());
        assert!(
            (end - saddle).norm() < 1e-4,
            "{name}: stalled at {end}, saddle {saddle}"
        );
        assert!(r.final_distance > 1.0, "{name}: {}", describe(&r));
        let inc = worst_increase(&r);
        assert!(
            inc <= 1e-10 * r.samples[0].lyapunov,
            "{name}: V increased by {inc:.2e}"
        );
    }
    // Off the manifold the robot goes round the disk.
    let (name, robot, params) = robots()[1].clone();
    let sim = Simulator::new(&nav, robot, params).unwrap();
    let r = sim.run(C64::new(-0.7, 1e-3)).unwrap();
    check_arrival(&map, &r, &format!("{name} off the stable manifold"));
}

#[test]
fn starts_close_to_a_boundary_are_safe() {
    let map = annulus();
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    for (name, robot, params) in robots() {
        let sim = Simulator::new(&nav, robot, params).unwrap();
        for (gap, angle) in [(1e-6, 0.3), (1e-9, 2.0), (1e-4, -1.0)] {
            let inner = C64::new(map.c, 0.0) + C64::from_polar(map.r + gap, angle);
            let outer = C64::from_polar(1.0 - gap, angle + 0.5);
            for start in [inner, outer] {
                let r = sim.run(start).unwrap();
                check_arrival(&map, &r, &format!("{name} from {start} (gap {gap:e})"));
                let first = r
                    .min_clearance
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    first >= 0.5 * gap,
                    "{name}: clearance {first:e} below half the start gap {gap:e}"
                );
            }
        }
    }
}

#[test]
fn evaluations_are_counted_and_the_map_is_not_rebuilt() {
    let map = CountingMap::new(annulus());
    let mut nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let robot = speed_robot();
    let r = Simulator::new(&nav, robot, SimParams::default())
        .unwrap()
        .run(C64::new(0.0, -0.8))
        .unwrap();
    assert_eq!(
        map.evals(),
        1 + r.evaluations,
        "goal + run: {}",
        describe(&r)
    );
    // A new goal: one more evaluation, then the run.
    nav.set_goal(C64::new(0.8, 0.3)).unwrap();
    let before = map.evals();
    assert_eq!(before, 2 + r.evaluations);
    let r2 = Simulator::new(&nav, robot, SimParams::default())
        .unwrap()
        .run(C64::new(0.0, -0.8))
        .unwrap();
    assert!(
        r2.reached_goal() && (r2.goal - C64::new(0.8, 0.3)).norm() == 0.0,
        "{}",
        describe(&r2)
    );
    assert_eq!(map.evals(), before + r2.evaluations);
}

#[test]
fn observer_sees_every_step_and_can_cancel() {
    let map = annulus();
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let sim = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), SimParams::default()).unwrap();
    let mut seen = Vec::new();
    let r = sim
        .run_observed(C64::new(0.0, -0.8), &mut |p: &Progress<'_>| {
            seen.push((p.sample.t, p.accepted_steps, p.distance_to_goal));
            Flow::Continue
        })
        .unwrap();
    assert_eq!(seen.len(), r.accepted_steps, "{}", describe(&r));
    assert!(
        seen.windows(2)
            .all(|w| w[1].0 > w[0].0 && w[1].1 == w[0].1 + 1)
    );
    let r = sim
        .run_observed(C64::new(0.0, -0.8), &mut |p: &Progress<'_>| {
            if p.accepted_steps == 5 {
                Flow::Stop
            } else {
                Flow::Continue
            }
        })
        .unwrap();
    assert_eq!(
        (r.stop, r.accepted_steps),
        (StopReason::Cancelled, 5),
        "{}",
        describe(&r)
    );
}

#[test]
fn time_limit_ends_exactly_at_t_max() {
    let map = annulus();
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let params = SimParams {
        t_max: 1.0,
        ..SimParams::default()
    };
    let r = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), params)
        .unwrap()
        .run(C64::new(0.85, 0.01))
        .unwrap();
    assert_eq!(r.stop, StopReason::TimeLimit, "{}", describe(&r));
    assert_eq!(r.final_time, 1.0, "{}", describe(&r));
}

#[test]
fn invalid_starts_and_params_are_errors() {
    let map = annulus();
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let sim = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), SimParams::default()).unwrap();
    let e = sim.run(C64::new(0.35, 0.0)).unwrap_err();
    assert_eq!(
        e,
        SimError::StartNotInside {
            start: C64::new(0.35, 0.0),
            location: Location::Outside(BoundaryRole::Obstacle(0))
        }
    );
    let e = sim.run(C64::new(1.0, 0.0)).unwrap_err();
    assert!(
        matches!(
            e,
            SimError::StartNotInside {
                location: Location::OnBoundary(BoundaryRole::Outer),
                ..
            }
        ),
        "{e:?}"
    );
    let e = sim
        .run(Start {
            position: C64::new(0.0, -0.8),
            velocity: C64::new(0.1, 0.0),
        })
        .unwrap_err();
    assert!(matches!(e, SimError::VelocityForKinematic { .. }), "{e:?}");
    for (params, field) in [
        (
            SimParams {
                rtol: -1.0,
                ..SimParams::default()
            },
            "rtol",
        ),
        (
            SimParams {
                t_max: f64::NAN,
                ..SimParams::default()
            },
            "t_max",
        ),
        (
            SimParams {
                clearance_fraction: 1.0,
                ..SimParams::default()
            },
            "clearance_fraction",
        ),
        (
            SimParams {
                initial_step: Some(0.0),
                ..SimParams::default()
            },
            "initial_step",
        ),
    ] {
        let e = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), params).unwrap_err();
        assert!(
            matches!(e, SimError::InvalidParams { name, .. } if name == field),
            "{field}: {e:?}"
        );
        println!("{e}");
    }
}

/// The annulus, with a "phantom" disk that `locate` declares outside (and `clearances` does
/// not know about) across the robot's path.
struct Phantom {
    inner: EccentricAnnulus,
    center: C64,
    radius: f64,
}

impl Transformation for Phantom {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        self.inner.eval(z)
    }
    fn sphere_world(&self) -> &SphereWorld {
        self.inner.sphere_world()
    }
    fn locate(&self, z: C64) -> Location {
        if (z - self.center).norm() < self.radius {
            Location::Outside(BoundaryRole::Obstacle(0))
        } else {
            self.inner.locate(z)
        }
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        self.inner.clearances(z, out)
    }
}

#[test]
fn a_region_locate_forbids_is_never_entered() {
    let map = Phantom {
        inner: annulus(),
        center: C64::new(-0.3, -0.4),
        radius: 0.08,
    };
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    // The unphantomed run from this start crosses the phantom disk.
    let plain_map = annulus();
    let plain = PulledBack::new(&plain_map, C64::new(-0.5, 0.3), 6).unwrap();
    let start = C64::new(0.0, -0.8);
    let plain_run = Simulator::new(&plain, Kinematic::new(1.0).unwrap(), SimParams::default())
        .unwrap()
        .run(start)
        .unwrap();
    assert!(
        plain_run
            .samples
            .iter()
            .any(|s| (s.x - map.center).norm() < map.radius),
        "fixture: the plain path should cross the phantom disk"
    );
    let mut last = C64::new(0.0, 0.0);
    let result = Simulator::new(&nav, Kinematic::new(1.0).unwrap(), SimParams::default())
        .unwrap()
        .run_observed(start, &mut |p: &Progress<'_>| {
            assert!(
                (p.sample.x - map.center).norm() >= map.radius,
                "accepted a forbidden point {}",
                p.sample.x
            );
            last = p.sample.x;
            Flow::Continue
        });
    match result {
        Err(SimError::StepSizeUnderflow { x, h, .. }) => {
            let gap = (x - map.center).norm() - map.radius;
            assert!(
                (0.0..1e-6).contains(&gap),
                "stopped {gap:e} from the forbidden disk, h {h:e}"
            );
            assert_eq!(x, last);
        }
        other => panic!("expected StepSizeUnderflow at the forbidden disk, got {other:?}"),
    }
}

/// The annulus, whose `clearances` claim x > 0.5 is outside while `locate` says inside.
struct Inconsistent(EccentricAnnulus);

impl Transformation for Inconsistent {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        self.0.eval(z)
    }
    fn sphere_world(&self) -> &SphereWorld {
        self.0.sphere_world()
    }
    fn locate(&self, z: C64) -> Location {
        self.0.locate(z)
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        self.0.clearances(z, out);
        if z.re > 0.5 {
            out[0] = -1e-3;
        }
    }
}

#[test]
fn leaving_the_workspace_is_an_error_not_a_result() {
    let map = Inconsistent(annulus());
    let nav = PulledBack::new(&map, C64::new(0.8, 0.3), 6).unwrap();
    let e = Simulator::new(&nav, speed_robot(), SimParams::default())
        .unwrap()
        .run(C64::new(0.0, -0.8))
        .unwrap_err();
    match e {
        SimError::LeftWorkspace {
            x,
            boundary,
            clearance,
            ..
        } => {
            assert!(
                x.re > 0.5 && boundary == BoundaryRole::Outer && clearance < 0.0,
                "{e:?}"
            );
            println!("{e}");
        }
        other => panic!("expected LeftWorkspace, got {other:?}"),
    }
}
