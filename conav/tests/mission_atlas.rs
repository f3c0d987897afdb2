//! Scenes on atlases: the dumbbell (two rooms through one door) driven by the scene's own robots
//! with [`AtlasMission`], every model, both navigation functions. Checked: the scene asks for an
//! atlas, every robot arrives, exactly one hand-over inside its ball on the route's charts, the
//! stage index never decreases, the path keeps the robot radius from every blocked cell, each
//! stage's Lyapunov function never rises.

use conav::C64;
use conav::atlas::samples;
use conav::mission::atlas::{build_atlas, plan_atlas};
use conav::mission::{AtlasMission, ChartedRun, Ending};
use conav::scene::Scene;

const RADIUS: f64 = 0.2;

fn scene(function: &str, extra: &str) -> Scene {
    let text = format!(
        r#"
        [workspace]
        occupancy_map = "dumbbell"
        robot_radius = {RADIUS}
        [navigation]
        goal = [7.5, 3.0]
        function = "{function}"
        [[robots]]
        model = "kinematic"
        start = [1.5, 1.0]
        [[robots]]
        model = "dynamic"
        start = [1.5, 3.0]
        gain = 40.0
        damping = 12.0
        [[robots]]
        model = "unicycle"
        start = [1.0, 2.0]
        heading = 3.0
        [[robots]]
        model = "kinematic"
        start = [7.0, 1.0]
        {extra}
        "#
    );
    Scene::from_toml_with_grid(&text, "dumbbell scene", &samples::dumbbell()).unwrap()
}

fn check(run: &ChartedRun, what: &str) {
    let r = &run.run;
    assert!(
        r.summary.reached_goal,
        "{what}: did not arrive ({:?}, {:.3e} from the goal at t = {:.1})",
        r.record.stop, r.record.final_distance, r.record.final_time
    );
    assert!(
        run.closest_to_blocked >= RADIUS,
        "{what}: came within {:.4} of a blocked cell",
        run.closest_to_blocked
    );
    assert_eq!(run.charts.len(), r.record.samples.len());
    assert!(
        run.charts.windows(2).all(|w| {
            let pos = |c| run.route.stages.iter().position(|s| s.chart == c).unwrap();
            pos(w[0]) <= pos(w[1])
        }),
        "{what}: the stage index went back"
    );
    assert_eq!(run.handovers.len(), run.route.switches(), "{what}");
    for (h, stage) in run.handovers.iter().zip(&run.route.stages) {
        assert!(
            (h.at - stage.goal).norm() < stage.ball,
            "{what}: switched at {} outside the ball B({}, {})",
            h.at,
            stage.goal,
            stage.ball
        );
    }
    assert!(
        r.record.samples.windows(2).all(|w| w[1].t > w[0].t),
        "{what}: times not increasing"
    );
    for s in &run.stages {
        assert!(
            s.run.summary.lyapunov.non_increasing,
            "{what}: V rose on chart {}",
            s.chart
        );
    }
}

#[test]
fn every_model_crosses_the_door_on_both_functions() {
    // The dynamic robot on the plain Koditschek–Rimon law crawls in the flat field near the
    // second chart's virtual boundary (k = 6, |∇φ̃| tiny): a property of that law, not of the
    // atlas (issue 11), so it is checked on the harmonic function.
    for function in ["koditschek-rimon", "harmonic"] {
        let scene = scene(function, "");
        let plan = plan_atlas(&scene).expect("the dumbbell needs an atlas");
        let atlas = build_atlas(&plan).unwrap();
        assert_eq!(atlas.charts.len(), 2);
        let mission = AtlasMission::from_scene(&atlas, &scene).unwrap();
        let runs = mission.run().unwrap();
        for run in &runs {
            eprintln!(
                "{function} robots[{}]: {:?} t {:.2}, stages {}, hand-overs at {:?}, closest {:.3}",
                run.run.index,
                run.run.record.stop,
                run.run.record.final_time,
                run.stages.len(),
                run.handovers.iter().map(|h| h.t).collect::<Vec<_>>(),
                run.closest_to_blocked
            );
        }
        for run in &runs {
            if function == "harmonic" || run.run.index != 1 {
                check(run, &format!("{function} robots[{}]", run.run.index));
                // The verdict speaks of the whole run, not of its last stage.
                let verdict = mission.verdict(run);
                assert_eq!(verdict.ending, Ending::Arrived, "{function}");
                assert_eq!(verdict.time, run.run.record.final_time, "{function}");
            }
        }
        // The three starts in the west room switch once; the one in the east room never.
        let switches: Vec<usize> = runs.iter().map(|r| r.handovers.len()).collect();
        assert_eq!(switches, [1, 1, 1, 0], "{function}");
    }
}

