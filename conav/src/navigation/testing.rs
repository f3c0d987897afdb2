//! Exact `Transformation`s for tests and benchmarks (not part of the supported API).
//!
//! * [`IdentityMap`] — the workspace is itself a circle domain (a sphere world).
//! * [`EccentricAnnulus`] — {|z| < 1, |z − c| > r} onto {|w| < 1, |w| > ρ} by the Möbius map
//!   T(z) = (z − λ)/(1 − λz), λ = (1 + c² − r² − √((1 + c² − r²)² − 4c²))/(2c), ρ = |T(c + r)|.
//! * [`QuadraticImage`] — G = P(Ω) for a circle domain Ω and P(w) = w + a w² (|a| < ½, univalent
//!   on the half-plane Re(1 + 2aw) > 0 ⊃ closed unit disk); T = P⁻¹(z) = 2z/(1 + √(1 + 4az)),
//!   exact because 1 + 4aP(w) = (1 + 2aw)² and the principal root is 1 + 2aw there.
//! * [`CountingMap`] — wraps a map and counts `eval` calls.

use crate::C64;
use crate::transform::{
    BoundaryRole, Disk, EvalError, Location, MapJet, MapValue, SphereWorld, Transformation,
};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Boundary tolerance of the exact maps' `locate`.
pub const LOCATE_TOL: f64 = 1e-12;

fn locate_from_clearances(clear: impl Iterator<Item = (BoundaryRole, f64)>) -> Location {
    let mut worst = (BoundaryRole::Outer, f64::INFINITY);
    for c in clear {
        if c.1 < worst.1 {
            worst = c;
        }
    }
    if worst.1.is_nan() {
        Location::Outside(BoundaryRole::Outer)
    } else if worst.1 > LOCATE_TOL {
        Location::Inside
    } else if worst.1 >= -LOCATE_TOL {
        Location::OnBoundary(worst.0)
    } else {
        Location::Outside(worst.0)
    }
}

fn check_point(z: C64, loc: Location) -> Result<(), EvalError> {
    if !(z.re.is_finite() && z.im.is_finite()) {
        return Err(EvalError::NotFinite { point: z });
    }
    match loc {
        Location::Outside(boundary) => Err(EvalError::OutsideWorkspace { point: z, boundary }),
        _ => Ok(()),
    }
}

/// The identity on a sphere world.
#[derive(Clone, Debug)]
pub struct IdentityMap {
    pub world: SphereWorld,
}

impl IdentityMap {
    pub fn new(obstacles: &[(C64, f64)]) -> Self {
        IdentityMap {
            world: SphereWorld {
                obstacles: obstacles
                    .iter()
                    .map(|&(center, radius)| Disk { center, radius })
                    .collect(),
            },
        }
    }
}

impl Transformation for IdentityMap {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        check_point(z, self.locate(z))?;
        Ok(MapValue {
            w: z,
            dw: C64::new(1.0, 0.0),
        })
    }
    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        let v = self.eval(z)?;
        Ok(MapJet {
            w: v.w,
            dw: v.dw,
            d2w: C64::new(0.0, 0.0),
        })
    }
    fn sphere_world(&self) -> &SphereWorld {
        &self.world
    }
    fn locate(&self, z: C64) -> Location {
        locate_from_clearances(self.world.clearances(z))
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.world.clearances(z).map(|c| c.1));
    }
}

/// The eccentric annulus {|z| < 1, |z − c| > r} (c real) and its exact Möbius map.
#[derive(Clone, Debug)]
pub struct EccentricAnnulus {
    pub c: f64,
    pub r: f64,
    pub lambda: f64,
    pub rho: f64,
    world: SphereWorld,
}

impl EccentricAnnulus {
    /// Panics unless 0 < c, 0 < r and c + r < 1 (a test fixture).
    pub fn new(c: f64, r: f64) -> Self {
        assert!(c > 0.0 && r > 0.0 && c + r < 1.0, "bad annulus c={c} r={r}");
        let s = 1.0 + c * c - r * r;
        let lambda = (s - (s * s - 4.0 * c * c).sqrt()) / (2.0 * c);
        let rho = ((c + r - lambda) / (1.0 - lambda * (c + r))).abs();
        EccentricAnnulus {
            c,
            r,
            lambda,
            rho,
            world: SphereWorld {
                obstacles: vec![Disk {
                    center: C64::new(0.0, 0.0),
                    radius: rho,
                }],
            },
        }
    }

    /// The inverse map T⁻¹(w) = (w + λ)/(1 + λw).
    pub fn inverse(&self, w: C64) -> C64 {
        (w + self.lambda) / (1.0 + self.lambda * w)
    }

    fn clear(&self, z: C64) -> [(BoundaryRole, f64); 2] {
        [
            (BoundaryRole::Outer, 1.0 - z.norm()),
            (BoundaryRole::Obstacle(0), (z - self.c).norm() - self.r),
        ]
    }
}

impl Transformation for EccentricAnnulus {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        check_point(z, self.locate(z))?;
        let den = 1.0 - self.lambda * z;
        Ok(MapValue {
            w: (z - self.lambda) / den,
            dw: (1.0 - self.lambda * self.lambda) / (den * den),
        })
    }
    /// T″ = 2λ(1 − λ²)/(1 − λz)³.
    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        let v = self.eval(z)?;
        let den = 1.0 - self.lambda * z;
        Ok(MapJet {
            w: v.w,
            dw: v.dw,
            d2w: 2.0 * self.lambda * (1.0 - self.lambda * self.lambda) / (den * den * den),
        })
    }
    fn sphere_world(&self) -> &SphereWorld {
        &self.world
    }
    fn locate(&self, z: C64) -> Location {
        locate_from_clearances(self.clear(z).into_iter())
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.clear(z).iter().map(|c| c.1));
    }
}

