//! Dense sampling of a closed curve for certified bounds: its length, and a lower bound of a
//! 1-Lipschitz function (a distance) over the whole curve from equispaced samples.

use super::Curve;
use crate::C64;
use std::f64::consts::TAU;

/// The length of a closed curve by the m-point trapezoidal rule (spectrally accurate for
/// smooth curves).
pub fn length(curve: &dyn Curve, m: usize) -> f64 {
    (0..m)
        .map(|j| curve.deriv(TAU * j as f64 / m as f64).norm())
        .sum::<f64>()
        * TAU
        / m as f64
}

/// A lower bound of min over the curve of the 1-Lipschitz function `f`: the smallest value at
/// m equispaced samples less half the largest step |γ′|·2π/m between neighbouring samples
/// (every point of the curve is within that of a sample when the samples resolve it).
pub fn lipschitz_min(curve: &dyn Curve, m: usize, f: impl Fn(C64) -> f64) -> f64 {
    let (mut lowest, mut step) = (f64::INFINITY, 0.0f64);
    for j in 0..m {
        let t = TAU * j as f64 / m as f64;
        lowest = lowest.min(f(curve.point(t)));
        step = step.max(curve.deriv(t).norm() * TAU / m as f64);
    }
    lowest - 0.5 * step
}