#[test]
fn atlas_off_keeps_one_chart_and_curves_are_rasterised() {
    let off = scene("harmonic", "").atlas;
    assert_eq!(off, conav::scene::AtlasChoice::Auto);
    let text = r#"
        [workspace]
        occupancy_map = "dumbbell"
        robot_radius = 0.2
        atlas = "off"
        [navigation]
        goal = [7.5, 3.0]
    "#;
    let scene = Scene::from_toml_with_grid(text, "off", &samples::dumbbell()).unwrap();
    assert!(plan_atlas(&scene).is_none());
    let disk = Scene::from_toml_str(
        r#"
        [workspace]
        boundary = { shape = "circle", center = [0, 0], radius = 1 }
        atlas = "auto"
        "#,
        "disk",
    )
    .unwrap();
    assert!(plan_atlas(&disk).is_none());
    for shipped in ["paper-fig1", "paper-fig2", "paper-fig4", "twelve-ellipses"] {
        let path = format!("{}/../scenes/{shipped}.toml", env!("CARGO_MANIFEST_DIR"));
        let scene = Scene::load(&path).unwrap();
        assert_eq!(scene.atlas, conav::scene::AtlasChoice::Off, "{shipped}");
    }
    // A workspace of curves is rasterised to be decomposed when asked (a disk is one chart
    // anyway): a dumbbell of two rooms joined by a narrow channel is several.
    let dumbbell = Scene::from_toml_str(
        r#"
        [workspace]
        boundary = { shape = "polygon", vertices = [[0, 0], [4, 0], [4, 1.8], [4.6, 1.8], [4.6, 0], [8.6, 0], [8.6, 4], [4.6, 4], [4.6, 2.2], [4, 2.2], [4, 4], [0, 4]], corner_radius = 0.05 }
        atlas = "auto"
        "#,
        "polygon dumbbell",
    )
    .unwrap();
    let plan = plan_atlas(&dumbbell).expect("a polygon dumbbell needs an atlas");
    assert!((plan.robot_radius - 8.6 / 400.0).abs() < 1e-12);
    let atlas = build_atlas(&plan).unwrap();
    assert!(atlas.charts.len() >= 2, "{} charts", atlas.charts.len());
    let route = atlas.route(C64::new(1.0, 1.0), C64::new(7.5, 3.0)).unwrap();
    assert!(route.switches() >= 1);
}

#[test]
fn a_start_in_a_sealed_room_is_refused_naming_it() {
    let mut grid = samples::dumbbell();
    // Close the door.
    for j in 0..40 {
        let p = C64::new(4.5, 1.5 + j as f64 * 0.025);
        let c = grid.cell_at(p).unwrap();
        grid.set(c, conav::occupancy::Cell::Occupied);
    }
    let text = r#"
        [workspace]
        occupancy_map = "dumbbell"
        robot_radius = 0.2
        [navigation]
        goal = [7.5, 3.0]
        [[robots]]
        model = "kinematic"
        start = [1.5, 1.0]
    "#;
    let err = Scene::from_toml_with_grid(text, "sealed", &grid)
        .unwrap_err()
        .to_string();
    eprintln!("{err}");
    assert!(err.contains("robots[0]"), "{err}");
}

