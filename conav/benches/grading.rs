//! Graded node placement against equispaced nodes (issue 10): map builds to 1e-13 of
//! `scenes/paper-fig2-polygons.toml` (the paper's letter-C workspace as rounded 160-gons) and
//! `scenes/office` (a grid contour), and atlas builds of the synthetic three-room building,
//! each with `Grading::Off` (equispaced, the default) and `Grading::GRADED`. Prints
//! the nodes per boundary (per chart) of both first.
//!
//! ```text
//! cargo bench -p conav --bench grading
//! ```

use std::hint::black_box;
use std::path::PathBuf;

use conav::atlas::{Atlas, AtlasParams, samples};
use conav::conformal::nodes::Grading;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::scene::Scene;
use criterion::{Criterion, criterion_group, criterion_main};

fn modes() -> [(&'static str, Grading); 2] {
    [("equispaced", Grading::Off), ("graded", Grading::GRADED)]
}

fn build(scene: &Scene, grading: Grading) -> ConformalMap {
    let params = KoebeParams {
        grading,
        ..KoebeParams::default()
    };
    ConformalMap::compute(&scene.region, scene.center, &params, &mut |_| {}).expect("map")
}

fn benches(c: &mut Criterion) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut group = c.benchmark_group("map_build");
    group.sample_size(10);
    for (name, file) in [
        ("letter_c_polygons", "scenes/paper-fig2-polygons.toml"),
        ("office", "scenes/office/office.toml"),
    ] {
        let scene = Scene::load(root.join(file)).expect("scene");
        for (mode, grading) in modes() {
            let map = build(&scene, grading);
            let r = map.report();
            eprintln!(
                "{name} {mode}: nodes {:?}, sweeps {}, build {:.3} s",
                r.nodes, r.sweeps, r.build_seconds
            );
        }
        for (mode, grading) in modes() {
            group.bench_function(format!("{name}/{mode}"), |b| {
                b.iter(|| build(black_box(&scene), grading))
            });
        }
    }
    group.finish();
    let mut group = c.benchmark_group("atlas_build");
    group.sample_size(10);
    let grid = samples::three_rooms();
    for (mode, grading) in modes() {
        let mut params = AtlasParams::default();
        params.charts.koebe.grading = grading;
        let atlas = Atlas::build(&grid, 0.2, &params).expect("atlas");
        eprintln!(
            "three_rooms {mode}: {} charts, nodes {:?}",
            atlas.charts.len(),
            atlas
                .charts
                .iter()
                .map(|c| c.report.nodes.clone())
                .collect::<Vec<_>>()
        );
        group.bench_function(format!("three_rooms/{mode}"), |b| {
            b.iter(|| Atlas::build(black_box(&grid), 0.2, &params).unwrap())
        });
    }
    group.finish();
}

criterion_group!(grading, benches);
criterion_main!(grading);
