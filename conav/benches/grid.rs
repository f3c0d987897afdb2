//! Grid maps: a 20-obstacle occupancy grid (`occupancy::samples::scattered_obstacles(20)`,
//! 5 cm cells) turned into smooth boundaries for a robot of radius 0.15 m, and the whole
//! build — boundaries, region validation and the conformal map to 1e-13.

use std::hint::black_box;

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::geometry::{Region, Shape};
use conav::occupancy::{GridParams, GridWorkspace, grid_workspace, samples};
use criterion::{Criterion, criterion_group, criterion_main};

const ROBOT_RADIUS: f64 = 0.15;

fn boundaries(grid: &conav::occupancy::OccupancyGrid) -> GridWorkspace {
    let seeds = [("seed".to_string(), C64::new(0.0, 0.0))];
    grid_workspace(grid, ROBOT_RADIUS, &seeds, &GridParams::default()).expect("free space")
}

fn build(grid: &conav::occupancy::OccupancyGrid) -> ConformalMap {
    let space = boundaries(grid);
    let holes = space.holes.into_iter().map(Shape::from).collect();
    let region = Region::new(Shape::from(space.outer), holes).expect("valid region");
    ConformalMap::compute(&region, None, &KoebeParams::default(), &mut |_| {}).expect("map")
}

fn benches(c: &mut Criterion) {
    let grid = samples::scattered_obstacles(20);
    let map = build(&grid);
    let r = map.report();
    eprintln!(
        "20-obstacle grid: {} holes, {} sweeps, change {:.2e}, circularity {:.2e}, nodes {:?}",
        map.region().obstacle_count(),
        r.sweeps,
        r.change(),
        r.max_circularity(),
        r.nodes
    );
    let mut group = c.benchmark_group("grid_20_obstacles");
    group.sample_size(10);
    group.bench_function("boundaries", |b| b.iter(|| black_box(boundaries(&grid))));
    group.bench_function("map", |b| b.iter(|| black_box(build(&grid))));
    group.finish();
}

criterion_group!(grid_benches, benches);
criterion_main!(grid_benches);
