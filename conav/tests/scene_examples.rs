//! Every scene in `scenes/` loads, and the paper scenes have the layout they promise.

use conav::C64;
use conav::scene::{RobotModel, Scene};
use std::path::PathBuf;

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

fn load(name: &str) -> Scene {
    Scene::load(scenes_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Smallest clearance of a point from every boundary.
fn clearance(scene: &Scene, z: C64) -> f64 {
    let mut out = Vec::new();
    scene.region.clearances(z, &mut out);
    out.into_iter().fold(f64::INFINITY, f64::min)
}

/// Whether the straight segment from `a` to `b` leaves the workspace.
fn blocked(scene: &Scene, a: C64, b: C64) -> bool {
    (0..=1000).any(|j| {
        let z = a + (b - a) * (j as f64 / 1000.0);
        scene.region.locate(z) != conav::transform::Location::Inside
    })
}

#[test]
fn every_scene_file_loads() {
    let mut count = 0;
    for entry in std::fs::read_dir(scenes_dir()).expect("scenes/ directory") {
        let path = entry.expect("directory entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(
        count >= 3,
        "only {count} scene files found in {}",
        scenes_dir().display()
    );
}

/// Gaps between boundaries and from starts and goal to boundaries are at least `min`.
fn check_spacing(scene: &Scene, min: f64) {
    let gap = scene.region.min_gap().expect("obstacles");
    assert!(
        gap.distance >= min,
        "gap {:.3} between {} and {}",
        gap.distance,
        scene.boundary_name(gap.between[0]),
        scene.boundary_name(gap.between[1])
    );
    let goal = scene.navigation.expect("navigation").goal;
    let mut points = vec![("goal".to_string(), goal)];
    points.extend(
        scene
            .robots
            .iter()
            .enumerate()
            .map(|(i, r)| (format!("robots[{i}]"), r.start)),
    );
    for (name, z) in points {
        let d = clearance(scene, z);
        assert!(d >= min, "{name} at {z} only {d:.3} from a boundary");
    }
}

#[test]
fn paper_fig2_has_four_obstacles_and_four_kinematic_robots() {
    let scene = load("paper-fig2.toml");
    let kinds: Vec<_> = (0..scene.region.obstacle_count())
        .map(|i| {
            scene
                .region
                .shape(conav::transform::BoundaryRole::Obstacle(i))
                .kind()
        })
        .collect();
    assert_eq!(kinds, ["ellipse", "inverted_ellipse", "polar", "letter_c"]);
    let nav = scene.navigation.expect("navigation");
    assert_eq!((nav.goal, nav.k), (C64::new(0.0, 0.0), 6.0));
    let starts: Vec<_> = scene
        .robots
        .iter()
        .map(|r| (r.start.re, r.start.im))
        .collect();
    assert_eq!(starts, [(1.0, 0.6), (-1.0, 0.6), (1.0, -0.6), (0.05, -1.0)]);
    assert!(
        scene
            .robots
            .iter()
            .all(|r| r.model == RobotModel::Kinematic && r.gain == 1.0)
    );
    check_spacing(&scene, 0.12);
    for (i, robot) in scene.robots.iter().enumerate() {
        assert!(
            blocked(&scene, robot.start, nav.goal),
            "robots[{i}] has a straight free path"
        );
    }
}

#[test]
fn paper_fig4_has_five_ellipses_and_dynamic_robots() {
    let scene = load("paper-fig4.toml");
    let region = &scene.region;
    assert_eq!(region.obstacle_count(), 4);
    assert!(region.roles().all(|r| region.shape(r).kind() == "ellipse"));
    let robots: Vec<_> = scene.robots.iter().map(|r| (r.model, r.damping)).collect();
    assert_eq!(robots[0], (RobotModel::Dynamic, 3.2));
    assert_eq!(robots[1], (RobotModel::Dynamic, 5.0));
    assert_eq!(robots[2].0, RobotModel::Kinematic);
    assert!(
        scene
            .robots
            .iter()
            .all(|r| r.start == C64::new(-1.0, 0.1) && r.mass == 1.0)
    );
    let goal = scene.navigation.expect("navigation").goal;
    assert!(
        blocked(&scene, C64::new(-1.0, 0.1), goal),
        "the straight path to the goal is free"
    );
    check_spacing(&scene, 0.12);
}

#[test]
fn paper_fig1_has_three_obstacles() {
    let scene = load("paper-fig1.toml");
    assert_eq!(scene.region.obstacle_count(), 3);
    assert_eq!(scene.center, Some(C64::new(0.0, 0.0)));
    check_spacing(&scene, 0.12);
}
