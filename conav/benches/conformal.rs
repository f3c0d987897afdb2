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

/// One Riemann–Hilbert solve (the interior map of an ellipse): with a fresh factorisation
/// (row assembly + LU) and with the factors kept from a slightly different ellipse (row
/// assembly + iterative refinement with them), as in the later sweeps of the iteration.
fn riemann_hilbert(c: &mut Criterion) {
    use conav::conformal::neumann::{LuCache, solve_riemann_hilbert};
    use conav::conformal::spectral::Spectral;
    let ellipse = |n: usize, b: f64| -> (Vec<C64>, Vec<C64>) {
        (0..n)
            .map(|j| {
                let s = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
                (
                    C64::new(2.0 * s.cos(), b * s.sin()),
                    C64::new(-2.0 * s.sin(), b * s.cos()),
                )
            })
            .unzip()
    };
    let mut group = c.benchmark_group("riemann_hilbert");
    group.sample_size(10);
    for n in [1024, 2048] {
        let sp = Spectral::new(n);
        let (eta, deta) = ellipse(n, 1.0);
        let a: Vec<C64> = eta.clone();
        let mu: Vec<f64> = a.iter().map(|a| -a.norm().ln()).collect();
        group.bench_function(BenchmarkId::new("fresh", n), |b| {
            b.iter(|| {
                let mut cache = LuCache::default();
                black_box(solve_riemann_hilbert(&eta, &deta, &a, &mu, &sp, &mut cache))
            })
        });
        let mut kept = LuCache::default();
        let (eta0, deta0) = ellipse(n, 1.0 + 1e-6);
        solve_riemann_hilbert(&eta0, &deta0, &eta0, &mu, &sp, &mut kept).expect("solves");
        group.bench_function(BenchmarkId::new("kept", n), |b| {
            b.iter(|| black_box(solve_riemann_hilbert(&eta, &deta, &a, &mu, &sp, &mut kept)))
        });
    }
    group.finish();
}

criterion_group!(conformal, benches, scenes, riemann_hilbert);
criterion_main!(conformal);
