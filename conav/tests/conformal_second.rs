//! T″ from the engine ([`conav::conformal::second`]) against exact maps (T = φ⁻¹ of circle
//! domains: T″ = −φ″(T)·T′³), against central differences of T′ on a paper scene, and the
//! exact test maps' T″ against the trait's finite-difference default.

#[path = "support/regions.rs"]
mod regions;

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::navigation::testing::{EccentricAnnulus, QuadraticImage};
use conav::scene::Scene;
use conav::transform::{EvalError, Location, MapJet, MapValue, SphereWorld, Transformation};
use regions::{ExactMap, ExactRegion, grid_holes, holes};

fn build(ex: &ExactRegion) -> ConformalMap {
    ConformalMap::compute(
        &ex.region,
        Some(ex.phi.center()),
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("exact region maps")
}

/// Largest error of T″ relative to max(|T″|, 1) over interior points and points 1e-2 … 1e-9
/// from every boundary.
fn worst_second_error(ex: &ExactRegion, map: &ConformalMap) -> f64 {
    let mut worst = 0.0f64;
    for w in ex.sample(300, &[1e-2, 1e-4, 1e-6, 1e-9], 40) {
        let z = ex.phi.f(w);
        let jet = map.eval2(z).expect("inside");
        let dw = 1.0 / ex.phi.df(w);
        let exact = -ex.phi.d2f(w) * dw * dw * dw;
        let value = map.eval(z).expect("inside");
        // The T, T′ of eval2 are eval's, bit for bit.
        assert_eq!(jet.value(), value, "at {z}");
        worst = worst.max((jet.d2w - exact).norm() / exact.norm().max(1.0));
    }
    worst
}

#[test]
fn second_derivative_of_quadratic_images() {
    for m in [1, 4, 12] {
        let ex = ExactRegion::new(ExactMap::Quadratic(C64::new(0.2, 0.1)), grid_holes(m));
        let map = build(&ex);
        let err = worst_second_error(&ex, &map);
        eprintln!("quadratic image, {m} holes: T″ relative error {err:.2e}");
        assert!(err < 1e-9, "T″ relative error {err:.2e} with {m} holes");
    }
}

#[test]
fn second_derivative_without_extension_into_the_obstacles() {
    // φ has poles inside the holes, so T does not continue into the obstacles.
    let eps = [
        C64::new(0.3, 0.1),
        C64::new(-0.2, 0.2),
        C64::new(0.25, 0.0),
        C64::new(0.1, -0.3),
    ];
    let h = holes(4);
    let ex = ExactRegion::new(ExactMap::pole_sum(&h, &eps), h);
    let map = build(&ex);
    let err = worst_second_error(&ex, &map);
    eprintln!("pole sum, 4 holes: T″ relative error {err:.2e}");
    assert!(err < 1e-9, "T″ relative error {err:.2e}");
}

#[test]
fn second_derivative_matches_differences_of_the_first_on_a_paper_scene() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/paper-fig2.toml");
    let scene = Scene::load(root).expect("scene");
    let map = ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .expect("map");
    map.prepare_second_derivative();
    let bb = scene.region.bounding_box();
    let h = 1e-4;
    let (mut worst, mut count) = (0.0f64, 0);
    for i in 0..40 {
        for j in 0..40 {
            let z = bb.min
                + C64::new(
                    bb.size().re * (i as f64 + 0.5) / 40.0,
                    bb.size().im * (j as f64 + 0.5) / 40.0,
                );
            let mut clear = Vec::new();
            map.clearances(z, &mut clear);
            if map.locate(z) != Location::Inside || clear.iter().any(|&c| c < 10.0 * h) {
                continue;
            }
            let jet = map.eval2(z).expect("inside");
            let d = |s: C64| map.eval(z + s).expect("inside").dw;
            // Fourth-order central differences along x and along y (T″ = ∂T′/∂x = −i ∂T′/∂y).
            let fd = |s: C64| (8.0 * (d(s) - d(-s)) - (d(2.0 * s) - d(-2.0 * s))) / (12.0 * s);
            let scale = jet.d2w.norm().max(jet.dw.norm()).max(1.0);
            for s in [C64::new(h, 0.0), C64::new(0.0, h)] {
                worst = worst.max((fd(s) - jet.d2w).norm() / scale);
            }
            count += 1;
        }
    }
    eprintln!("paper-fig2: T″ vs differences of T′ at {count} points: relative {worst:.2e}");
    assert!(count > 400, "only {count} points");
    assert!(worst < 1e-9, "T″ vs differences of T′: {worst:.2e}");
}

/// A map that keeps the trait's default `eval2` (finite differences).
struct Defaulted<'a>(&'a dyn Transformation);

impl Transformation for Defaulted<'_> {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        self.0.eval(z)
    }
    fn sphere_world(&self) -> &SphereWorld {
        self.0.sphere_world()
    }
    fn locate(&self, z: C64) -> Location {
        self.0.locate(z)
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        self.0.clearances(z, out)
    }
}

#[test]
fn exact_test_maps_agree_with_the_finite_difference_default() {
    let annulus = EccentricAnnulus::new(0.35, 0.25);
    let quadratic = QuadraticImage::new(C64::new(0.2, 0.1), &[(C64::new(0.4, 0.1), 0.15)]);
    let maps: [&dyn Transformation; 2] = [&annulus, &quadratic];
    for (k, map) in maps.into_iter().enumerate() {
        let defaulted = Defaulted(map);
        let mut worst = 0.0f64;
        for j in 0..200 {
            let z = C64::from_polar(0.9 * ((j % 10) as f64 + 0.5) / 10.0, 0.7 * j as f64);
            let (Ok(exact), Ok(fd)) = (map.eval2(z), defaulted.eval2(z)) else {
                continue;
            };
            let MapJet { d2w, .. } = exact;
            worst = worst.max((d2w - fd.d2w).norm() / d2w.norm().max(1.0));
        }
        eprintln!("map {k}: exact T″ vs the default's differences {worst:.2e}");
        assert!(worst < 1e-7, "map {k}: {worst:.2e}");
        assert!(
            worst > 0.0,
            "map {k}: the default must be a different computation"
        );
    }
    // The Möbius map's T″ at a point, by hand: 2λ(1 − λ²)/(1 − λz)³.
    let z = C64::new(-0.4, 0.3);
    let l = annulus.lambda;
    let exact = 2.0 * l * (1.0 - l * l) / (1.0 - l * z).powi(3);
    assert!((annulus.eval2(z).unwrap().d2w - exact).norm() < 1e-15);
}
