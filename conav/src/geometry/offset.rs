//! Offset curves: a closed curve moved by a distance d along its normal, growing (d > 0) or
//! shrinking (d < 0) the region it encloses — how a robot of radius r becomes a point: every
//! obstacle grows by r and the outer boundary shrinks by r.
//!
//! ```text
//! o(t) = γ(t) + d·ν(t),   ν = the unit normal pointing out of the enclosed region
//! o′(t) = γ′(t)·(1 + d κ(t))   (κ > 0 where the curve is convex)
//! ```
//!
//! The offset is as smooth as γ where 1 + dκ > 0 and has a cusp where 1 + dκ reaches 0 (a
//! concave bend tighter than d for growing, a convex one for shrinking); such offsets are
//! refused with the radius of curvature that is too small. o is sampled and turned into a
//! [`SmoothCurve`] by FFT, doubling the samples until the spectrum has decayed. Global
//! self-intersections (two parts of the curve closer than 2|d|) are left to region
//! validation, which reports them.

use super::Curve;
use super::error::ShapeError;
use super::orientation::{Orientation, orientation};
use super::smooth::SmoothCurve;
use crate::C64;
use std::f64::consts::TAU;

/// Smallest 1 + dκ accepted: below it the offset is nearly singular (a near-cusp that needs
/// far more nodes than the bend is worth).
pub const MIN_SPEED_RATIO: f64 = 0.05;

/// Relative spectral tail at which the samples of an offset resolve it.
const TAIL: f64 = 1e-15;

/// Fewest and most samples of an offset curve.
const MIN_SAMPLES: usize = 1024;
const MAX_SAMPLES: usize = 1 << 16;

/// The curve `curve` (of scene kind `kind`) moved by `distance` along the normal out of the
/// region it encloses.
pub fn offset(
    curve: &dyn Curve,
    kind: &'static str,
    distance: f64,
) -> Result<SmoothCurve, ShapeError> {
    super::error::check_finite(kind, "offset distance", distance)?;
    // ν = −iγ′/|γ′| for a counter-clockwise curve (the right of the direction of travel).
    let outward = match orientation(curve) {
        Orientation::CounterClockwise => C64::new(0.0, -1.0),
        Orientation::Clockwise => C64::new(0.0, 1.0),
    };
    let mut n = MIN_SAMPLES;
    loop {
        let mut samples = Vec::with_capacity(n);
        for j in 0..n {
            let t = TAU * j as f64 / n as f64;
            let (p, d, d2) = (curve.point(t), curve.deriv(t), curve.deriv2(t));
            let speed = d.norm();
            // Curvature, positive where the enclosed region is convex: Im(conj(γ′)γ″)/|γ′|³ for
            // a counter-clockwise curve, its negative for a clockwise one (ν = ∓iγ′/|γ′|).
            let curvature = -(d.conj() * d2).im / speed.powi(3) * outward.im;
            let ratio = 1.0 + distance * curvature;
            if ratio < MIN_SPEED_RATIO {
                return Err(ShapeError::OffsetCusp {
                    shape: kind,
                    distance,
                    radius_of_curvature: 1.0 / curvature.abs(),
                    point: p,
                });
            }
            samples.push(p + outward * d / speed * distance);
        }
        match SmoothCurve::from_samples(kind, &samples, TAIL) {
            Err(ShapeError::Unresolved { .. }) if n < MAX_SAMPLES => n *= 2,
            result => return result,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Circle, Ellipse};

    #[test]
    fn circle_grows_and_shrinks_by_the_distance() {
        let circle = Circle::new(C64::new(1.0, 2.0), 0.5).unwrap();
        for d in [0.2, -0.3] {
            let grown = offset(&circle, "circle", d).unwrap();
            for j in 0..50 {
                let r = (grown.point(j as f64 * 0.1) - C64::new(1.0, 2.0)).norm();
                assert!((r - 0.5 - d).abs() < 1e-14, "{r}");
            }
        }
    }

    #[test]
    fn ellipse_offset_keeps_its_distance_and_shrinking_past_a_tip_is_refused() {
        let ellipse = Ellipse::new(C64::new(0.0, 0.0), [2.0, 1.0], 0.3).unwrap();
        let grown = offset(&ellipse, "ellipse", 0.25).unwrap();
        // The distance from each offset point to the ellipse is 0.25: check against the
        // original point along the normal it came from.
        for j in 0..200 {
            let t = TAU * j as f64 / 200.0;
            let (p, d) = (ellipse.point(t), ellipse.deriv(t));
            let normal = C64::new(0.0, -1.0) * d / d.norm();
            // The offset is parametrised like γ, so o(t) is the moved γ(t).
            assert!((grown.point(t) - (p + normal * 0.25)).norm() < 1e-13);
        }
        // Radius of curvature at the tips is b²/a = 0.5.
        match offset(&ellipse, "ellipse", -0.6) {
            Err(ShapeError::OffsetCusp {
                radius_of_curvature,
                ..
            }) => assert!((0.5 - 1e-9..0.6).contains(&radius_of_curvature)),
            other => panic!("{other:?}"),
        }
    }
}
