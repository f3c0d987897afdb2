//! The shipped office map (scenes/office): a grid map with walls, a letter-C counter and six
//! other obstacles becomes smooth boundaries that keep the robot radius from every occupied
//! cell; the engine maps them to near machine precision, and every robot — one starting inside
//! the C — reaches the goal with at least the robot radius to every occupied cell, measured
//! against the grid.

mod support;

use conav::mission::Mission;
use conav::occupancy::{DistanceField, samples};
use conav::sim::StopReason;
use support::{boundary_residual, default_map, shipped_scene};

#[test]
fn office_map_robots_keep_the_robot_radius_from_every_occupied_cell() {
    let scene = shipped_scene("office/office.toml");
    let r = scene
        .robot_radius
        .expect("the office scene has a robot radius");
    let grid = scene.occupancy.as_ref().expect("a grid scene");
    // Obstacles: C, three desks, two pillars, the table (the meeting-room wall is part of the
    // outer boundary); the specks were dropped.
    assert_eq!(scene.region.obstacle_count(), 7);
    assert_eq!(
        grid.free_space.specks.specks.len(),
        samples::OFFICE_SPECKS.len()
    );
    assert!(grid.clearance >= r);
    // Independently of the construction: dense samples of every boundary, against the grid.
    let field = &grid.free_space.field;
    let mut boundary_clearance = f64::INFINITY;
    for role in scene.region.roles() {
        let curve = scene.region.boundary(role);
        for j in 0..20000 {
            let p = curve.point(std::f64::consts::TAU * j as f64 / 20000.0);
            boundary_clearance = boundary_clearance.min(field.distance_to_blocked(p));
        }
    }
    assert!(
        boundary_clearance >= r,
        "boundaries come within {boundary_clearance}"
    );

    let map = default_map(&scene);
    let report = map.report();
    assert!(report.converged(), "{report:?}");
    let residual = boundary_residual(&map, 4000);
    assert!(residual < 1e-10, "boundary residual {residual:.3e}");

    let mission = Mission::from_scene(&map, &scene).unwrap_or_else(|e| panic!("{e}"));
    let runs = mission.run().unwrap_or_else(|e| panic!("{e}"));
    // The raw grid, specks included, for the record.
    let raw = DistanceField::compute(&samples::office());
    let starts_inside_c = runs
        .iter()
        .filter(|run| (run.summary.start - samples::OFFICE_INSIDE_C).norm() < 1e-12)
        .count();
    assert_eq!(starts_inside_c, 1, "a robot starts inside the C");
    let mut worst = f64::INFINITY;
    for run in &runs {
        let s = &run.summary;
        assert!(
            s.reached_goal && s.stop == StopReason::GoalReached,
            "{run:?}"
        );
        let clearance = run
            .record
            .samples
            .iter()
            .map(|sample| field.distance_to_blocked(sample.x))
            .fold(f64::INFINITY, f64::min);
        let raw_clearance = run
            .record
            .samples
            .iter()
            .map(|sample| raw.distance_to_blocked(sample.x))
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "robots[{}] from {}: t = {:.2}, {} samples, clearance to occupied cells {clearance:.4} \
             (raw grid with specks {raw_clearance:.4})",
            run.index,
            s.start,
            s.time,
            run.record.samples.len()
        );
        worst = worst.min(clearance);
    }
    eprintln!(
        "office: {} sweeps, change {:.2e}, circularity {:.2e}, residual {residual:.2e}, nodes {:?}, \
         build {:.3} s, boundaries ≥ {boundary_clearance:.4} from occupied cells, robots ≥ {worst:.4}",
        report.sweeps,
        report.change(),
        report.max_circularity(),
        report.nodes,
        report.build_seconds
    );
    assert!(
        worst >= r,
        "a robot came within {worst} of an occupied cell"
    );
}

/// The shipped 50 m nav2 warehouse: at the default smoothing (4 cells of 3 cm) its one region
/// needs more Fourier terms than the engine resolves. With an atlas (the default for grid
/// maps; each chart traces its own, shorter contours) that region only checks the goal and
/// the starts, so it is traced wider; with `atlas = "off"` (one map of that very region) the
/// error says which setting to raise, and a smoothing the scene sets is kept.
#[test]
fn a_large_map_traces_its_check_region_wider_only_when_an_atlas_covers_it() {
    use conav::scene::Scene;
    let dir = std::path::PathBuf::from(format!(
        "{}/../scenes/maps/nav2-warehouse",
        env!("CARGO_MANIFEST_DIR")
    ));
    let text = |extra: &str| {
        format!(
            "[workspace]\noccupancy_map = \"warehouse.yaml\"\nrobot_radius = 0.25\n{extra}\n\
             [navigation]\ngoal = [-12.9, 21.6]\n"
        )
    };
    let scene = Scene::from_toml_str_in(&text(""), "warehouse", &dir).unwrap();
    let default = 4.0 * 0.03;
    let used = scene.occupancy.as_ref().unwrap().smoothing;
    assert!(
        used >= 2.0 * default - 1e-12 && used <= 8.0 * default + 1e-12,
        "smoothing {used}"
    );
    let err = Scene::from_toml_str_in(&text("atlas = \"off\""), "warehouse", &dir)
        .unwrap_err()
        .to_string();
    assert!(err.contains("raise workspace.smoothing"), "{err}");
    let err = Scene::from_toml_str_in(&text("smoothing = 0.12"), "warehouse", &dir)
        .unwrap_err()
        .to_string();
    assert!(err.contains("raise workspace.smoothing"), "{err}");
}
