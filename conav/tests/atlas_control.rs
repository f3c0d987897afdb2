//! The real-time atlas controller ([`AtlasController`]) on the three-rooms sample (robot radius
//! 0.2, the shipped scene's goal and robots: two kinematic, a unicycle, a dynamic one).
//!
//! * Driven by a fixed-step integrator from every start, it reaches the goal, hands over only
//!   inside the switching balls, in route order, one stage at a time, never back, and keeps
//!   the robot radius from every blocked cell.
//! * Its commands equal [`AtlasMission`]'s law at the mission's own states: bit for bit against
//!   the simulator's recorded velocities (kinematic) and turn rates (unicycle), and against the
//!   mission's stage navigation functions and laws (dynamic: the record has no force).
//! * Bad input (NaN, a position outside every chart, outside the current chart, a state of the
//!   wrong kind) is a clear error that leaves the stage as it was; a re-plan from elsewhere is
//!   the route a new controller would take.

use conav::C64;
use conav::atlas::{Atlas, samples};
use conav::control::{Command, Pose, RobotState};
use conav::mission::atlas::{build_atlas, plan_atlas};
use conav::mission::stage::stage_model;
use conav::mission::{
    AtlasControlError, AtlasController, AtlasMission, AtlasStages, MissionParams,
};
use conav::scene::{RobotModel, Scene};
use std::sync::OnceLock;

const RADIUS: f64 = 0.2;

fn scene() -> &'static Scene {
    static SCENE: OnceLock<Scene> = OnceLock::new();
    SCENE.get_or_init(|| {
        let text = include_str!("../../scenes/three-rooms/three-rooms.toml");
        Scene::from_toml_with_grid(text, "three-rooms", &samples::three_rooms()).unwrap()
    })
}

fn atlas() -> &'static Atlas {
    static ATLAS: OnceLock<Atlas> = OnceLock::new();
    ATLAS.get_or_init(|| build_atlas(&plan_atlas(scene()).expect("an atlas")).expect("built"))
}

/// The state of a robot integrated with fixed steps.
#[derive(Clone, Copy, Debug)]
enum Body {
    Point { x: C64, v: C64 },
    Pose { x: C64, theta: f64 },
}

impl Body {
    fn position(&self) -> C64 {
        match *self {
            Body::Point { x, .. } | Body::Pose { x, .. } => x,
        }
    }
    fn state(&self) -> RobotState {
        match *self {
            Body::Point { x, v } => RobotState::Point {
                position: x,
                velocity: v,
            },
            Body::Pose { x, theta } => RobotState::Pose {
                pose: Pose {
                    position: x,
                    heading: theta,
                },
                speed: 0.0,
            },
        }
    }
    /// One explicit (semi-implicit for the dynamic robot) Euler step under `command`.
    fn step(&mut self, command: Command, mass: f64, dt: f64) {
        match (self, command) {
            (Body::Point { x, .. }, Command::Velocity(u)) => *x += dt * u,
            (Body::Point { x, v }, Command::Force(f)) => {
                *v += dt * f / mass;
                *x += dt * *v;
            }
            (Body::Pose { x, theta }, Command::Unicycle { v, omega }) => {
                *x += dt * v * C64::from_polar(1.0, *theta);
                *theta += dt * omega;
            }
            (body, command) => panic!("{command:?} for {body:?}"),
        }
    }
}

fn body_of(robot: &conav::scene::RobotSpec) -> Body {
    match robot.unicycle {
        Some(u) => Body::Pose {
            x: robot.start,
            theta: u.heading,
        },
        None => Body::Point {
            x: robot.start,
            v: C64::new(0.0, 0.0),
        },
    }
}

#[test]
fn fixed_step_runs_reach_the_goal_switching_inside_the_balls() {
    let (scene, atlas) = (scene(), atlas());
    let goal = scene.navigation.as_ref().unwrap().goal;
    let dt = 2e-3;
    for (index, robot) in scene.robots.iter().enumerate() {
        let what = format!("robots[{index}] ({:?})", robot.model);
        let stages = AtlasStages::from_scene(atlas, scene, index).unwrap();
        let route = stages.route().clone();
        assert!(
            route.stages.len() >= 2,
            "{what}: route {:?}",
            route.charts()
        );
        let mut ctrl: AtlasController = stages.controller().unwrap();
        let mut body = body_of(robot);
        let mut closest = f64::INFINITY;
        let mut switches = Vec::new();
        let mut t = 0.0;
        while t < 120.0 && (body.position() - goal).norm() > 1e-2 {
            let before = ctrl.stage();
            let x = body.position();
            let c = ctrl
                .command(body.state(), dt)
                .unwrap_or_else(|e| panic!("{what} at t = {t:.3}: {e}"));
            assert_eq!(c.stage, ctrl.stage(), "{what}");
            assert_eq!(c.chart, route.stages[c.stage].chart, "{what}");
            if c.switched {
                let s = &route.stages[before];
                assert_eq!(c.stage, before + 1, "{what}: skipped a stage");
                assert!(
                    (x - s.goal).norm() < s.ball,
                    "{what}: switched at {x} outside B({}, {})",
                    s.goal,
                    s.ball
                );
                switches.push(t);
            } else {
                assert_eq!(
                    c.stage, before,
                    "{what}: the stage changed without a switch"
                );
            }
            body.step(c.command, robot.mass, dt);
            closest = closest.min(atlas.field.distance_to_blocked(body.position()));
            t += dt;
        }
        let miss = (body.position() - goal).norm();
        assert!(
            miss <= 1e-2,
            "{what}: {miss:.3e} from the goal at t = {t:.1}"
        );
        assert_eq!(
            switches.len(),
            route.switches(),
            "{what}: switches at {switches:?} on route {:?}",
            route.charts()
        );
        assert_eq!(ctrl.stage(), route.stages.len() - 1, "{what}");
        assert!(
            closest >= RADIUS,
            "{what}: came within {closest:.4} of a blocked cell"
        );
    }
}

