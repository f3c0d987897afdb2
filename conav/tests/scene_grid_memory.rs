//! `Scene::from_toml_with_grid`: a scene on a grid held in memory (a ROS OccupancyGrid
//! message, the Python bindings) is the scene of the same grid read from a map_server file —
//! the same boundaries bit for bit — and a grid without `occupancy_map` in the text is an
//! error, not silently ignored.

use conav::occupancy::samples;
use conav::scene::Scene;

const OFFICE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/office/office.toml");

#[test]
fn in_memory_office_grid_gives_the_shipped_scene() {
    let from_file = Scene::load(OFFICE).unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(OFFICE).expect("office scene");
    assert!(text.contains("occupancy_map = \"office.yaml\""));
    let text = text.replace(
        "occupancy_map = \"office.yaml\"",
        "occupancy_map = \"office grid\"",
    );
    let grid = samples::office();
    let in_memory =
        Scene::from_toml_with_grid(&text, "memory", &grid).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        in_memory.region.obstacle_count(),
        from_file.region.obstacle_count()
    );
    let mut compared = 0;
    for (a, b) in in_memory.region.roles().zip(from_file.region.roles()) {
        let (ca, cb) = (in_memory.region.boundary(a), from_file.region.boundary(b));
        for j in 0..512 {
            let t = std::f64::consts::TAU * j as f64 / 512.0;
            assert_eq!(ca.point(t), cb.point(t), "boundary {a} at t = {t}");
            compared += 1;
        }
    }
    assert_eq!(compared, 512 * (1 + from_file.region.obstacle_count()));
    assert_eq!(in_memory.robots, from_file.robots);
    assert_eq!(in_memory.navigation, from_file.navigation);
}

#[test]
fn in_memory_grid_needs_occupancy_map() {
    let text = "[workspace]\nboundary = { shape = \"circle\", center = [0, 0], radius = 1.0 }\n";
    let err = Scene::from_toml_with_grid(text, "memory", &samples::office())
        .expect_err("a grid with a boundary scene");
    assert!(err.to_string().contains("occupancy_map"), "message: {err}");
}
