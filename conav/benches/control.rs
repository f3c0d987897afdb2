//! Benchmarks of the navigation/control hot path and of one kinematic run, on exact maps (the
//! lead re-runs them with the numerically built conformal map).
//!
//! * `navigation_eval/M` — φ and ∇φ on a sphere world with M obstacles (no map evaluation).
//! * `control_query/*` — one kinematic query on the exact Möbius map of the eccentric annulus
//!   (map evaluation + φ + ∇φ + u), raw and speed-normalised.
//! * `kinematic_run/*` — one speed-normalised run to the goal in the annulus.
//! * `navigation_eval/harmonic-M` — φ_H and ∇φ_H on the same sphere worlds.
//! * `control_query/*_harmonic_speed` — the speed-normalised query with φ_H: on the annulus and
//!   on paper-fig2's numerically built map.
//! * `harmonic_goal/paper-fig2` — moving the goal of φ_H on paper-fig2 (one Green's solve).
//! * `controller/*` — one [`Controller::command`] (the real-robot loop's call: state → command,
//!   limits applied), kinematic and unicycle, on the annulus and on the built map of
//!   scenes/paper-fig2.toml; and `map_eval2/paper-fig2` (T, T′, T″).

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::control::{Controller, Kinematic, Pose, RobotState, SpeedProfile, Unicycle};
use conav::navigation::testing::EccentricAnnulus;
use conav::navigation::{FunctionKind, HarmonicFunction, NavigationFunction, PulledBack};
use conav::scene::Scene;
use conav::sim::{SimParams, Simulator};
use conav::transform::Transformation;
use conav::transform::{Disk, SphereWorld};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// M small disks on a circle of radius 0.6.
fn ring_world(m: usize) -> SphereWorld {
    let radius = (0.25 * std::f64::consts::PI / m as f64).min(0.2);
    SphereWorld {
        obstacles: (0..m)
            .map(|i| Disk {
                center: C64::from_polar(0.6, std::f64::consts::TAU * i as f64 / m as f64),
                radius,
            })
            .collect(),
    }
}

fn navigation_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("navigation_eval");
    for m in [1usize, 4, 16] {
        let nav = NavigationFunction::new(&ring_world(m), C64::new(0.1, 0.05), 6).unwrap();
        let q = C64::new(-0.3, 0.25);
        group.bench_with_input(BenchmarkId::from_parameter(m), &q, |b, &q| {
            b.iter(|| nav.eval(black_box(q)))
        });
        let h = HarmonicFunction::new(&ring_world(m), C64::new(0.1, 0.05)).unwrap();
        group.bench_with_input(BenchmarkId::new("harmonic", m), &q, |b, &q| {
            b.iter(|| h.eval(black_box(q)))
        });
    }
    group.finish();
}

fn paper_fig2_map() -> ConformalMap {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/paper-fig2.toml");
    let scene = Scene::load(path).unwrap();
    ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .unwrap()
}

fn harmonic_goal(c: &mut Criterion) {
    let map = paper_fig2_map();
    let mut nav =
        PulledBack::with_function(&map, C64::new(0.0, 0.0), FunctionKind::Harmonic, 6).unwrap();
    let goals = [C64::new(-0.9, 0.2), C64::new(0.9, -0.1)];
    let mut i = 0;
    let mut group = c.benchmark_group("harmonic_goal");
    group.bench_function("paper-fig2", |b| {
        b.iter(|| {
            i += 1;
            nav.set_goal(black_box(goals[i % 2])).unwrap()
        })
    });
    group.finish();
}

fn control_query(c: &mut Criterion) {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let raw = Kinematic::new(1.0).unwrap();
    let speed = raw.with_speed(SpeedProfile::new(0.5, 0.05).unwrap());
    let z = C64::new(0.85, 0.01);
    let mut group = c.benchmark_group("control_query");
    group.bench_function("annulus_raw", |b| b.iter(|| raw.query(&nav, black_box(z))));
    group.bench_function("annulus_speed", |b| {
        b.iter(|| speed.query(&nav, black_box(z)))
    });
    let harmonic =
        PulledBack::with_function(&map, C64::new(-0.5, 0.3), FunctionKind::Harmonic, 6).unwrap();
    group.bench_function("annulus_harmonic_speed", |b| {
        b.iter(|| speed.query(&harmonic, black_box(z)))
    });
    let fig2 = paper_fig2_map();
    let kr = PulledBack::new(&fig2, C64::new(0.0, 0.0), 6).unwrap();
    let h2 =
        PulledBack::with_function(&fig2, C64::new(0.0, 0.0), FunctionKind::Harmonic, 6).unwrap();
    let z2 = C64::new(1.0, 0.6);
    group.bench_function("paper-fig2_kr_speed", |b| {
        b.iter(|| speed.query(&kr, black_box(z2)))
    });
    group.bench_function("paper-fig2_harmonic_speed", |b| {
        b.iter(|| speed.query(&h2, black_box(z2)))
    });
    group.finish();
}