/// G = P(Ω), P(w) = w + a w², for a circle domain Ω; T = P⁻¹ in closed form.
#[derive(Clone, Debug)]
pub struct QuadraticImage {
    pub a: C64,
    world: SphereWorld,
}

impl QuadraticImage {
    /// Panics unless |a| < ½ (a test fixture).
    pub fn new(a: C64, obstacles: &[(C64, f64)]) -> Self {
        assert!(
            a.norm() < 0.5,
            "P(w) = w + a w² is univalent on the disk only for |a| < 1/2"
        );
        QuadraticImage {
            a,
            world: IdentityMap::new(obstacles).world,
        }
    }

    /// P(w).
    pub fn forward(&self, w: C64) -> C64 {
        w + self.a * w * w
    }

    fn inverse(&self, z: C64) -> C64 {
        2.0 * z / (1.0 + (1.0 + 4.0 * self.a * z).sqrt())
    }

    /// Distance from z to the image of the circle |w − c| = r: dense sampling, then Newton on
    /// the parameter (d/dt |P(c + r e^{it}) − z|² = 0).
    fn curve_distance(&self, z: C64, c: C64, r: f64) -> f64 {
        const SAMPLES: usize = 256;
        let point = |t: f64| self.forward(c + r * C64::from_polar(1.0, t));
        let mut best_t = 0.0;
        let mut best = f64::INFINITY;
        for j in 0..SAMPLES {
            let t = 2.0 * std::f64::consts::PI * j as f64 / SAMPLES as f64;
            let d = (point(t) - z).norm_sqr();
            if d < best {
                best = d;
                best_t = t;
            }
        }
        let mut t = best_t;
        for _ in 0..8 {
            let e = C64::from_polar(1.0, t);
            let w = c + r * e;
            let p = self.forward(w);
            let dw = C64::new(0.0, 1.0) * r * e; // dw/dt
            let p1 = (1.0 + 2.0 * self.a * w) * dw;
            let p2 = 2.0 * self.a * dw * dw + (1.0 + 2.0 * self.a * w) * (C64::new(0.0, 1.0) * dw);
            let diff = p - z;
            let f1 = (diff.conj() * p1).re;
            let f2 = p1.norm_sqr() + (diff.conj() * p2).re;
            if f2 <= 0.0 {
                break;
            }
            t -= f1 / f2;
        }
        best.sqrt().min((point(t) - z).norm())
    }

    fn clear(&self, z: C64) -> impl Iterator<Item = (BoundaryRole, f64)> + '_ {
        // Sign from the preimage; magnitude from the distance to the image curve.
        let w = self.inverse(z);
        self.world.clearances(w).map(move |(role, signed_w)| {
            let (c, r) = match role {
                BoundaryRole::Outer => (C64::new(0.0, 0.0), 1.0),
                BoundaryRole::Obstacle(i) => (
                    self.world.obstacles[i].center,
                    self.world.obstacles[i].radius,
                ),
            };
            (role, signed_w.signum() * self.curve_distance(z, c, r))
        })
    }
}

impl Transformation for QuadraticImage {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(EvalError::NotFinite { point: z });
        }
        let w = self.inverse(z);
        // Locate through the preimage (cheap and exact); `locate` below does the same.
        check_point(z, locate_from_clearances(self.world.clearances(w)))?;
        Ok(MapValue {
            w,
            dw: 1.0 / (1.0 + 2.0 * self.a * w),
        })
    }
    /// T′ = 1/P′(T) = 1/(1 + 2aT), so T″ = −2a T′³.
    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        let v = self.eval(z)?;
        Ok(MapJet {
            w: v.w,
            dw: v.dw,
            d2w: -2.0 * self.a * v.dw * v.dw * v.dw,
        })
    }
    fn sphere_world(&self) -> &SphereWorld {
        &self.world
    }
    fn locate(&self, z: C64) -> Location {
        locate_from_clearances(self.world.clearances(self.inverse(z)))
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.clear(z).map(|c| c.1));
    }
}

/// Counts `eval` calls of the wrapped map.
#[derive(Debug)]
pub struct CountingMap<T> {
    pub inner: T,
    evals: AtomicUsize,
}

impl<T> CountingMap<T> {
    pub fn new(inner: T) -> Self {
        CountingMap {
            inner,
            evals: AtomicUsize::new(0),
        }
    }
    /// Number of `eval` calls so far.
    pub fn evals(&self) -> usize {
        self.evals.load(Ordering::Relaxed)
    }
}

impl<T: Transformation> Transformation for CountingMap<T> {
    fn eval(&self, z: C64) -> Result<MapValue, EvalError> {
        self.evals.fetch_add(1, Ordering::Relaxed);
        self.inner.eval(z)
    }
    fn eval2(&self, z: C64) -> Result<MapJet, EvalError> {
        self.evals.fetch_add(1, Ordering::Relaxed);
        self.inner.eval2(z)
    }
    fn sphere_world(&self) -> &SphereWorld {
        self.inner.sphere_world()
    }
    fn locate(&self, z: C64) -> Location {
        self.inner.locate(z)
    }
    fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        self.inner.clearances(z, out)
    }
}
