//! Trajectories as smooth polylines. The integrator takes few, long steps (tens per run), so
//! the samples alone draw a visibly polygonal path; every sample carries the velocity ẋ, so a
//! cubic Hermite interpolant between samples (third-order accurate, C¹) is the natural dense
//! output. Mapped trajectories are the dense points carried through T.

use crate::C64;
use crate::sim::Sample;
use crate::transform::Transformation;

/// Most pieces one integration step is split into.
const MAX_PIECES: usize = 64;

/// The path through `samples` with each step split into pieces no longer than about
/// `max_length` (cubic Hermite in time, using the sampled velocities).
pub fn densify(samples: &[Sample], max_length: f64) -> Vec<C64> {
    let mut out = Vec::with_capacity(samples.len() * 4);
    if let Some(first) = samples.first() {
        out.push(first.x);
    }
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let h = b.t - a.t;
        let pieces = ((b.x - a.x).norm() / max_length).ceil();
        let pieces = if pieces.is_finite() {
            (pieces as usize).clamp(1, MAX_PIECES)
        } else {
            1
        };
        for j in 1..pieces {
            let s = j as f64 / pieces as f64;
            let (s2, s3) = (s * s, s * s * s);
            let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
            let h10 = s3 - 2.0 * s2 + s;
            let h01 = -2.0 * s3 + 3.0 * s2;
            let h11 = s3 - s2;
            out.push(h00 * a.x + h10 * h * a.v + h01 * b.x + h11 * h * b.v);
        }
        out.push(b.x);
    }
    out
}

/// T(z) for each point; a point T cannot evaluate (outside the workspace) becomes NaN, which
/// breaks the polyline there instead of drawing a wrong segment.
pub fn mapped_trajectory<T: Transformation + ?Sized>(map: &T, points: &[C64]) -> Vec<C64> {
    points
        .iter()
        .map(|&z| {
            map.eval(z)
                .map_or(C64::new(f64::NAN, f64::NAN), |value| value.w)
        })
        .collect()
}
