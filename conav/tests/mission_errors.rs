//! Mission errors are typed and name what is wrong: the robot (`robots[2]`), the exponent, the
//! missing navigation table, the goal, the simulation limits.

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::mission::{Mission, MissionError, MissionParams, RobotError, exponent_from_spec};
use conav::scene::{NavigationSpec, RobotModel, RobotSpec, Scene, SimulationSpec};

const SCENE: &str = r#"
[workspace]
boundary = { shape = "ellipse", center = [0.0, 0.0], semi_axes = [1.5, 1.0] }
center = [0.0, 0.0]

[[obstacles]]
shape = "circle"
center = [0.6, 0.0]
radius = 0.2
"#;

fn scene() -> Scene {
    Scene::from_toml_str(SCENE, "test").unwrap()
}

fn map(scene: &Scene) -> ConformalMap {
    ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .unwrap()
}

fn kinematic(x: f64, y: f64) -> RobotSpec {
    RobotSpec {
        model: RobotModel::Kinematic,
        start: C64::new(x, y),
        gain: 1.0,
        mass: 1.0,
        damping: 1.0,
        speed: None,
        unicycle: None,
    }
}

const NAV: NavigationSpec = NavigationSpec {
    goal: C64::new(-0.5, 0.0),
    k: 6.0,
    function: conav::navigation::FunctionKind::KoditschekRimon,
};

#[test]
fn a_bad_robot_is_named() {
    let scene = scene();
    let map = map(&scene);
    let mut robots = vec![
        kinematic(1.0, 0.3),
        kinematic(1.0, -0.3),
        kinematic(0.9, 0.5),
    ];
    robots[2].gain = -1.0;
    let err = Mission::new(&map, &NAV, &robots, &SimulationSpec::default()).unwrap_err();
    assert!(
        matches!(
            err,
            MissionError::Robot {
                index: 2,
                error: RobotError::Control(_)
            }
        ),
        "{err:?}"
    );
    let message = err.to_string();
    assert!(
        message.starts_with("robots[2]: ") && message.contains("gain"),
        "{message}"
    );

    // A start inside the obstacle fails when that robot runs, naming it.
    robots[2] = kinematic(0.6, 0.05);
    let mission = Mission::new(&map, &NAV, &robots, &SimulationSpec::default()).unwrap();
    let err = mission.run().unwrap_err();
    assert!(
        matches!(
            err,
            MissionError::Robot {
                index: 2,
                error: RobotError::Sim(_)
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string().starts_with("robots[2]: simulation: start"),
        "{err}"
    );

    // A dynamic robot with negative damping.
    robots[2] = RobotSpec {
        model: RobotModel::Dynamic,
        damping: -0.5,
        ..kinematic(0.9, 0.5)
    };
    let err = Mission::new(&map, &NAV, &robots, &SimulationSpec::default()).unwrap_err();
    assert!(
        err.to_string().contains("robots[2]") && err.to_string().contains("damping"),
        "{err}"
    );
}

#[test]
fn the_exponent_must_be_a_whole_number_in_range() {
    assert_eq!(exponent_from_spec(6.0), Ok(6));
    for k in [6.5, 0.0, 101.0, f64::NAN] {
        let err = exponent_from_spec(k).unwrap_err();
        assert!(
            matches!(err, MissionError::InvalidExponent { .. }),
            "k = {k}: {err:?}"
        );
        assert!(err.to_string().contains("navigation.k"), "{err}");
    }
    let scene = scene();
    let map = map(&scene);
    let nav = NavigationSpec { k: 2.5, ..NAV };
    let err = Mission::new(&map, &nav, &[], &SimulationSpec::default()).unwrap_err();
    assert!(
        matches!(err, MissionError::InvalidExponent { k } if k == 2.5),
        "{err:?}"
    );
}

#[test]
fn scene_without_navigation_goal_outside_and_bad_limits() {
    let scene = scene();
    let map = map(&scene);
    let err = Mission::from_scene(&map, &scene).unwrap_err();
    assert_eq!(err, MissionError::NoNavigation);
    assert!(err.to_string().contains("[navigation]"), "{err}");

    let nav = NavigationSpec {
        goal: C64::new(0.6, 0.0),
        ..NAV
    };
    let err = Mission::new(&map, &nav, &[], &SimulationSpec::default()).unwrap_err();
    assert!(matches!(err, MissionError::Navigation(_)), "{err:?}");
    assert!(err.to_string().contains("goal (0.6, 0)"), "{err}");

    let limits = SimulationSpec {
        t_max: -1.0,
        goal_tolerance: 1e-6,
    };
    let err = Mission::new(&map, &NAV, &[], &limits).unwrap_err();
    assert!(err.to_string().contains("t_max"), "{err}");

    let params = MissionParams {
        slowdown_fraction: 0.0,
        ..MissionParams::default()
    };
    let err =
        Mission::with_params(&map, &NAV, &[], &SimulationSpec::default(), params).unwrap_err();
    assert!(err.to_string().contains("slowdown_fraction"), "{err}");
}

#[test]
fn a_time_limit_is_reported_not_hidden() {
    let scene = scene();
    let map = map(&scene);
    let limits = SimulationSpec {
        t_max: 0.5,
        goal_tolerance: 1e-6,
    };
    let robots = [kinematic(1.0, 0.3)];
    let runs = Mission::new(&map, &NAV, &robots, &limits)
        .unwrap()
        .run()
        .unwrap();
    let s = &runs[0].summary;
    assert_eq!(s.stop, conav::sim::StopReason::TimeLimit);
    assert!(!s.reached_goal && !s.verified(), "{s:?}");
    assert!((s.time - 0.5).abs() < 1e-12, "time {}", s.time);
    assert!(s.lyapunov.non_increasing, "{:?}", s.lyapunov);
}
