//! The engine on the shipped scenes: the paper's convergence claim, invariance under the
//! orientation of the input curves and the order of the obstacles, and the node-count sweep.

mod support;

use conav::C64;
use conav::conformal::{ComposedMap, ConformalMap, Domain, KoebeParams, NodeCount};
use conav::geometry::Curve;
use conav::geometry::fourier::{Fourier, FourierTerm};
use conav::geometry::{Region, Shape};
use conav::scene::Scene;
use conav::transform::Transformation;
use support::{CircleDomain, Univalent};

fn build(path: &str) -> ConformalMap {
    let scene = Scene::load(path).expect("scene loads");
    ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("converges")
}

#[test]
fn paper_scenes_converge_in_seven_to_nine_sweeps() {
    // The paper: 7 sweeps to 5.4675e-14 (first simulation) and 3.0234e-14 (second).
    for path in ["../scenes/paper-fig2.toml", "../scenes/paper-fig4.toml"] {
        let map = build(path);
        let r = map.report();
        assert!(
            (7..=9).contains(&r.sweeps),
            "{path}: {} sweeps, history {:?}",
            r.sweeps,
            r.history
        );
        assert!(r.change() < 1e-13, "{path}: change {:.2e}", r.change());
        assert!(
            r.max_circularity() < 1e-13,
            "{path}: circularity {:.2e}",
            r.max_circularity()
        );
        // T(z_c) = 0 and T′(z_c) > 0 (the unique normalised map).
        let v = map.eval(r.center).expect("centre is inside");
        assert!(v.w.norm() < 1e-14, "{path}: T(z_c) = {}", v.w);
        assert!(
            v.dw.re > 0.0 && v.dw.im.abs() < 1e-13 * v.dw.re,
            "{path}: T'(z_c) = {}",
            v.dw
        );
    }
}

/// An ellipse as a Fourier curve, in either direction: (a+b)/2 e^{±it} + (a−b)/2 e^{∓it} + c.
fn fourier_ellipse(c: C64, a: f64, b: f64, sense: i32) -> Shape {
    let terms = [
        FourierTerm { k: 0, c },
        FourierTerm {
            k: sense,
            c: C64::new((a + b) / 2.0, 0.0),
        },
        FourierTerm {
            k: -sense,
            c: C64::new((a - b) / 2.0, 0.0),
        },
    ];
    Shape::Fourier(Fourier::new(&terms).expect("valid Fourier curve"))
}

#[test]
fn orientation_and_obstacle_order_change_nothing() {
    let outer = |s| fourier_ellipse(C64::new(0.0, 0.0), 1.6, 1.2, s);
    let obstacles = |s: i32| {
        vec![
            fourier_ellipse(C64::new(0.6, 0.3), 0.3, 0.15, s),
            fourier_ellipse(C64::new(-0.5, -0.2), 0.25, 0.2, -s),
            fourier_ellipse(C64::new(0.0, -0.7), 0.35, 0.12, s),
        ]
    };
    let center = Some(C64::new(0.05, 0.1));
    let params = KoebeParams::default();
    let a = Region::new(outer(1), obstacles(1)).unwrap();
    let b = Region::new(outer(-1), obstacles(-1)).unwrap();
    let mut permuted = obstacles(1);
    permuted.rotate_left(1);
    let c = Region::new(outer(1), permuted).unwrap();
    let ma = ConformalMap::compute(&a, center, &params, &mut |_| {}).unwrap();
    let mb = ConformalMap::compute(&b, center, &params, &mut |_| {}).unwrap();
    let mc = ConformalMap::compute(&c, center, &params, &mut |_| {}).unwrap();
    for k in 0..3 {
        let (da, db, dc) = (ma.circles()[k], mb.circles()[k], mc.circles()[(k + 2) % 3]);
        let e_rev = (da.center - db.center)
            .norm()
            .max((da.radius - db.radius).abs());
        let e_perm = (da.center - dc.center)
            .norm()
            .max((da.radius - dc.radius).abs());
        assert!(
            e_rev < 1e-12,
            "obstacle {k}: reversing orientations moved its circle by {e_rev:.2e}"
        );
        assert!(
            e_perm < 1e-12,
            "obstacle {k}: permuting obstacles moved its circle by {e_perm:.2e}"
        );
    }
    for z in [C64::new(0.3, 0.5), C64::new(-1.0, 0.4), C64::new(0.9, -0.6)] {
        let (wa, wb, wc) = (
            ma.eval(z).unwrap(),
            mb.eval(z).unwrap(),
            mc.eval(z).unwrap(),
        );
        assert!(
            (wa.w - wb.w).norm() < 1e-12,
            "T differs by {:.2e} after reversal",
            (wa.w - wb.w).norm()
        );
        assert!(
            (wa.w - wc.w).norm() < 1e-12,
            "T differs by {:.2e} after permutation",
            (wa.w - wc.w).norm()
        );
    }
}

#[test]
fn error_falls_with_the_node_count() {
    let dom = CircleDomain {
        phi: Univalent::Quadratic(C64::new(0.3, 0.1)),
        holes: vec![(C64::new(0.4, 0.1), 0.2), (C64::new(-0.35, -0.3), 0.2)],
    };
    let outer = dom.outer();
    let obstacles = dom.obstacles();
    let domain = Domain {
        outer: &outer,
        obstacles: obstacles.iter().map(|c| c as &dyn Curve).collect(),
        obstacle_points: dom.holes.iter().map(|&(c, _)| dom.phi.f(c)).collect(),
        center: C64::new(0.0, 0.0),
    };
    let mut errors = Vec::new();
    for n in [16, 32, 64, 128] {
        // At low n the iteration stalls at the discretisation error and reports failure; the
        // report still carries the circles it reached.
        let params = KoebeParams {
            nodes: NodeCount::Fixed(n),
            ..KoebeParams::default()
        };
        let report = match ComposedMap::compute(&domain, &params, &mut |_| {}) {
            Ok(map) => map.report().clone(),
            Err(conav::conformal::KoebeError::NoConvergence { report, .. }) => *report,
            Err(e) => panic!("n={n}: {e}"),
        };
        let err = dom
            .holes
            .iter()
            .zip(&report.circles)
            .map(|(&(c, r), d)| (d.center - c).norm().max((d.radius - r).abs()))
            .fold(0.0, f64::max);
        errors.push(err);
    }
    for w in errors.windows(2) {
        assert!(
            w[1] < 0.1 * w[0] || w[1] < 1e-12,
            "circle error must fall fast with n (16, 32, 64, 128): {errors:?}"
        );
    }
}
