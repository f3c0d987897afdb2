//! Microsecond queries: one (T, T′) evaluation by the compact evaluator (resampled, and with
//! every node) against the reference composition, the checked evaluation, the inverse map, and
//! batches of 10⁶ points, on exact domains with 4 and 12 obstacles (images of circle domains
//! under w + a w², Fourier boundaries), and on the shipped scenes paper-fig2 and
//! twelve-ellipses and the office grid map (with the control query and the cost of building the
//! compact evaluator's quadtrees).

use std::hint::black_box;

use conav::C64;
use conav::conformal::{CompactMap, ConformalMap, KoebeParams, Resampling};
use conav::transform::Transformation;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

#[path = "../tests/support/regions.rs"]
mod regions;
use regions::{ExactMap, ExactRegion, grid_holes};

struct Case {
    m: usize,
    ex: ExactRegion,
    map: ConformalMap,
    /// Interior workspace points and their images.
    zs: Vec<C64>,
    ws: Vec<C64>,
}

fn case(m: usize) -> Case {
    let ex = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(m));
    let map = ConformalMap::compute(
        &ex.region,
        Some(ex.phi.center()),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("exact region maps");
    let ws = ex.sample(256, &[], 0);
    let zs = ws.iter().map(|&w| ex.phi.f(w)).collect();
    Case { m, ex, map, zs, ws }
}

/// Cycles through the case's points, one per iteration.
fn cycling<T>(points: &[C64], mut f: impl FnMut(C64) -> T) -> impl FnMut() -> T {
    let mut i = 0;
    move || {
        i = (i + 1) % points.len();
        f(black_box(points[i]))
    }
}

fn single_point(c: &mut Criterion) {
    let cases = [case(4), case(12)];
    for case in &cases {
        let report = case.map.compact_report();
        eprintln!(
            "{} obstacles: {} of {} nodes kept by resampling, agreement with the composition {:.1e}",
            case.m,
            report.kept_nodes(),
            report.built_nodes(),
            report.agreement.as_ref().map_or(f64::NAN, |a| a.value())
        );
    }
    let mut group = c.benchmark_group("eval_compact");
    for case in &cases {
        let composed = case.map.composed();
        let mut f = cycling(&case.zs, |z| composed.eval(z));
        group.bench_function(BenchmarkId::from_parameter(case.m), |b| b.iter(&mut f));
    }
    group.finish();

    let mut group = c.benchmark_group("eval_compact_every_node");
    for case in &cases {
        let mut composed = case.map.composed().clone();
        composed.resample(Resampling::Off);
        let mut f = cycling(&case.zs, |z| composed.eval(z));
        group.bench_function(BenchmarkId::from_parameter(case.m), |b| b.iter(&mut f));
    }
    group.finish();

    let mut group = c.benchmark_group("eval_composed");
    for case in &cases {
        let composed = case.map.composed();
        let mut f = cycling(&case.zs, |z| composed.eval_composed(z));
        group.bench_function(BenchmarkId::from_parameter(case.m), |b| b.iter(&mut f));
    }
    group.finish();

    let mut group = c.benchmark_group("eval_checked");
    for case in &cases {
        let mut f = cycling(&case.zs, |z| case.map.eval(z));
        group.bench_function(BenchmarkId::from_parameter(case.m), |b| b.iter(&mut f));
    }
    group.finish();

    let mut group = c.benchmark_group("inverse");
    for case in &cases {
        let mut f = cycling(&case.ws, |w| case.map.eval_inverse(w));
        group.bench_function(BenchmarkId::from_parameter(case.m), |b| b.iter(&mut f));
    }
    group.finish();
}

