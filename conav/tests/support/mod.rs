//! Exact test domains shared by the conformal-engine tests (MATH-NOTES "Exact test cases").
#![allow(dead_code)]

use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams};
use conav::geometry::Curve;
use conav::scene::Scene;

/// A univalent function φ with φ′ and φ″, used to build exact test domains φ(Ω).
#[derive(Clone, Copy, Debug)]
pub enum Univalent {
    /// w + a w², univalent on the closed unit disk for |a| < 1/2.
    Quadratic(C64),
    /// w e^{a w}, univalent for |a| ≤ 1.
    ExpTimes(C64),
    /// w / (1 − a w)², univalent for |a| < 1.
    Koebe(C64),
}

impl Univalent {
    pub fn f(&self, w: C64) -> C64 {
        match *self {
            Univalent::Quadratic(a) => w + a * w * w,
            Univalent::ExpTimes(a) => w * (a * w).exp(),
            Univalent::Koebe(a) => w / ((1.0 - a * w) * (1.0 - a * w)),
        }
    }
    pub fn df(&self, w: C64) -> C64 {
        match *self {
            Univalent::Quadratic(a) => 1.0 + 2.0 * a * w,
            Univalent::ExpTimes(a) => (1.0 + a * w) * (a * w).exp(),
            Univalent::Koebe(a) => (1.0 + a * w) / ((1.0 - a * w).powi(3)),
        }
    }
    pub fn d2f(&self, w: C64) -> C64 {
        match *self {
            Univalent::Quadratic(a) => 2.0 * a,
            Univalent::ExpTimes(a) => a * (2.0 + a * w) * (a * w).exp(),
            Univalent::Koebe(a) => 2.0 * a * (2.0 + a * w) / ((1.0 - a * w).powi(4)),
        }
    }
    /// φ⁻¹(z) by Newton's method from the guess `w0`.
    pub fn inverse(&self, z: C64, w0: C64) -> C64 {
        let mut w = w0;
        for _ in 0..50 {
            let step = (self.f(w) - z) / self.df(w);
            w -= step;
            if step.norm() < 1e-17 {
                break;
            }
        }
        w
    }
}

/// The curve φ(c + r e^{±it}).
#[derive(Clone, Copy, Debug)]
pub struct ImageCircle {
    pub phi: Univalent,
    pub center: C64,
    pub radius: f64,
    /// +1 counter-clockwise, −1 clockwise.
    pub sense: f64,
}

impl Curve for ImageCircle {
    fn point(&self, t: f64) -> C64 {
        self.phi
            .f(self.center + self.radius * C64::from_polar(1.0, self.sense * t))
    }
    fn deriv(&self, t: f64) -> C64 {
        let e = C64::from_polar(1.0, self.sense * t);
        let w = self.center + self.radius * e;
        self.phi.df(w) * C64::new(0.0, self.sense * self.radius) * e
    }
    fn deriv2(&self, t: f64) -> C64 {
        let e = C64::from_polar(1.0, self.sense * t);
        let w = self.center + self.radius * e;
        let dw = C64::new(0.0, self.sense * self.radius) * e;
        self.phi.d2f(w) * dw * dw - self.phi.df(w) * self.radius * e
    }
}

/// An ellipse a cos t + i b sin t (sense +1) or its reverse (sense −1), centred at 0.
#[derive(Clone, Copy, Debug)]
pub struct TestEllipse {
    pub a: f64,
    pub b: f64,
    pub sense: f64,
}

impl Curve for TestEllipse {
    fn point(&self, t: f64) -> C64 {
        let t = self.sense * t;
        C64::new(self.a * t.cos(), self.b * t.sin())
    }
    fn deriv(&self, t: f64) -> C64 {
        let u = self.sense * t;
        self.sense * C64::new(-self.a * u.sin(), self.b * u.cos())
    }
    fn deriv2(&self, t: f64) -> C64 {
        let u = self.sense * t;
        C64::new(-self.a * u.cos(), -self.b * u.sin())
    }
}

/// A circle domain: the unit disk minus disks (c_k, r_k), and its image under φ.
pub struct CircleDomain {
    pub phi: Univalent,
    pub holes: Vec<(C64, f64)>,
}

impl CircleDomain {
    pub fn outer(&self) -> ImageCircle {
        ImageCircle {
            phi: self.phi,
            center: C64::new(0.0, 0.0),
            radius: 1.0,
            sense: 1.0,
        }
    }
    pub fn obstacles(&self) -> Vec<ImageCircle> {
        self.holes
            .iter()
            .map(|&(c, r)| ImageCircle {
                phi: self.phi,
                center: c,
                radius: r,
                sense: -1.0,
            })
            .collect()
    }
    /// Is w in the closed circle domain, at least `margin` from its boundary?
    pub fn contains(&self, w: C64, margin: f64) -> bool {
        w.norm() <= 1.0 - margin
            && self
                .holes
                .iter()
                .all(|&(c, r)| (w - c).norm() >= r + margin)
    }
}

/// A small deterministic generator (xorshift), so tests need no seed plumbing.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn in_disk(&mut self) -> C64 {
        loop {
            let w = C64::new(2.0 * self.next_f64() - 1.0, 2.0 * self.next_f64() - 1.0);
            if w.norm() < 1.0 {
                return w;
            }
        }
    }
}

/// A shipped scene by file name (`"paper-fig2.toml"`).
pub fn shipped_scene(name: &str) -> Scene {
    let path = format!("{}/../scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The scene's map with default parameters.
pub fn default_map(scene: &Scene) -> ConformalMap {
    ConformalMap::compute(
        &scene.region,
        scene.center,
        &KoebeParams::default(),
        &mut |_| {},
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// The largest distance of T(z) from the image circle over `per_boundary` equispaced points of
/// every boundary — between the nodes, unlike the report's circularity (measured at them).
pub fn boundary_residual(map: &ConformalMap, per_boundary: usize) -> f64 {
    use conav::transform::BoundaryRole;
    let region = map.region();
    let mut worst: f64 = 0.0;
    for role in region.roles() {
        let (center, radius) = match role {
            BoundaryRole::Outer => (C64::new(0.0, 0.0), 1.0),
            BoundaryRole::Obstacle(i) => (map.circles()[i].center, map.circles()[i].radius),
        };
        for j in 0..per_boundary {
            let t = std::f64::consts::TAU * (j as f64 + 0.37) / per_boundary as f64;
            let w = map.eval_unchecked(region.boundary(role).point(t)).w;
            worst = worst.max(((w - center).norm() - radius).abs());
        }
    }
    worst
}
