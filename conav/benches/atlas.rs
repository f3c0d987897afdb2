//! Atlas builds (decomposition + every chart to 1e-13) of the synthetic buildings —
//! `atlas::samples::three_rooms` (15 m × 10 m, robot radius 0.2 m) and `hospital_wing`
//! (28 m × 12 m) — and, when `$CONAV_MAPS` or `../shared/maps/` holds it, the TurtleBot3 world
//! (robot radius 0.105 m). Issue 10's targets: three rooms ≤ 2 s, wing ≤ 5 s, TurtleBot3 ≤ 1 s.
//!
//! `atlas_query/*` — the control query on an atlas (issue 10's target: ≤ 1 µs, a chart lookup
//! plus today's query) on the shipped three-rooms scene and, when found, the nav2-warehouse
//! scene (its atlas built once and cached in the target directory): `atlas_command` is one
//! [`AtlasController::command`] (ball test, index lookup, the stage's one-map query) and
//! `controller_command` the one-map [`Controller::command`] on the same stage and states, in
//! the same run; `charts_at_index` / `charts_at_brute` the chart lookup with the index and by
//! every chart's exact clearance, on random points of the grid. Each iteration cycles through
//! the states of the robot's first stage (a fixed-step run of robots[0] up to its first
//! hand-over).

use std::hint::black_box;
use std::path::PathBuf;

use conav::C64;
use conav::atlas::{Atlas, AtlasParams, samples};
use conav::control::{Command, Controller, RobotState};
use conav::mission::atlas::{build_atlas, plan_atlas};
use conav::mission::{AtlasController, AtlasStages};
use conav::occupancy::OccupancyGrid;
use conav::scene::Scene;
use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng, rngs::StdRng};

fn shared_map(name: &str, file: &str) -> Option<OccupancyGrid> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dirs = std::env::var_os("CONAV_MAPS")
        .map(PathBuf::from)
        .into_iter()
        .chain([
            here.join("../../shared/maps"),
            here.join("../../../shared/maps"),
        ]);
    dirs.map(|d| d.join(name).join(file))
        .find(|p| p.exists())
        .and_then(|p| conav::scene::load_occupancy_map(&p).ok())
}

fn benches(c: &mut Criterion) {
    let mut cases = vec![
        ("three_rooms", samples::three_rooms(), 0.2),
        ("hospital_wing", samples::hospital_wing(), 0.2),
    ];
    if let Some(grid) = shared_map("turtlebot3-world", "map.yaml") {
        cases.push(("turtlebot3_world", grid, 0.105));
    }
    let mut group = c.benchmark_group("atlas_build");
    group.sample_size(10);
    for (name, grid, radius) in &cases {
        let atlas = Atlas::build(grid, *radius, &AtlasParams::default()).expect("atlas");
        eprintln!(
            "{name}: {} charts ({} failed), nodes {:?}",
            atlas.charts.len(),
            atlas.failed.len(),
            atlas
                .charts
                .iter()
                .map(|c| c.report.nodes.iter().sum::<usize>())
                .collect::<Vec<_>>()
        );
        group.bench_function(*name, |b| {
            b.iter(|| Atlas::build(black_box(grid), *radius, &AtlasParams::default()).unwrap())
        });
    }
    group.finish();
}

/// The shipped nav2-warehouse scene file, if `$CONAV_MAPS` or `../shared/maps/` holds its map.
fn warehouse_scene() -> Option<Scene> {
    shared_map("nav2-warehouse", "warehouse.yaml")?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/maps/nav2-warehouse/nav2-warehouse.toml"
    );
    Scene::load(path).ok()
}

/// The scene's atlas, loaded from `cache` if it holds this grid's, else built and saved there.
fn scene_atlas(scene: &Scene, cache: &std::path::Path) -> Atlas {
    let plan = plan_atlas(scene).expect("the scene needs an atlas");
    if let Ok(atlas) = Atlas::load(cache, &plan.grid, plan.robot_radius, &plan.params) {
        return atlas;
    }
    let atlas = build_atlas(&plan).expect("atlas");
    let _ = atlas.save(cache);
    atlas
}

