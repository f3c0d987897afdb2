//! Offset curves: a closed curve moved by a distance d along its normal, growing (d > 0) or
//! shrinking (d < 0) the region it encloses — how a robot of radius r becomes a point: every
//! obstacle grows by r and the outer boundary shrinks by r.
//!
//! ```text
//! o(t) = γ(t) + d·ν(t),   ν = the unit normal pointing out of the enclosed region
//! o′(t) = γ′(t)·(1 + d κ(t))   (κ > 0 where the curve is convex)
//! ```
//!
//! The offset is as smooth as γ where 1 + dκ > 0; it is then sampled and turned into a
//! [`SmoothCurve`] by FFT, doubling the samples until the spectrum has decayed.
//!
//! Where 1 + dκ reaches 0 (a concave bend of an obstacle tighter than d, a convex bend of the
//! outer boundary tighter than |d|), the raw offset forms swallowtails, and the true offset
//! has a corner there. Then the raw offset polyline is trimmed (`loops`) and rounded by
//! Gaussian smoothing of width |d|/3. Such corners are convex corners of the free space, so the
//! rounding moves them into the free space — the safe side; elsewhere it may cut arcs by
//! ~σ²/2ρ, so the result is checked against the original curve (every point at least |d| from
//! it) and the offset enlarged by the shortfall until it holds. Global self-intersections of
//! the exact offset (two parts of the curve closer than 2|d|) are pinches and are trimmed the
//! same way, keeping the larger part.

use super::Curve;
use super::error::ShapeError;
use super::orientation::{Orientation, orientation};
use super::polyline::{Polyline, Samples};
use super::sampling::lipschitz_min;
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

/// Samples of the raw offset polyline, and of the original curve for the clearance check.
const TRIM_SAMPLES: usize = 8192;

/// Smoothing width of a trimmed offset, as a fraction of |d|.
const TRIM_SMOOTHING: f64 = 1.0 / 3.0;

/// Enlargements of a trimmed offset before giving up.
const TRIM_ATTEMPTS: usize = 5;

/// The curve `curve` (of scene kind `kind`) moved by `distance` along the normal out of the
/// region it encloses; bends too tight for the distance are trimmed and rounded on the safe
/// side (see the module documentation).
pub fn offset(
    curve: &dyn Curve,
    kind: &'static str,
    distance: f64,
) -> Result<SmoothCurve, ShapeError> {
    match exact_offset(curve, kind, distance) {
        Err(cusp @ ShapeError::OffsetCusp { .. }) => {
            trimmed_offset(curve, kind, distance).ok_or(cusp)
        }
        result => result,
    }
}

/// The outward unit normal factor ν/T (∓i) of a curve.
fn outward_factor(curve: &dyn Curve) -> C64 {
    match orientation(curve) {
        Orientation::CounterClockwise => C64::new(0.0, -1.0),
        Orientation::Clockwise => C64::new(0.0, 1.0),
    }
}

/// The raw offset trimmed of its loops and rounded, enlarged until every point clears the
/// original curve by |distance|; `None` if that does not happen.
fn trimmed_offset(curve: &dyn Curve, kind: &'static str, distance: f64) -> Option<SmoothCurve> {
    let outward = outward_factor(curve);
    let counter_clockwise = outward.im < 0.0;
    let original = Polyline::new(&Samples::of_fn(TRIM_SAMPLES, |t| {
        (curve.point(t), curve.deriv(t))
    }));
    let required = distance.abs();
    let mut moved = distance;
    for _ in 0..TRIM_ATTEMPTS {
        let raw: Vec<C64> = (0..TRIM_SAMPLES)
            .map(|j| {
                let t = TAU * j as f64 / TRIM_SAMPLES as f64;
                let d = curve.deriv(t);
                curve.point(t) + outward * d / d.norm() * moved
            })
            .collect();
        let trimmed = super::loops::remove_loops(&raw, counter_clockwise)?;
        let smooth =
            SmoothCurve::smoothed_polyline(kind, &trimmed, TRIM_SMOOTHING * required).ok()?;
        // The clearance at dense samples, less half a step (between samples) and the original
        // polyline's own sag.
        let m = (8 * smooth.max_frequency()).max(TRIM_SAMPLES);
        let clearance = lipschitz_min(&smooth, m, |p| original.distance(p)) - original.max_sag();
        if clearance >= required {
            return Some(smooth);
        }
        moved += (required - clearance + 0.01 * required).copysign(distance);
    }
    None
}

/// γ + dν sampled and interpolated, or [`ShapeError::OffsetCusp`] where 1 + dκ is too small.
fn exact_offset(
    curve: &dyn Curve,
    kind: &'static str,
    distance: f64,
) -> Result<SmoothCurve, ShapeError> {
    super::error::check_finite(kind, "offset distance", distance)?;
    // ν = −iγ′/|γ′| for a counter-clockwise curve (the right of the direction of travel).
    let outward = outward_factor(curve);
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
        // Radius of curvature at the tips is b²/a = 0.5: the exact offset has cusps there.
        match exact_offset(&ellipse, "ellipse", -0.6) {
            Err(ShapeError::OffsetCusp {
                radius_of_curvature,
                ..
            }) => assert!((0.5 - 1e-9..0.6).contains(&radius_of_curvature)),
            other => panic!("{other:?}"),
        }
        // The trimmed offset clears the ellipse by 0.6 everywhere and stays inside it.
        let shrunk = offset(&ellipse, "ellipse", -0.6).unwrap();
        let original = Polyline::new(&Samples::of_fn(8192, |t| {
            (ellipse.point(t), ellipse.deriv(t))
        }));
        let mut nearest = f64::INFINITY;
        for j in 0..4000 {
            let p = shrunk.point(TAU * j as f64 / 4000.0);
            nearest = nearest.min(original.distance(p));
            assert!(original.winding(p) != 0, "{p} left the ellipse");
        }
        assert!((0.6..0.7).contains(&nearest), "nearest {nearest}");
    }
}