/// The mission's samples of one robot as (state, chart), in order, each state once: the last
/// sample of a stage that hands over is the next stage's first, and belongs to the next stage
/// (the controller hands over there).
fn mission_states(run: &conav::mission::ChartedRun) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    for (si, stage) in run.stages.iter().enumerate() {
        let n = stage.run.record.samples.len();
        let last = si + 1 == run.stages.len();
        if !last {
            let next = &run.stages[si + 1].run.record.samples[0];
            assert_eq!(stage.run.record.samples[n - 1].x, next.x);
        }
        let end = if last { n } else { n - 1 };
        out.extend((0..end).map(|k| (si, k, stage.chart)));
    }
    out
}

#[test]
fn commands_equal_the_missions_law() {
    let (scene, atlas) = (scene(), atlas());
    let mission = AtlasMission::from_scene(atlas, scene).unwrap();
    for (index, robot) in scene.robots.iter().enumerate() {
        let what = format!("robots[{index}] ({:?})", robot.model);
        let run = mission.run_robot(index).unwrap();
        assert!(
            run.run.summary.reached_goal,
            "{what}: the mission did not arrive"
        );
        let stages = AtlasStages::from_scene(atlas, scene, index).unwrap();
        assert_eq!(stages.route(), &run.route, "{what}: a different route");
        let mut ctrl = stages.controller().unwrap();
        let states = mission_states(&run);
        let mut compared = 0;
        for (si, k, chart) in states {
            let stage = &run.stages[si];
            let sample = stage.run.record.samples[k];
            let state = match robot.model {
                RobotModel::Unicycle => RobotState::Pose {
                    pose: Pose {
                        position: sample.x,
                        heading: stage.run.record.poses[k].theta,
                    },
                    speed: 0.0,
                },
                _ => RobotState::Point {
                    position: sample.x,
                    velocity: sample.v,
                },
            };
            let c = ctrl
                .command(state, 0.0)
                .unwrap_or_else(|e| panic!("{what}, stage {si}, sample {k}: {e}"));
            assert_eq!((c.stage, c.chart), (si, chart), "{what}: sample {k}");
            match (robot.model, c.command) {
                (RobotModel::Kinematic, Command::Velocity(u)) => {
                    assert_eq!(u, sample.v, "{what}, stage {si}, sample {k}");
                }
                (RobotModel::Unicycle, Command::Unicycle { v, omega }) => {
                    let pose = stage.run.record.poses[k];
                    assert_eq!(omega, pose.omega, "{what}, stage {si}, sample {k}: ω");
                    // The record's v is Re(v e^{iθ} e^{−iθ}): equal to rounding.
                    assert!(
                        (v - pose.v).abs() <= 1e-15 * v.abs().max(1e-300),
                        "{what}, stage {si}, sample {k}: v {v} vs {}",
                        pose.v
                    );
                }
                (RobotModel::Dynamic, Command::Force(f)) => {
                    let s = &run.route.stages[si];
                    let nav = &mission.stage_navigation(s.chart, s.goal).unwrap().nav;
                    let model = stage_model(
                        atlas,
                        &run.route,
                        si,
                        robot,
                        MissionParams::default().slowdown_fraction,
                    )
                    .unwrap();
                    let conav::control::RobotModel::Dynamic(law) = model else {
                        panic!("{what}: {model:?}");
                    };
                    let expected = law.query(nav, sample.x, sample.v).unwrap().u;
                    assert_eq!(f, expected, "{what}, stage {si}, sample {k}");
                }
                (model, command) => panic!("{what}: {command:?} for {model:?}"),
            }
            compared += 1;
        }
        assert!(compared > 100, "{what}: only {compared} samples");
    }
}

