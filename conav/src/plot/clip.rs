//! Geometry for drawing: clipping to the plot rectangle and simplification to pixel size.
//!
//! * Polylines are clipped segment by segment (Liang–Barsky), splitting where they leave.
//! * Polygons are clipped by Sutherland–Hodgman against the (convex) rectangle; the result
//!   may contain zero-width slivers along the rectangle edge, which fill nothing.
//! * Simplification is Ramer–Douglas–Peucker with a tolerance of a fraction of a pixel, so a
//!   10⁴-point trajectory costs only as many vertices as it has visible bends.

use super::Bounds;
use crate::C64;

/// Splits `pts` at non-finite points and clips each piece to `b`; pieces of fewer than two
/// points are dropped.
pub(crate) fn clip_polyline(pts: &[C64], b: &Bounds) -> Vec<Vec<C64>> {
    let mut pieces = Vec::new();
    let mut current: Vec<C64> = Vec::new();
    let mut flush = |current: &mut Vec<C64>| {
        if current.len() >= 2 {
            pieces.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        if !finite(p) || !finite(q) {
            flush(&mut current);
            continue;
        }
        match clip_segment(p, q, b) {
            Some((a, c)) => {
                if current.last() != Some(&a) {
                    flush(&mut current);
                    current.push(a);
                }
                current.push(c);
                // Leaving the rectangle ends the piece.
                if c != q {
                    flush(&mut current);
                }
            }
            None => flush(&mut current),
        }
    }
    flush(&mut current);
    pieces
}

fn finite(p: C64) -> bool {
    p.re.is_finite() && p.im.is_finite()
}

/// The part of segment pq inside `b` (Liang–Barsky), if any.
fn clip_segment(p: C64, q: C64, b: &Bounds) -> Option<(C64, C64)> {
    let d = q - p;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [
        (-d.re, p.re - b.x_min()),
        (d.re, b.x_max() - p.re),
        (-d.im, p.im - b.y_min()),
        (d.im, b.y_max() - p.im),
    ] {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let a = if t0 > 0.0 { p + d * t0 } else { p };
    let c = if t1 < 1.0 { p + d * t1 } else { q };
    Some((a, c))
}

/// The closed polygon `pts` clipped to `b` (Sutherland–Hodgman); empty if nothing is inside.
pub(crate) fn clip_polygon(pts: &[C64], b: &Bounds) -> Vec<C64> {
    // Signed distance of p inside each of the four edges.
    let planes: [fn(C64, &Bounds) -> f64; 4] = [
        |p, b| p.re - b.x_min(),
        |p, b| b.x_max() - p.re,
        |p, b| p.im - b.y_min(),
        |p, b| b.y_max() - p.im,
    ];
    let mut poly = pts.to_vec();
    for dist in planes {
        if poly.is_empty() {
            break;
        }
        let mut out = Vec::with_capacity(poly.len() + 4);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (dp, dq) = (dist(p, b), dist(q, b));
            if dp >= 0.0 {
                out.push(p);
            }
            if (dp >= 0.0) != (dq >= 0.0) {
                out.push(p + (q - p) * (dp / (dp - dq)));
            }
        }
        poly = out;
    }
    poly
}

/// Ramer–Douglas–Peucker: the sub-sequence of `pts` (keeping both ends) within `tol` of the
/// original line. Iterative, so 10⁵-point inputs cannot overflow the stack.
pub(crate) fn simplify(pts: &[C64], tol: f64) -> Vec<C64> {
    if pts.len() <= 2 {
        return pts.to_vec();
    }
    let mut keep = vec![false; pts.len()];
    keep[0] = true;
    keep[pts.len() - 1] = true;
    let mut stack = vec![(0usize, pts.len() - 1)];
    while let Some((a, c)) = stack.pop() {
        if c <= a + 1 {
            continue;
        }
        let (pa, pc) = (pts[a], pts[c]);
        let chord = pc - pa;
        let len = chord.norm();
        let (mut worst, mut at) = (-1.0f64, a);
        for (k, &p) in pts.iter().enumerate().take(c).skip(a + 1) {
            let d = if len > 0.0 {
                ((p - pa).im * chord.re - (p - pa).re * chord.im).abs() / len
            } else {
                (p - pa).norm()
            };
            if d > worst {
                worst = d;
                at = k;
            }
        }
        if worst > tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, c));
        }
    }
    pts.iter()
        .zip(keep)
        .filter_map(|(&p, k)| k.then_some(p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Bounds {
        Bounds::new(C64::new(0.0, 0.0), C64::new(1.0, 1.0)).unwrap()
    }

    #[test]
    fn a_line_through_the_box_is_cut_at_its_edges() {
        let pieces = clip_polyline(&[C64::new(-1.0, 0.5), C64::new(2.0, 0.5)], &unit());
        assert_eq!(pieces, vec![vec![C64::new(0.0, 0.5), C64::new(1.0, 0.5)]]);
    }

    #[test]
    fn leaving_and_reentering_gives_two_pieces_and_nan_breaks() {
        let pts = [
            C64::new(0.2, 0.5),
            C64::new(1.5, 0.5),
            C64::new(0.5, 0.2),
            C64::new(0.5, 0.3),
            C64::new(f64::NAN, 0.0),
            C64::new(0.1, 0.1),
            C64::new(0.2, 0.1),
        ];
        let pieces = clip_polyline(&pts, &unit());
        assert_eq!(pieces.len(), 3, "pieces {pieces:?}");
    }

    #[test]
    fn a_polygon_larger_than_the_box_becomes_the_box() {
        let big = [
            C64::new(-1.0, -1.0),
            C64::new(2.0, -1.0),
            C64::new(2.0, 2.0),
            C64::new(-1.0, 2.0),
        ];
        let clipped = clip_polygon(&big, &unit());
        let area: f64 = (0..clipped.len())
            .map(|k| {
                let (p, q) = (clipped[k], clipped[(k + 1) % clipped.len()]);
                p.re * q.im - q.re * p.im
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12, "area {area}");
    }

    #[test]
    fn simplify_keeps_corners_and_drops_collinear_points() {
        let mut pts: Vec<C64> = (0..=100).map(|k| C64::new(k as f64 / 100.0, 0.0)).collect();
        pts.extend((1..=100).map(|k| C64::new(1.0, k as f64 / 100.0)));
        let s = simplify(&pts, 1e-6);
        assert_eq!(
            s,
            vec![C64::new(0.0, 0.0), C64::new(1.0, 0.0), C64::new(1.0, 1.0)]
        );
    }
}
