//! Build and evaluation cost of the conformal engine on exact test domains (images of circle
//! domains under a univalent function): growth with the number of obstacles M and with the
//! nodes per boundary, and one (T, T′) evaluation by the compact and the composed evaluator.

use std::hint::black_box;

use conav::C64;
use conav::conformal::ConformalMap;
use conav::conformal::{ComposedMap, Domain, KoebeParams, NodeCount};
use conav::geometry::Curve;
use conav::scene::Scene;
use conav::transform::Transformation;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

#[path = "../tests/support/mod.rs"]
mod support;
use support::{CircleDomain, Univalent};

/// `m` holes of radius 0.09 on a jittered grid inside the unit disk.
fn grid_holes(m: usize) -> Vec<(C64, f64)> {
    let mut out = Vec::new();
    let mut k = 0;
    'outer: for ring in [0.35f64, 0.7] {
        let count = if ring < 0.5 { 5 } else { 9 };
        for j in 0..count {
            if out.len() == m {
                break 'outer;
            }
            let a = 2.0 * std::f64::consts::PI * (j as f64 + 0.3 * (k % 2) as f64) / count as f64;
            out.push((C64::from_polar(ring, a), 0.09));
            k += 1;
        }
    }
    assert_eq!(out.len(), m, "grid_holes supports up to 14 holes");
    out
}

fn build(dom: &CircleDomain, nodes: NodeCount) -> ComposedMap {
    let outer = dom.outer();
    let obstacles = dom.obstacles();
    let domain = Domain {
        outer: &outer,
        obstacles: obstacles.iter().map(|c| c as &dyn Curve).collect(),
        obstacle_points: dom.holes.iter().map(|&(c, _)| dom.phi.f(c)).collect(),
        center: C64::new(0.0, 0.0),
    };
    let params = KoebeParams {
        nodes,
        ..KoebeParams::default()
    };
    ComposedMap::compute(&domain, &params, &mut |_| {}).expect("converges")
}

fn benches(c: &mut Criterion) {
    let phi = Univalent::Quadratic(C64::new(0.2, 0.1));
    let mut group = c.benchmark_group("build_vs_obstacles");
    group.sample_size(10);
    for m in [1, 2, 4, 8, 12] {
        let dom = CircleDomain {
            phi,
            holes: grid_holes(m),
        };
        group.bench_with_input(BenchmarkId::from_parameter(m), &dom, |b, dom| {
            b.iter(|| black_box(build(dom, NodeCount::Auto)))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("build_vs_nodes_4_obstacles");
    group.sample_size(10);
    let dom = CircleDomain {
        phi,
        holes: grid_holes(4),
    };
    for n in [128, 256, 512, 1024] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| black_box(build(&dom, NodeCount::Fixed(n))))
        });
    }
    group.finish();

    let map = build(&dom, NodeCount::Auto);
    let z = phi.f(C64::new(0.1, 0.2));
    c.bench_function("eval_compact_4_obstacles", |b| {
        b.iter(|| black_box(map.eval(black_box(z))))
    });
    c.bench_function("eval_composed_4_obstacles", |b| {
        b.iter(|| black_box(map.eval_composed(black_box(z))))
    });
}

/// The shipped scenes: build to 1e-13 with automatic nodes, and one (T, T′) evaluation with and
/// without the point-location check.
fn scenes(c: &mut Criterion) {
    let mut group = c.benchmark_group("build_scene");
    group.sample_size(10);
    for name in ["paper-fig2", "paper-fig4", "twelve-ellipses"] {
        let scene = Scene::load(format!("../scenes/{name}.toml")).expect("scene");
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    ConformalMap::compute(
                        &scene.region,
                        scene.center,
                        &KoebeParams::default(),
                        &mut |_| {},
                    )
                    .expect("converges"),
                )
            })
        });
    }
    group.finish();
    let scene = Scene::load("../scenes/paper-fig2.toml").expect("scene");
    let map = ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("converges");
    let z = C64::new(0.3, 0.2);
    c.bench_function("eval_fig2_checked", |b| {
        b.iter(|| black_box(map.eval(black_box(z))))
    });
    c.bench_function("eval_fig2_unchecked", |b| {
        b.iter(|| black_box(map.eval_unchecked(black_box(z))))
    });
    c.bench_function("eval_fig2_composed", |b| {
        b.iter(|| black_box(map.composed().eval_composed(black_box(z))))
    });
}

criterion_group!(conformal, benches, scenes);
criterion_main!(conformal);