fn kinematic_run(c: &mut Criterion) {
    let map = EccentricAnnulus::new(0.3, 0.4);
    let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6).unwrap();
    let robot = Kinematic::new(1.0)
        .unwrap()
        .with_speed(SpeedProfile::new(0.5, 0.05).unwrap());
    let sim = Simulator::new(&nav, robot, SimParams::default()).unwrap();
    let mut group = c.benchmark_group("kinematic_run");
    group.bench_function("annulus_speed", |b| {
        b.iter(|| sim.run(black_box(C64::new(0.85, 0.01))).unwrap())
    });
    group.finish();
}

fn controller(c: &mut Criterion) {
    let annulus = EccentricAnnulus::new(0.3, 0.4);
    let scene = Scene::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/paper-fig2.toml"
    ))
    .expect("scene");
    let map = ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("map");
    let mut group = c.benchmark_group("controller");
    let kinematic = Kinematic::new(1.0)
        .unwrap()
        .with_speed(SpeedProfile::new(0.5, 0.05).unwrap());
    let unicycle = Unicycle::new(0.5, 2.0)
        .unwrap()
        .with_max_acceleration(1.0)
        .unwrap()
        .with_final_heading(0.5)
        .unwrap();
    let pose = |x| RobotState::Pose {
        pose: Pose {
            position: x,
            heading: 0.3,
        },
        speed: 0.2,
    };
    let point = |x| RobotState::Point {
        position: x,
        velocity: C64::new(0.0, 0.0),
    };
    {
        let nav = PulledBack::new(&annulus, C64::new(-0.5, 0.3), 6).unwrap();
        let k = Controller::new(&nav, kinematic.into())
            .unwrap()
            .with_max_speed(0.5);
        let u = Controller::new(&nav, unicycle.into()).unwrap();
        let x = C64::new(0.85, 0.01);
        group.bench_function("annulus_kinematic", |b| {
            b.iter(|| k.command(black_box(point(x)), 1e-3))
        });
        group.bench_function("annulus_unicycle", |b| {
            b.iter(|| u.command(black_box(pose(x)), 1e-3))
        });
    }
    {
        let nav = PulledBack::new(&map, C64::new(0.0, 0.0), 6).unwrap();
        let k = Controller::new(&nav, kinematic.into())
            .unwrap()
            .with_max_speed(0.5);
        let u = Controller::new(&nav, unicycle.into()).unwrap();
        let xs: Vec<C64> = (0..64)
            .map(|j| C64::from_polar(0.9 + 0.3 * ((j % 4) as f64), 0.37 * j as f64))
            .filter(|&x| map.eval(x).is_ok())
            .collect();
        let mut i = 0;
        group.bench_function("paper-fig2_kinematic", |b| {
            b.iter(|| {
                i = (i + 1) % xs.len();
                k.command(black_box(point(xs[i])), 1e-3)
            })
        });
        group.bench_function("paper-fig2_unicycle", |b| {
            b.iter(|| {
                i = (i + 1) % xs.len();
                u.command(black_box(pose(xs[i])), 1e-3)
            })
        });
        group.bench_function("paper-fig2_map_eval2", |b| {
            b.iter(|| {
                i = (i + 1) % xs.len();
                map.eval2(black_box(xs[i]))
            })
        });
        group.bench_function("paper-fig2_map_eval", |b| {
            b.iter(|| {
                i = (i + 1) % xs.len();
                map.eval(black_box(xs[i]))
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: the workspace's plotters is built with `ab_glyph` and no registered font, which
    // makes criterion's plotting panic (FontUnavailable).
    config = Criterion::default().without_plots();
    targets = navigation_eval, control_query, kinematic_run, harmonic_goal, controller
}
criterion_main!(benches);
