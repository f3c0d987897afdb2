//! Rounded polygons and robot-radius offsets: the engine maps them to near machine precision,
//! and scene errors say what the robot radius did.

mod support;

use conav::C64;
use conav::geometry::Shape;
use conav::scene::{Scene, SceneProblem};
use conav::transform::BoundaryRole;
use support::{boundary_residual, default_map};

/// A 10 × 7 room (rounded corners) with a rectangular desk, an L-shaped partition and a pillar.
const ROOM: &str = r#"
[workspace]
boundary = { shape = "polygon", vertices = [[0, 0], [10, 0], [10, 7], [0, 7]], corner_radius = 0.3 }

[[obstacles]]
shape = "polygon"
vertices = [[2, 2], [4, 2], [4, 3], [2, 3]]
corner_radius = 0.1

[[obstacles]]
shape = "polygon"
vertices = [[6, 1], [8, 1], [8, 4], [7.5, 4], [7.5, 1.5], [6, 1.5]]
corner_radius = 0.1

[[obstacles]]
shape = "circle"
center = [3, 5.5]
radius = 0.5

[navigation]
goal = [1, 1]
"#;

#[test]
fn rounded_polygons_map_to_circles_between_the_nodes() {
    let scene = Scene::from_toml_str(ROOM, "room.toml").unwrap_or_else(|e| panic!("{e}"));
    let map = default_map(&scene);
    let report = map.report();
    assert!(report.converged(), "{report:?}");
    let residual = boundary_residual(&map, 4000);
    eprintln!(
        "rounded polygons: {} sweeps, change {:.2e}, circularity {:.2e}, residual between nodes \
         {residual:.2e}, nodes {:?}",
        report.sweeps,
        report.change(),
        report.max_circularity(),
        report.nodes
    );
    assert!(report.max_circularity() < 1e-12);
    assert!(residual < 1e-10, "boundary residual {residual:.3e}");
}