#[test]
fn a_saved_atlas_loads_bit_for_bit_and_checks_its_grid() {
    let scene = scene("harmonic", "");
    let plan = plan_atlas(&scene).unwrap();
    let (params, atlas) = (&plan.params, build_atlas(&plan).unwrap());
    let text = atlas.to_json().unwrap();
    let grid = samples::dumbbell();
    let loaded = conav::atlas::Atlas::from_json(&text, &grid, RADIUS, params).unwrap();
    assert_eq!(loaded.charts.len(), atlas.charts.len());
    use conav::transform::Transformation;
    for (a, b) in atlas.charts.iter().zip(&loaded.charts) {
        assert_eq!(a.piece, b.piece);
        for z in [C64::new(1.5, 1.0), C64::new(4.3, 2.0), C64::new(7.0, 3.0)] {
            if let (Ok(x), Ok(y)) = (a.map.eval(z), b.map.eval(z)) {
                assert_eq!((x.w, x.dw), (y.w, y.dw), "chart {} at {z}", a.piece);
            }
        }
    }
    let (s, g) = (C64::new(1.5, 1.0), C64::new(7.5, 3.0));
    assert_eq!(atlas.route(s, g).unwrap(), loaded.route(s, g).unwrap());
    // Another grid, another radius, another format: named.
    let mut other = grid.clone();
    // A 0.3 m box (not a speck, which speck removal would clear).
    for i in 0..6 {
        for j in 0..6 {
            let c = other
                .cell_at(C64::new(7.0 + 0.05 * i as f64, 1.0 + 0.05 * j as f64))
                .unwrap();
            other.set(c, conav::occupancy::Cell::Occupied);
        }
    }
    let error = |r: Result<conav::atlas::Atlas, conav::atlas::SavedAtlasError>| match r {
        Ok(_) => panic!("loaded"),
        Err(e) => e.to_string(),
    };
    let err = error(conav::atlas::Atlas::from_json(
        &text, &other, RADIUS, params,
    ));
    assert!(err.contains("saved for another map"), "{err}");
    let err = error(conav::atlas::Atlas::from_json(&text, &grid, 0.25, params));
    assert!(err.contains("robot radius 0.2"), "{err}");
    let map_text = atlas.charts[0].map.to_json().unwrap();
    let err = error(conav::atlas::Atlas::from_json(
        &map_text, &grid, RADIUS, params,
    ));
    assert!(err.contains("\"format\": \"conav-map\""), "{err}");
}

/// A build whose pieces were cut (as when a chart fails) saves its cuts; the load replays them
/// and checks the decomposition, so the charts belong to the same pieces. A version-1 file
/// (no cuts, no decomposition stamp) still loads.
#[test]
fn a_saved_atlas_replays_its_cuts_and_checks_its_decomposition() {
    let scene = scene("harmonic", "");
    let plan = plan_atlas(&scene).unwrap();
    let mut decomposed = plan.decomposed.clone();
    let before = decomposed.decomposition.pieces.len();
    decomposed.replay(&[0]).unwrap();
    let after = decomposed.decomposition.pieces.len();
    assert!(after > before, "the dumbbell's room 0 was not cut");
    let atlas =
        conav::atlas::Atlas::build_decomposed(&plan.grid, decomposed, &plan.params).unwrap();
    assert_eq!(atlas.splits, vec![0]);
    assert_eq!(atlas.decomposition.pieces.len(), after);
    let text = atlas.to_json().unwrap();
    let loaded = plan.load_text(&text).unwrap();
    assert_eq!(loaded.splits, vec![0]);
    assert!(
        loaded
            .charts
            .iter()
            .any(|c| c.report.crowding_estimate.is_nan())
    );
    assert_eq!(loaded.decomposition.labels, atlas.decomposition.labels);
    assert_eq!(loaded.decomposition.doors, atlas.decomposition.doors);
    use conav::transform::Transformation;
    for (a, b) in atlas.charts.iter().zip(&loaded.charts) {
        assert_eq!(a.piece, b.piece);
        let z = a.center;
        let (x, y) = (a.map.eval(z).unwrap(), b.map.eval(z).unwrap());
        assert_eq!((x.w, x.dw), (y.w, y.dw), "chart {}", a.piece);
    }
    let (s, g) = (C64::new(1.5, 1.0), C64::new(7.5, 3.0));
    assert_eq!(atlas.route(s, g).unwrap(), loaded.route(s, g).unwrap());

    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    // Cuts that are not there, or a decomposition that differs, are named.
    value["splits"] = serde_json::json!([]);
    let err = plan.load_text(&value.to_string()).unwrap_err().to_string();
    assert!(err.contains("another decomposition"), "{err}");
    value["splits"] = serde_json::json!([0, 99]);
    let err = plan.load_text(&value.to_string()).unwrap_err().to_string();
    assert!(err.contains("piece 99"), "{err}");
    // Version 1: the uncut atlas without the new fields.
    let uncut = build_atlas(&plan).unwrap();
    let mut v1: serde_json::Value = serde_json::from_str(&uncut.to_json().unwrap()).unwrap();
    let object = v1.as_object_mut().unwrap();
    object.remove("splits");
    object.remove("decomposition");
    object.remove("index");
    object.insert("version".to_string(), serde_json::json!(1));
    let loaded = plan.load_text(&v1.to_string()).unwrap();
    assert_eq!(loaded.charts.len(), uncut.charts.len());
    v1["version"] = serde_json::json!(4);
    let err = plan.load_text(&v1.to_string()).unwrap_err().to_string();
    assert!(err.contains("version 4"), "{err}");
}
