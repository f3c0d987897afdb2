//! Atlas builds (decomposition + every chart to 1e-13) of the synthetic buildings —
//! `atlas::samples::three_rooms` (15 m × 10 m, robot radius 0.2 m) and `hospital_wing`
//! (28 m × 12 m) — and, when `$CONAV_MAPS` or `../shared/maps/` holds it, the TurtleBot3 world
//! (robot radius 0.105 m). Issue 10's targets: three rooms ≤ 2 s, wing ≤ 5 s, TurtleBot3 ≤ 1 s.

use std::hint::black_box;
use std::path::PathBuf;

use conav::atlas::{Atlas, AtlasParams, samples};
use conav::occupancy::OccupancyGrid;
use criterion::{Criterion, criterion_group, criterion_main};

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

criterion_group!(atlas, benches);
criterion_main!(atlas);