#[test]
fn robot_radius_grows_circles_exactly() {
    let text = r#"
[workspace]
robot_radius = 0.1
boundary = { shape = "circle", center = [0, 0], radius = 2 }
[[obstacles]]
shape = "circle"
center = [0.7, 0.2]
radius = 0.3
[[obstacles]]
shape = "ellipse"
center = [-0.8, -0.3]
semi_axes = [0.5, 0.25]
"#;
    let scene = Scene::from_toml_str(text, "grown.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.robot_radius, Some(0.1));
    let region = &scene.region;
    for j in 0..100 {
        let t = j as f64 * 0.0628;
        let outer = region.boundary(BoundaryRole::Outer).point(t).norm();
        let hole =
            (region.boundary(BoundaryRole::Obstacle(0)).point(t) - C64::new(0.7, 0.2)).norm();
        assert!((outer - 1.9).abs() < 1e-13 && (hole - 0.4).abs() < 1e-13);
    }
    assert!(matches!(
        region.shape(BoundaryRole::Obstacle(1)),
        Shape::Smooth(_)
    ));
    assert_eq!(region.shape(BoundaryRole::Obstacle(1)).kind(), "ellipse");
    let map = default_map(&scene);
    assert!(boundary_residual(&map, 2000) < 1e-10);
}

fn error_of(text: &str) -> (String, SceneProblem) {
    let error = Scene::from_toml_str(text, "grown.toml").expect_err("accepted");
    (error.to_string(), *error.problem)
}

#[test]
fn robot_radius_errors_say_what_grew() {
    let base = r#"
[workspace]
robot_radius = 0.2
boundary = { shape = "circle", center = [0, 0], radius = 2 }
[[obstacles]]
shape = "circle"
center = [0.5, 0]
radius = 0.3
[[obstacles]]
shape = "circle"
center = [-0.5, 0]
radius = 0.3
"#;
    // Gap 0.4 between the circles: closed by two radii of 0.2.
    let (message, problem) = error_of(base);
    assert!(matches!(problem, SceneProblem::Grown { .. }), "{message}");
    assert!(
        message.contains("robot_radius = 0.2") && message.contains("obstacles[0]"),
        "{message}"
    );

    let apart = base.replace("[-0.5, 0]", "[-1.2, 0]");
    let with_goal = format!("{apart}\n[navigation]\ngoal = [0.5, 0.45]\n");
    let (message, _) = error_of(&with_goal);
    assert!(
        message.contains("navigation.goal (0.5, 0.45) is inside obstacles[0] (circle) grown by the robot radius 0.2"),
        "{message}"
    );
    let near_wall = format!("{apart}\n[navigation]\ngoal = [1.85, 0]\n");
    let (message, _) = error_of(&near_wall);
    assert!(
        message.contains("shrunk by the robot radius 0.2"),
        "{message}"
    );

    let negative = base.replace("robot_radius = 0.2", "robot_radius = -1");
    assert!(
        error_of(&negative)
            .0
            .contains("workspace.robot_radius = -1 must be positive")
    );
}

/// The distance from `z` to the closed polyline through `vertices`.
fn polygon_distance(vertices: &[C64], z: C64) -> f64 {
    (0..vertices.len())
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
            let t = (((z - a).conj() * (b - a)).re / (b - a).norm_sqr()).clamp(0.0, 1.0);
            (z - (a + (b - a) * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn tight_bends_are_trimmed_and_rounded_on_the_safe_side() {
    // Room corners of radius 0.1 shrunk by 0.3, and an L-shaped partition (a reflex corner)
    // grown by 0.3: both exact offsets would have cusps.
    let text = r#"
[workspace]
robot_radius = 0.3
boundary = { shape = "polygon", vertices = [[0, 0], [10, 0], [10, 7], [0, 7]], corner_radius = 0.1 }
[[obstacles]]
shape = "polygon"
vertices = [[6, 1], [8, 1], [8, 4], [7.5, 4], [7.5, 1.5], [6, 1.5]]
corner_radius = 0.1
[navigation]
goal = [1, 1]
"#;
    let scene = Scene::from_toml_str(text, "room.toml").unwrap_or_else(|e| panic!("{e}"));
    let room = [[0., 0.], [10., 0.], [10., 7.], [0., 7.]].map(|[x, y]| C64::new(x, y));
    let partition = [
        [6., 1.],
        [8., 1.],
        [8., 4.],
        [7.5, 4.],
        [7.5, 1.5],
        [6., 1.5],
    ]
    .map(|[x, y]| C64::new(x, y));
    let mut worst = [f64::INFINITY; 2];
    for (k, polygon) in [&room[..], &partition[..]].into_iter().enumerate() {
        let role = if k == 0 {
            BoundaryRole::Outer
        } else {
            BoundaryRole::Obstacle(0)
        };
        let curve = scene.region.boundary(role);
        for j in 0..20000 {
            let p = curve.point(std::f64::consts::TAU * j as f64 / 20000.0);
            worst[k] = worst[k].min(polygon_distance(polygon, p));
        }
    }
    // The rounding of the polygons themselves moves them by up to 0.9 × corner radius, and the
    // offset is measured from the rounded curve: allow that, no more.
    eprintln!(
        "clearance of the grown boundaries: room {:.4}, partition {:.4}",
        worst[0], worst[1]
    );
    assert!(worst[0] >= 0.3 && worst[0] < 0.45, "room {}", worst[0]);
    assert!(
        worst[1] >= 0.3 - 0.1 && worst[1] < 0.45,
        "partition {}",
        worst[1]
    );
    let map = default_map(&scene);
    assert!(boundary_residual(&map, 4000) < 1e-10);
}

#[test]
fn grown_obstacles_that_meet_are_merged_and_keep_the_radius() {
    // Two unit circles 0.5 apart: grown by 0.3 they overlap, so they merge; the ellipse and
    // the room keep their distance.
    let text = r#"
[workspace]
robot_radius = 0.3
boundary = { shape = "polygon", vertices = [[0, 0], [10, 0], [10, 7], [0, 7]], corner_radius = 0.5 }
[[obstacles]]
shape = "circle"
center = [3, 3]
radius = 1
[[obstacles]]
shape = "circle"
center = [5.5, 3]
radius = 1
[[obstacles]]
shape = "ellipse"
center = [8, 5]
semi_axes = [1, 0.5]
[navigation]
goal = [1, 1]
[[robots]]
model = "kinematic"
start = [8, 1.5]
speed = 0.5
"#;
    let scene = Scene::from_toml_str(text, "merge.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.region.obstacle_count(), 2, "the two circles merge");
    assert!(scene.occupancy.is_some());
    assert_eq!(
        scene.region.shape(BoundaryRole::Obstacle(0)).kind(),
        "merged"
    );
    // Every boundary point at least 0.3 from the original shapes (exact distances).
    let original = Scene::from_toml_str(&text.replace("robot_radius = 0.3\n", ""), "o.toml")
        .unwrap_or_else(|e| panic!("{e}"))
        .region;
    let mut nearest = f64::INFINITY;
    for role in scene.region.roles() {
        let curve = scene.region.boundary(role);
        for j in 0..4000 {
            let p = curve.point(std::f64::consts::TAU * j as f64 / 4000.0);
            for other in original.roles() {
                nearest = nearest.min(original.nearest(other, p).distance);
            }
        }
    }
    eprintln!("merged boundaries: {nearest:.4} from the original shapes (robot radius 0.3)");
    assert!((0.3..0.45).contains(&nearest), "{nearest}");
    let map = default_map(&scene);
    assert!(boundary_residual(&map, 4000) < 1e-10);
}
