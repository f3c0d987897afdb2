//! Nearest points on curves: from a point (Newton on t within the candidate segments of the
//! polyline), and between two curves (Newton on (s, t) from the closest pair of segments).
//!
//! Point to curve: the polyline gives the nearest chord; every other segment whose lower bound
//! `dist(z, chord) − sag` beats the best refined distance is refined too, so the result is the
//! global nearest point, not a local one. Newton minimises |γ(t) − z|² on the segment's
//! parameter interval: f(t) = Re(conj(γ − z)·γ′) = 0, f′ = |γ′|² + Re(conj(γ − z)·γ″).

use super::Curve;
use super::polyline::{Polyline, point_segment, segment_segment};
use crate::C64;
use std::f64::consts::TAU;

/// Newton iterations allowed per refinement; convergence is quadratic from a chord's
/// projection, so 3–5 are used in practice.
const MAX_NEWTON: usize = 30;

/// The nearest point γ(t) of a curve to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// The parameter of the nearest point.
    pub t: f64,
    /// γ(t).
    pub point: C64,
    /// |γ(t) − z|.
    pub distance: f64,
}

/// The nearest point of `curve` (sampled as `poly`) to `z`.
pub(crate) fn nearest<C: Curve + ?Sized>(curve: &C, poly: &Polyline, z: C64) -> Foot {
    let (j0, _, lambda0) = poly.nearby_segment(z);
    let mut best = refine(curve, poly, j0, lambda0, z);
    for chunk in &poly.chunks {
        if chunk.bbox.distance(z) - chunk.sag >= best.distance {
            continue;
        }
        for j in chunk.first..chunk.end {
            if j == j0 {
                continue;
            }
            let (a, b) = poly.segment(j);
            let (d, lambda) = point_segment(z, a, b);
            if d - poly.sag[j] < best.distance {
                let foot = refine(curve, poly, j, lambda, z);
                if foot.distance < best.distance {
                    best = foot;
                }
            }
        }
    }
    best
}

/// The nearest point of the arc of segment j to `z`, by Newton from the chord position λ,
/// kept within the segment's parameter interval; never worse than the segment's end points.
fn refine<C: Curve + ?Sized>(curve: &C, poly: &Polyline, j: usize, lambda: f64, z: C64) -> Foot {
    let (t0, t1) = (poly.t[j], poly.t[j + 1]);
    let mut t = t0 + lambda * (t1 - t0);
    for _ in 0..MAX_NEWTON {
        let g = curve.point(t) - z;
        let d1 = curve.deriv(t);
        let f = (g.conj() * d1).re;
        let fp = d1.norm_sqr() + (g.conj() * curve.deriv2(t)).re;
        if !(fp > 0.0) {
            // Not locally convex (z near a centre of curvature): the end points decide.
            break;
        }
        let next = (t - f / fp).clamp(t0, t1);
        let step = (next - t).abs();
        t = next;
        if step <= 4.0 * f64::EPSILON * t1.abs().max(1.0) {
            break;
        }
    }
    let point = curve.point(t);
    let inner = Foot {
        t,
        point,
        distance: (point - z).norm(),
    };
    let ends = [(t0, poly.p[j]), (t1, poly.p[j + 1])].map(|(t, point)| Foot {
        t,
        point,
        distance: (point - z).norm(),
    });
    [inner, ends[0], ends[1]]
        .into_iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .expect("three candidates")
}

/// The closest pair of points of two curves found from their polylines, if closer than
/// `threshold`: (distance, [s on the first, t on the second], [γ₁(s), γ₂(t)]).
///
/// The polyline search is pruned by chunk boxes (chunk pairs farther apart than the best
/// distance so far are skipped); the best pair of segments is then refined by Newton on
/// F(s, t) = |γ₁(s) − γ₂(t)|². Crossing curves give distance 0 at a crossing point.
pub(crate) fn closest_pair<A: Curve + ?Sized, B: Curve + ?Sized>(
    first: (&A, &Polyline),
    second: (&B, &Polyline),
    threshold: f64,
) -> Option<CurvePair> {
    let (pa, pb) = (first.1, second.1);
    if pa.bbox.distance_to_box(&pb.bbox) >= threshold {
        return None;
    }
    let mut best: Option<(f64, usize, f64, usize, f64)> = None;
    let mut bound = threshold;
    for ca in &pa.chunks {
        if ca.bbox.distance_to_box(&pb.bbox) >= bound {
            continue;
        }
        for cb in &pb.chunks {
            if ca.bbox.distance_to_box(&cb.bbox) >= bound {
                continue;
            }
            for i in ca.first..ca.end {
                let (a0, a1) = pa.segment(i);
                for j in cb.first..cb.end {
                    let (b0, b1) = pb.segment(j);
                    let (d, lambda, mu) = segment_segment(a0, a1, b0, b1);
                    if d < bound {
                        bound = d;
                        best = Some((d, i, lambda, j, mu));
                    }
                }
            }
            if bound == 0.0 {
                break;
            }
        }
        if bound == 0.0 {
            break;
        }
    }
    let (d, i, lambda, j, mu) = best?;
    let s = pa.t[i] + lambda * (pa.t[i + 1] - pa.t[i]);
    let t = pb.t[j] + mu * (pb.t[j + 1] - pb.t[j]);
    if d == 0.0 {
        // Crossing polylines: report the crossing, the curves cross nearby.
        let x = pa.p[i] + lambda * (pa.p[i + 1] - pa.p[i]);
        return Some(CurvePair {
            distance: 0.0,
            params: [s, t],
            points: [x, x],
        });
    }
    Some(refine_pair(first.0, second.0, s, t))
}

/// The result of [`closest_pair`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CurvePair {
    pub distance: f64,
    pub params: [f64; 2],
    pub points: [C64; 2],
}

/// Newton on F(s, t) = |γ₁(s) − γ₂(t)|² from (s, t); keeps the start if a step does not help.
fn refine_pair<A: Curve + ?Sized, B: Curve + ?Sized>(a: &A, b: &B, s: f64, t: f64) -> CurvePair {
    let pair = |s: f64, t: f64| {
        let points = [a.point(s), b.point(t)];
        CurvePair {
            distance: (points[0] - points[1]).norm(),
            params: [s.rem_euclid(TAU), t.rem_euclid(TAU)],
            points,
        }
    };
    let mut best = pair(s, t);
    for _ in 0..MAX_NEWTON {
        let [s, t] = best.params;
        let g = best.points[0] - best.points[1];
        let (a1, b1) = (a.deriv(s), b.deriv(t));
        // ½∇F and ½ Hessian of F.
        let gs = (g.conj() * a1).re;
        let gt = -(g.conj() * b1).re;
        let hss = a1.norm_sqr() + (g.conj() * a.deriv2(s)).re;
        let htt = b1.norm_sqr() - (g.conj() * b.deriv2(t)).re;
        let hst = -(a1.conj() * b1).re;
        let det = hss * htt - hst * hst;
        if !(det > 0.0 && hss > 0.0) {
            break;
        }
        let ds = -(htt * gs - hst * gt) / det;
        let dt = -(hss * gt - hst * gs) / det;
        let next = pair(s + ds, t + dt);
        if !(next.distance < best.distance) {
            break;
        }
        best = next;
        if ds.abs().max(dt.abs()) <= 1e-15 * TAU {
            break;
        }
    }
    best
}