/// States of robots[0]'s first stage: a fixed-step kinematic run up to its first hand-over.
fn first_stage_states(stages: &AtlasStages<'_>, n: usize) -> Vec<RobotState> {
    let mut ctrl: AtlasController = stages.controller().expect("controller");
    let mut x = stages.robot().start;
    let mut states = Vec::new();
    let dt = 0.01;
    for _ in 0..100_000 {
        let state = RobotState::Point {
            position: x,
            velocity: C64::new(0.0, 0.0),
        };
        let c = ctrl.command(state, dt).expect("command");
        if c.stage > 0 {
            break;
        }
        states.push(state);
        let Command::Velocity(u) = c.command else {
            panic!("robots[0] is kinematic")
        };
        x += dt * u;
    }
    let step = (states.len() / n).max(1);
    states.into_iter().step_by(step).take(n).collect()
}

fn query_benches(c: &mut Criterion) {
    let three = {
        let text = include_str!("../../scenes/three-rooms/three-rooms.toml");
        Scene::from_toml_with_grid(text, "three-rooms", &samples::three_rooms()).unwrap()
    };
    let mut cases = vec![("three_rooms", three)];
    if let Some(scene) = warehouse_scene() {
        cases.push(("nav2_warehouse", scene));
    }
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let mut group = c.benchmark_group("atlas_query");
    for (name, scene) in &cases {
        let atlas = scene_atlas(scene, &tmp.join(format!("bench-atlas-{name}.json")));
        let stages = AtlasStages::from_scene(&atlas, scene, 0).expect("stages");
        let states = first_stage_states(&stages, 64);
        eprintln!(
            "{name}: {} charts, index {:.3} s ({} evaluations, {} lists, ≤ {} per cell), stages {:.3} s, route {:?}, {} states",
            atlas.charts.len(),
            atlas.index.build_seconds,
            atlas.index.evaluations,
            atlas.index.lists(),
            atlas.index.max_candidates(),
            stages.build_seconds(),
            stages.route().charts(),
            states.len()
        );
        let mut k = 0;
        let one = Controller::new(&stages.stage_navigations()[0].nav, stages.models()[0])
            .expect("one-map controller");
        group.bench_function(format!("{name}/controller_command"), |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                one.command(black_box(states[k]), 1e-3).unwrap()
            })
        });
        let mut ctrl = stages.controller().expect("controller");
        group.bench_function(format!("{name}/atlas_command"), |b| {
            b.iter(|| {
                k = (k + 1) % states.len();
                ctrl.command(black_box(states[k]), 1e-3).unwrap()
            })
        });
        let grid = &atlas.grid;
        let mut rng = StdRng::seed_from_u64(1);
        let points: Vec<C64> = (0..256)
            .map(|_| {
                grid.from_grid(C64::new(
                    rng.random_range(0.0..grid.width() as f64),
                    rng.random_range(0.0..grid.height() as f64),
                ))
            })
            .collect();
        group.bench_function(format!("{name}/charts_at_index"), |b| {
            b.iter(|| {
                k = (k + 1) % points.len();
                atlas.charts_at(black_box(points[k]))
            })
        });
        group.bench_function(format!("{name}/charts_at_brute"), |b| {
            b.iter(|| {
                k = (k + 1) % points.len();
                let z = black_box(points[k]);
                atlas
                    .charts
                    .iter()
                    .enumerate()
                    .map(|(i, c)| (i, c.clearance(z)))
                    .filter(|&(_, c)| c > 0.0)
                    .collect::<Vec<_>>()
            })
        });
    }
    group.finish();
}

criterion_group!(atlas, benches);
criterion_group!(query, query_benches);
criterion_main!(atlas, query);
