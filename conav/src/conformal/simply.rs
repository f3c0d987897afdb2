//! Simply connected maps (paper Section V.A): the interior of a Jordan curve onto the unit
//! disk, and its exterior onto |w| > 1, each from one Neumann-kernel Riemann–Hilbert problem.
//!
//! ```text
//! interior (Γ counter-clockwise), T(z_c) = 0, T′(z_c) > 0:
//!   A = η − z_c, μ = −log|η − z_c|,  T(z) = e^{−c}(z − z_c)e^{(z − z_c) f(z)}
//!   T(η(s)) = e^{iθ(s)},  θ = arg(η − z_c) + υ,  T′(z_c) = e^{−c}
//! exterior (Γ clockwise, z_c inside Γ), T(∞) = ∞, T′(∞) > 0:
//!   A = 1, μ = log|η − z_c|,  T(z) = e^{c}(z − z_c)e^{−f(z)},  f(∞) = 0
//!   T(η(s)) = e^{iψ(s)},  ψ = arg(η − z_c) − υ,  T′(∞) = e^{c}
//! ```
//!
//! Off the boundary both maps are evaluated by barycentric Cauchy formulas ([`CauchySum`]):
//! the interior map directly from its boundary values; the exterior map after the inversion
//! ζ = 1/(z − z_c), which turns the exterior into a bounded domain, applied to the function
//! H = (z − z_c)/T(z) = e^{−c}e^{f}, holomorphic and non-zero there (H(∞) = e^{−c}).
//! Boundary values of derivatives come from the chain rule and one spectral derivative of the
//! smooth periodic function υ, never from differentiating node positions.

use super::cauchy::CauchySum;
use super::neumann::{LuCache, solve_riemann_hilbert};
use super::spectral::Spectral;
use crate::C64;

/// Which side of its boundary curve a simply connected map acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The bounded interior, mapped onto the unit disk.
    Interior,
    /// The unbounded exterior, mapped onto the exterior of the unit disk.
    Exterior,
}

/// A computed simply connected map with its boundary correspondence.
#[derive(Clone, Debug)]
pub struct SimpleMap {
    side: Side,
    center: C64,
    bary: CauchySum,
    boundary: Vec<C64>,
    boundary_ds: Vec<C64>,
    scale: f64,
    c_spread: f64,
}

impl SimpleMap {
    /// Maps the interior of the counter-clockwise curve with nodes `eta` (derivatives `deta`
    /// with respect to s) onto the unit disk with `center` ↦ 0 and a positive derivative there.
    pub fn interior(eta: &[C64], deta: &[C64], center: C64, sp: &Spectral) -> Option<Self> {
        Self::interior_with(eta, deta, center, sp, &mut LuCache::default())
    }

    /// [`SimpleMap::interior`], reusing (and updating) the factorisation kept in `cache` from
    /// an earlier solve on a nearby curve with the same node count.
    pub fn interior_with(
        eta: &[C64],
        deta: &[C64],
        center: C64,
        sp: &Spectral,
        cache: &mut LuCache,
    ) -> Option<Self> {
        let a: Vec<C64> = eta.iter().map(|&e| e - center).collect();
        let mu: Vec<f64> = a.iter().map(|a| -a.norm().ln()).collect();
        let rh = solve_riemann_hilbert(eta, deta, &a, &mu, sp, cache)?;
        let dups = sp.derivative(&rh.upsilon);
        let n = eta.len();
        let mut boundary = Vec::with_capacity(n);
        let mut boundary_ds = Vec::with_capacity(n);
        let mut derivs = Vec::with_capacity(n);
        for j in 0..n {
            let w = a[j] / a[j].norm() * C64::from_polar(1.0, rh.upsilon[j]);
            let theta_s = (deta[j] / a[j]).im + dups[j];
            let w_s = C64::new(0.0, theta_s) * w;
            boundary.push(w);
            boundary_ds.push(w_s);
            derivs.push(w_s / deta[j]);
        }
        let bary = CauchySum::new(eta, deta, &boundary, &derivs);
        Some(SimpleMap {
            side: Side::Interior,
            center,
            bary,
            boundary,
            boundary_ds,
            scale: (-rh.c).exp(),
            c_spread: rh.c_spread,
        })
    }