#[test]
fn bad_input_is_a_clear_error_and_keeps_the_stage() {
    let (scene, atlas) = (scene(), atlas());
    // robots[1] starts in the west room (2.5, 7.5): stage 0 is that room's chart.
    let stages = AtlasStages::from_scene(atlas, scene, 1).unwrap();
    let mut ctrl = stages.controller().unwrap();
    let point = |x: f64, y: f64| RobotState::Point {
        position: C64::new(x, y),
        velocity: C64::new(0.0, 0.0),
    };
    let at_start = point(2.5, 7.5);
    ctrl.command(at_start, 1e-3).unwrap();
    let chart = ctrl.chart();

    let nan = ctrl.command(point(f64::NAN, 1.0), 1e-3).unwrap_err();
    assert!(matches!(nan, AtlasControlError::NotFinite { .. }), "{nan}");
    assert!(nan.to_string().contains("not finite"), "{nan}");
    let inf = RobotState::Point {
        position: C64::new(2.5, 7.5),
        velocity: C64::new(f64::INFINITY, 0.0),
    };
    assert!(matches!(
        ctrl.command(inf, 1e-3),
        Err(AtlasControlError::NotFinite { .. })
    ));

    // In the wall between the west and the middle room: no chart holds it.
    let wall = ctrl.command(point(5.0, 6.0), 1e-3).unwrap_err();
    match &wall {
        AtlasControlError::OutsideChart {
            point,
            stage,
            chart: c,
            holding,
        } => {
            assert_eq!((*point, *stage, *c), (C64::new(5.0, 6.0), 0, chart));
            assert!(holding.is_empty(), "{wall}");
        }
        e => panic!("{e}"),
    }
    let text = wall.to_string();
    assert!(
        text.contains("(5, 6)") && text.contains("outside every chart"),
        "{text}"
    );

    // In the east room: free space, but another chart.
    let east = ctrl.command(point(13.0, 8.0), 1e-3).unwrap_err();
    match &east {
        AtlasControlError::OutsideChart { holding, .. } => {
            assert!(!holding.is_empty() && !holding.contains(&chart), "{east}");
            assert_eq!(
                holding,
                &atlas
                    .charts_at(C64::new(13.0, 8.0))
                    .iter()
                    .map(|c| c.0)
                    .collect::<Vec<_>>()
            );
        }
        e => panic!("{e}"),
    }
    assert!(east.to_string().contains("plan again"), "{east}");
    // Off the grid.
    assert!(matches!(
        ctrl.command(point(-40.0, 3.0), 1e-3),
        Err(AtlasControlError::OutsideChart { .. })
    ));

    // A pose for a kinematic robot.
    let pose = RobotState::Pose {
        pose: Pose {
            position: C64::new(2.5, 7.5),
            heading: 0.0,
        },
        speed: 0.0,
    };
    let wrong = ctrl.command(pose, 1e-3).unwrap_err();
    assert!(
        matches!(wrong, AtlasControlError::Command { stage: 0, .. }),
        "{wrong}"
    );
    assert!(wrong.to_string().contains("kinematic"), "{wrong}");
    assert_eq!(ctrl.stage(), 0, "an error moved the stage");
    ctrl.command(at_start, 1e-3).unwrap();

    // A start outside the free space: no route.
    let mut robot = scene.robots[1];
    robot.start = C64::new(5.0, 6.0);
    let nav = scene.navigation.as_ref().unwrap();
    let err = AtlasStages::new(atlas, &robot, nav, &MissionParams::default()).unwrap_err();
    assert!(matches!(err, AtlasControlError::Route(_)), "{err}");
    assert!(err.to_string().contains("(5, 6)"), "{err}");
}

#[test]
fn never_back_and_replan() {
    let (scene, atlas) = (scene(), atlas());
    let stages = AtlasStages::from_scene(atlas, scene, 0).unwrap();
    let route = stages.route().clone();
    let mut ctrl = stages.controller().unwrap();
    let point = |z: C64| RobotState::Point {
        position: z,
        velocity: C64::new(0.0, 0.0),
    };
    // Into the first ball: hand-over; back at the start: the first chart no longer answers.
    let first = &route.stages[0];
    let c = ctrl.command(point(first.goal), 1e-3).unwrap();
    assert!(c.switched && c.stage == 1, "{c:?}");
    let start = scene.robots[0].start;
    let back = atlas.chart_holds(route.stages[1].chart, start);
    match ctrl.command(point(start), 1e-3) {
        Ok(c) => assert!(back && c.stage == 1 && !c.switched, "{c:?}"),
        Err(e) => assert!(
            !back && matches!(e, AtlasControlError::OutsideChart { stage: 1, .. }),
            "{e}"
        ),
    }
    assert_eq!(ctrl.stage(), 1);

    // Re-planned from the middle room: the route a new plan takes, the same commands.
    let z = C64::new(7.5, 6.0);
    let again = stages.replan(z).unwrap();
    let mut robot = scene.robots[0];
    robot.start = z;
    let fresh = AtlasStages::new(
        atlas,
        &robot,
        scene.navigation.as_ref().unwrap(),
        &MissionParams::default(),
    )
    .unwrap();
    assert_eq!(again.route(), fresh.route());
    let (mut a, mut b) = (again.controller().unwrap(), fresh.controller().unwrap());
    for w in [z, C64::new(7.0, 5.0), C64::new(8.0, 3.5)] {
        assert_eq!(
            a.command(point(w), 1e-3).unwrap(),
            b.command(point(w), 1e-3).unwrap(),
            "at {w}"
        );
    }
}
