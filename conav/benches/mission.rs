//! Benchmarks of a mission on the real conformal map of `scenes/paper-fig2.toml` (built once,
//! outside the timing):
//!
//! * `mission_fig2/runs_parallel` — `Mission::run`: the four kinematic robots to the goal
//!   tolerance 1e-6, in parallel across robots (target: ≤ 50 ms in total).
//! * `mission_fig2/runs_sequential` — the same four runs one after another.
//! * `control_query_fig2/*` — one kinematic control query (T, T′, ∇φ, u) at a point near the
//!   letter C, raw and speed-normalised (target: ≤ 25 µs).

use conav::C64;
use conav::control::{Kinematic, SpeedProfile};
use conav::mission::Mission;
use conav::scene::Scene;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "../tests/support/mod.rs"]
mod support;
use support::default_map as build;

fn scene() -> Scene {
    support::shipped_scene("paper-fig2.toml")
}

fn runs(c: &mut Criterion) {
    let scene = scene();
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let mut group = c.benchmark_group("mission_fig2");
    group.sample_size(20);
    group.bench_function("runs_parallel", |b| {
        b.iter(|| {
            let runs = mission.run().unwrap();
            assert!(runs.iter().all(|r| r.summary.reached_goal));
            runs
        })
    });
    group.bench_function("runs_sequential", |b| {
        b.iter(|| {
            (0..mission.robots().len())
                .map(|i| mission.run_robot(i).unwrap())
                .collect::<Vec<_>>()
        })
    });
    group.finish();
}

fn control_query(c: &mut Criterion) {
    let scene = scene();
    let map = build(&scene);
    let mission = Mission::from_scene(&map, &scene).unwrap();
    let nav = mission.navigation();
    let raw = Kinematic::new(1.0).unwrap();
    let speed = raw.with_speed(SpeedProfile::new(0.5, 0.05).unwrap());
    // Just below the letter C (centre (0, −0.55)), where the start (0.05, −1) heads.
    let z = C64::new(0.05, -0.85);
    let mut group = c.benchmark_group("control_query_fig2");
    group.bench_function("raw", |b| b.iter(|| raw.query(nav, black_box(z)).unwrap()));
    group.bench_function("speed", |b| {
        b.iter(|| speed.query(nav, black_box(z)).unwrap())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: plotters is built without a registered font (see benches/control.rs).
    config = Criterion::default().without_plots();
    targets = runs, control_query
}
criterion_main!(benches);