    /// Maps the exterior of the clockwise curve with nodes `eta` onto |w| > 1 with ∞ ↦ ∞ and a
    /// positive derivative at ∞; `center` is a point inside the curve.
    pub fn exterior(eta: &[C64], deta: &[C64], center: C64, sp: &Spectral) -> Option<Self> {
        Self::exterior_with(eta, deta, center, sp, &mut LuCache::default())
    }

    /// [`SimpleMap::exterior`], reusing (and updating) the factorisation kept in `cache`.
    pub fn exterior_with(
        eta: &[C64],
        deta: &[C64],
        center: C64,
        sp: &Spectral,
        cache: &mut LuCache,
    ) -> Option<Self> {
        let n = eta.len();
        let a = vec![C64::new(1.0, 0.0); n];
        let rel: Vec<C64> = eta.iter().map(|&e| e - center).collect();
        let mu: Vec<f64> = rel.iter().map(|r| r.norm().ln()).collect();
        let rh = solve_riemann_hilbert(eta, deta, &a, &mu, sp, cache)?;
        let dups = sp.derivative(&rh.upsilon);
        let mut boundary = Vec::with_capacity(n);
        let mut boundary_ds = Vec::with_capacity(n);
        let mut zeta = Vec::with_capacity(n);
        let mut dzeta = Vec::with_capacity(n);
        let mut h_vals = Vec::with_capacity(n);
        let mut h_derivs = Vec::with_capacity(n);
        for j in 0..n {
            let r = rel[j];
            let w = r / r.norm() * C64::from_polar(1.0, -rh.upsilon[j]);
            let psi_s = (deta[j] / r).im - dups[j];
            let i_psi_s = C64::new(0.0, psi_s);
            boundary.push(w);
            boundary_ds.push(i_psi_s * w);
            let z = r.inv();
            let dz = -deta[j] * z * z;
            // H = (η − z_c)/T, dH/ds = (η′ − (η − z_c)·iψ′)/T, H_ζ = (dH/ds)/(dζ/ds)
            let h = r / w;
            let h_s = (deta[j] - r * i_psi_s) / w;
            zeta.push(z);
            dzeta.push(dz);
            h_vals.push(h);
            h_derivs.push(h_s / dz);
        }
        let bary = CauchySum::new(&zeta, &dzeta, &h_vals, &h_derivs);
        Some(SimpleMap {
            side: Side::Exterior,
            center,
            bary,
            boundary,
            boundary_ds,
            scale: rh.c.exp(),
            c_spread: rh.c_spread,
        })
    }

    pub fn side(&self) -> Side {
        self.side
    }

    /// The point z_c of the normalisation (mapped to 0 by an interior map; the pole of the
    /// inversion, inside the curve, for an exterior map).
    pub fn center(&self) -> C64 {
        self.center
    }

    /// Images of the boundary nodes (on the unit circle).
    pub fn boundary_values(&self) -> &[C64] {
        &self.boundary
    }

    /// d/ds of the boundary images, by the chain rule (no differentiation of node positions).
    pub fn boundary_ds(&self) -> &[C64] {
        &self.boundary_ds
    }

    /// T′(z_c) for an interior map, T′(∞) for an exterior map.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Spread of the computed constant c of the Riemann–Hilbert problem (accuracy indicator).
    pub fn c_spread(&self) -> f64 {
        self.c_spread
    }

    /// Number of boundary nodes.
    pub fn len(&self) -> usize {
        self.boundary.len()
    }

    pub fn is_empty(&self) -> bool {
        self.boundary.is_empty()
    }

    /// (T(z), T′(z)) at a point of the closed domain (not checked).
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        match self.side {
            Side::Interior => self.bary.eval(z),
            Side::Exterior => {
                let zeta = (z - self.center).inv();
                let (h, h_zeta) = self.bary.eval(zeta);
                // T = (z − z_c)/H,  T′ = (H + ζ·H_ζ)/H²  (from dζ/dz = −ζ² and (z − z_c)ζ = 1)
                let w = (z - self.center) / h;
                let dw = (h + zeta * h_zeta) / (h * h);
                (w, dw)
            }
        }
    }
}