/// The shipped scenes of the targets: the paper's first simulation (paper-fig2) and
/// twelve elliptical obstacles, on random workspace points.
fn shipped(c: &mut Criterion) {
    use conav::control::Kinematic;
    use conav::navigation::PulledBack;
    use conav::scene::Scene;
    for name in ["paper-fig2", "twelve-ellipses", "office/office"] {
        let path = format!("{}/../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let scene = Scene::load(&path).expect("shipped scene");
        let map = ConformalMap::compute(
            &scene.region,
            scene.center,
            &KoebeParams::default(),
            &mut |_| {},
        )
        .expect("map");
        let goal = scene.navigation.map_or(C64::new(0.0, 0.0), |n| n.goal);
        let nav = PulledBack::new(&map, goal, 6).expect("goal inside");
        let robot = Kinematic::new(1.0).expect("gain");
        // Interior points: a Halton-like lattice kept where the region says inside.
        let bb = scene.region.bounding_box();
        let zs: Vec<C64> = (0..4000)
            .map(|k| {
                let (u, v) = ((k as f64 * 0.618_034) % 1.0, (k as f64 * 0.754_878) % 1.0);
                bb.min + C64::new(u * bb.size().re, v * bb.size().im)
            })
            .filter(|&z| scene.region.locate(z) == conav::transform::Location::Inside)
            .take(512)
            .collect();
        let ws: Vec<C64> = zs.iter().map(|&z| map.eval_unchecked(z).w).collect();
        eprintln!(
            "{name}: {} compact nodes of {}",
            map.compact_report().kept_nodes(),
            map.compact_report().built_nodes()
        );
        let name = name.rsplit('/').next().unwrap_or(name);
        let mut group = c.benchmark_group(format!("shipped_{name}"));
        let composed = map.composed();
        let mut f = cycling(&zs, |z| composed.eval(z));
        group.bench_function("eval_compact", |b| b.iter(&mut f));
        let mut f = cycling(&zs, |z| composed.eval_composed(z));
        group.bench_function("eval_composed", |b| b.iter(&mut f));
        let mut f = cycling(&zs, |z| map.eval(z));
        group.bench_function("eval_checked", |b| b.iter(&mut f));
        let mut f = cycling(&zs, |z| robot.query(&nav, z));
        group.bench_function("control_query", |b| b.iter(&mut f));
        let mut f = cycling(&ws, |w| map.eval_inverse(w));
        group.bench_function("inverse", |b| b.iter(&mut f));
        // What the quadtrees cost to build (both sums), against the sums alone.
        let strides = composed.compact().strides().to_vec();
        group.bench_function("compact_build", |b| {
            b.iter(|| black_box(CompactMap::new(composed.boundary_data(), &strides)))
        });
        group.bench_function("compact_build_without_cells", |b| {
            b.iter(|| {
                black_box(CompactMap::without_cells(
                    composed.boundary_data(),
                    &strides,
                ))
            })
        });
        group.finish();
        let mut group = c.benchmark_group(format!("shipped_{name}_batch_1e6"));
        group.sample_size(10);
        let many: Vec<C64> = (0..1_000_000).map(|k| zs[k % zs.len()]).collect();
        let many_w: Vec<C64> = (0..1_000_000).map(|k| ws[k % ws.len()]).collect();
        group.bench_function("eval", |b| b.iter(|| black_box(map.eval_batch(&many))));
        group.bench_function("inverse", |b| {
            b.iter(|| black_box(map.eval_inverse_batch(&many_w)))
        });
        group.finish();
    }
}

fn batches(c: &mut Criterion) {
    const N: usize = 1_000_000;
    let mut group = c.benchmark_group("batch_1e6");
    group.sample_size(10);
    for m in [4, 12] {
        let case = case(m);
        let ws = case.ex.sample(N, &[], 0);
        let zs: Vec<C64> = ws.iter().map(|&w| case.ex.phi.f(w)).collect();
        group.bench_function(BenchmarkId::new("eval", m), |b| {
            b.iter(|| black_box(case.map.eval_batch(&zs)))
        });
        group.bench_function(BenchmarkId::new("inverse", m), |b| {
            b.iter(|| black_box(case.map.eval_inverse_batch(&ws)))
        });
    }
    group.finish();
}

criterion_group! {
    name = fast;
    // No plots: the workspace's plotters has no registered font for criterion's charts.
    config = Criterion::default().without_plots();
    targets = single_point, batches, shipped
}
criterion_main!(fast);
