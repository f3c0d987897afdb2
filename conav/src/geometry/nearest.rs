//! Nearest points on curves: from a point (Newton on t within the candidate segments of the
//! polyline), and between two curves (Newton on (s, t) from the closest pair of segments).
//!
//! Point to curve: the polyline gives the nearest chord; every other segment whose lower bound
//! `dist(z, chord) − sag` beats the best refined distance is refined too, so the result is the
//! global nearest point, not a local one. Newton minimises |γ(t) − z|² on the segment's
//! parameter interval: f(t) = Re(conj(γ − z)·γ′) = 0, f′ = |γ′|² + Re(conj(γ − z)·γ″).

use super::polyline::{Polyline, abs, point_segment_sq, segment_segment_sq};
use super::{BoundingBox, Curve};
use crate::C64;
use std::f64::consts::TAU;

/// Newton iterations allowed per refinement; convergence is quadratic from a chord's
/// projection, so 3–5 are used in practice.
const MAX_NEWTON: usize = 30;

/// The nearest point γ(t) of a curve to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// The parameter of the nearest point, on the oriented boundary curve.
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
        // Skip when dist(z, box) − sag ≥ best, compared squared.
        if chunk.bbox.distance_sq(z) >= (best.distance + chunk.sag).powi(2) {
            continue;
        }
        for j in chunk.first..chunk.end {
            if j == j0 {
                continue;
            }
            let (a, b) = poly.segment(j);
            let (d2, lambda) = point_segment_sq(z, a, b);
            if d2 < (best.distance + poly.sag[j]).powi(2) {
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
        if fp.is_nan() || fp <= 0.0 {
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
        distance: abs(point - z),
    };
    let ends = [(t0, poly.p[j]), (t1, poly.p[j + 1])].map(|(t, point)| Foot {
        t,
        point,
        distance: abs(point - z),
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
    let mut bound2 = threshold * threshold;
    if pa.bbox.distance_to_box_sq(&pb.bbox) >= bound2 {
        return None;
    }
    // An upper bound from the chunks' first vertices (points of both curves) tightens the
    // pruning before any segment pair is examined.
    for ca in &pa.chunks {
        for cb in &pb.chunks {
            bound2 = bound2.min((pa.p[ca.first] - pb.p[cb.first]).norm_sqr());
        }
    }
    // Chunk pairs that may hold a closer pair, nearest boxes first.
    let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
    for (ia, ca) in pa.chunks.iter().enumerate() {
        if ca.bbox.distance_to_box_sq(&pb.bbox) > bound2 {
            continue;
        }
        for (ib, cb) in pb.chunks.iter().enumerate() {
            let d2 = ca.bbox.distance_to_box_sq(&cb.bbox);
            if d2 <= bound2 {
                candidates.push((d2, ia, ib));
            }
        }
    }
    candidates.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
    let mut best: Option<(f64, usize, f64, usize, f64)> = None;
    for (d2, ia, ib) in candidates {
        if d2 > bound2 || (best.is_some() && d2 >= bound2) {
            break;
        }
        let (ca, cb) = (&pa.chunks[ia], &pb.chunks[ib]);
        for i in ca.first..ca.end {
            let (a0, a1) = pa.segment(i);
            let segment_box = BoundingBox::point(a0).including(a1);
            if segment_box.distance_to_box_sq(&cb.bbox) > bound2 {
                continue;
            }
            for j in cb.first..cb.end {
                let (b0, b1) = pb.segment(j);
                let (d2, lambda, mu) = segment_segment_sq(a0, a1, b0, b1);
                if d2 <= bound2 && best.is_none_or(|b| d2 < b.0) {
                    bound2 = d2;
                    best = Some((d2, i, lambda, j, mu));
                }
            }
        }
        if bound2 == 0.0 {
            break;
        }
    }
    let (d2, i, lambda, j, mu) = best?;
    if d2 >= threshold * threshold {
        return None;
    }
    let s = pa.t[i] + lambda * (pa.t[i + 1] - pa.t[i]);
    let t = pb.t[j] + mu * (pb.t[j + 1] - pb.t[j]);
    if d2 == 0.0 {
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
            distance: abs(points[0] - points[1]),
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
        if next.distance.is_nan() || next.distance >= best.distance {
            break;
        }
        best = next;
        if ds.abs().max(dt.abs()) <= 1e-15 * TAU {
            break;
        }
    }
    best
}
