//! The exact crowding family Ω_L = atanh(tanh L · 𝔻), a stadium of length ≈ 2L and width π/2
//! whose Riemann map is known: T(z) = tanh z / tanh L (T(0) = 0, T′(0) > 0). The foundation
//! test of the atlas (NAVIGATION-NOTES.md §1): |T′| at the far end falls like e^{−2L}, so one
//! chart stops being accurate as L grows.
//!
//! The boundary |tanh z| = tanh L is, with z = x + iy,
//!
//! ```text
//! cos 2y = cosh 2x / cosh 2L,   |x| ≤ L,
//! ```
//!
//! parametrised as x = L cos θ, y = sgn(sin θ) · asin(√(δ/2)) with
//! δ = 1 − cosh 2x / cosh 2L = 2 sinh(L + x) sinh(L − x) / cosh 2L and L − x = 2L sin²(θ/2)
//! (no cancellation anywhere). This parametrisation is analytic and its speed stays between
//! about √(2L)/2 and L, so a trigonometric interpolant of a few hundred samples resolves it
//! to rounding; the usual parameter t of atanh(tanh L · e^{it}) would crowd the ends into
//! |t| ≲ e^{−2L}.

use super::AtlasError;
use crate::C64;
use crate::geometry::{Region, Shape, ShapeError, SmoothCurve};

/// Samples of the boundary of Ω_L per unit of L (enough for L ≤ 12 to rounding).
const SAMPLES_PER_UNIT: usize = 64;

/// A point of ∂Ω_L at parameter θ (counter-clockwise from the right end).
pub fn stadium_point(l: f64, theta: f64) -> C64 {
    let (s, _) = (0.5 * theta).sin_cos();
    let l_minus_x = 2.0 * l * s * s;
    let x = l - l_minus_x;
    let delta = 2.0 * (l + x).sinh() * l_minus_x.sinh() / (2.0 * l).cosh();
    let y = (0.5 * delta).sqrt().min(1.0).asin();
    C64::new(x, if theta.sin() < 0.0 { -y } else { y })
}

/// The boundary of Ω_L as a smooth curve (`l` in [0.5, 12]).
pub fn stadium_curve(l: f64) -> Result<SmoothCurve, ShapeError> {
    let n = (SAMPLES_PER_UNIT as f64 * l.max(1.0)).ceil() as usize;
    let n = n.next_power_of_two().max(256);
    let samples: Vec<C64> = (0..n)
        .map(|j| stadium_point(l, std::f64::consts::TAU * j as f64 / n as f64))
        .collect();
    SmoothCurve::from_samples("stadium", &samples, 1e-14)
}

/// Ω_L as a region without obstacles.
pub fn stadium(l: f64) -> Result<Region, AtlasError> {
    if !(0.5..=12.0).contains(&l) {
        return Err(AtlasError::InvalidParameter {
            name: "stadium half-length L",
            value: l,
            expected: "must lie in [0.5, 12]",
        });
    }
    let curve = stadium_curve(l).map_err(|e| AtlasError::Geometry(e.to_string()))?;
    Region::new(Shape::from(curve), Vec::new()).map_err(|e| AtlasError::Geometry(e.to_string()))
}

/// The exact map T(z) = tanh z / tanh L and T′(z) = sech² z / tanh L.
pub fn stadium_map(l: f64, z: C64) -> (C64, C64) {
    let t = z.tanh();
    let c = 1.0 / l.tanh();
    (t * c, (C64::new(1.0, 0.0) - t * t) * c)
}
