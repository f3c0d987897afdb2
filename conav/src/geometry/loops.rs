//! Removing loops from a closed polyline: what is left of a raw offset curve once its
//! swallowtails (at bends tighter than the offset) and pinches (parts of the curve meeting)
//! are cut away.
//!
//! Repeatedly: find two non-adjacent segments that cross (sweep and prune over the segments'
//! x-extents, O(n log n) per crossing found), split the polyline at the crossing point X into
//! two closed loops, and keep one. A swallowtail loop runs the other way round than the curve
//! (its signed area has the opposite sign), so the loop with the curve's orientation is kept;
//! when both have it (a pinch), the larger one. The result is simple.

use super::polyline::segments_intersection;
use super::ring::signed_area;
use crate::C64;

/// Most loops removed before giving up (a curve this tangled is not an offset of a boundary).
pub const MAX_LOOPS: usize = 10_000;

/// The first crossing of two non-adjacent segments of the closed polyline: (i, j, X) with
/// i < j, segments [p_i, p_{i+1}] and [p_j, p_{j+1}] (indices mod n).
fn first_crossing(p: &[C64]) -> Option<(usize, usize, C64)> {
    let n = p.len();
    let segment = |k: usize| (p[k], p[(k + 1) % n]);
    let mut order: Vec<usize> = (0..n).collect();
    let min_x = |k: usize| segment(k).0.re.min(segment(k).1.re);
    let max_x = |k: usize| segment(k).0.re.max(segment(k).1.re);
    order.sort_by(|&a, &b| min_x(a).total_cmp(&min_x(b)));
    let mut active: Vec<usize> = Vec::new();
    for &k in &order {
        let x = min_x(k);
        active.retain(|&a| max_x(a) >= x);
        let (a, b) = segment(k);
        for &other in &active {
            let adjacent = (k + 1) % n == other || (other + 1) % n == k;
            if adjacent {
                continue;
            }
            let (c, d) = segment(other);
            if let Some(x) = segments_intersection(a, b, c, d) {
                return Some((k.min(other), k.max(other), x));
            }
        }
        active.push(k);
    }
    None
}

/// The closed polyline `points` with every loop removed, keeping the part with the
/// orientation `counter_clockwise`. `None` if nothing with that orientation is left or the
/// curve is too tangled ([`MAX_LOOPS`]).
pub fn remove_loops(points: &[C64], counter_clockwise: bool) -> Option<Vec<C64>> {
    let sign = if counter_clockwise { 1.0 } else { -1.0 };
    let mut p = points.to_vec();
    for _ in 0..MAX_LOOPS {
        if p.len() < 3 {
            return None;
        }
        let Some((i, j, x)) = first_crossing(&p) else {
            return (sign * signed_area(&p) > 0.0).then_some(p);
        };
        // Loop A: X, p_{i+1}, …, p_j. Loop B: X, p_{j+1}, …, p_i (wrapping).
        let a: Vec<C64> = std::iter::once(x)
            .chain(p[i + 1..=j].iter().copied())
            .collect();
        let b: Vec<C64> = std::iter::once(x)
            .chain(p[j + 1..].iter().copied())
            .chain(p[..=i].iter().copied())
            .collect();
        let (area_a, area_b) = (sign * signed_area(&a), sign * signed_area(&b));
        p = match (area_a > 0.0, area_b > 0.0) {
            (true, false) => a,
            (false, true) => b,
            _ if area_a.abs() >= area_b.abs() => a,
            _ => b,
        };
        // The crossing point may repeat a neighbour; drop exact repeats.
        p.dedup();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_swallowtail_is_cut_off() {
        // A counter-clockwise square whose bottom edge makes a small clockwise loop.
        let p: Vec<C64> = [
            (0.0, 0.0),
            (0.6, 0.0),
            (0.6, -0.1),
            (0.5, -0.1),
            (0.5, 0.05),
            (1.0, 0.05),
            (1.0, 1.0),
            (0.0, 1.0),
        ]
        .iter()
        .map(|&(x, y)| C64::new(x, y))
        .collect();
        let cut = remove_loops(&p, true).expect("a simple curve remains");
        assert!(first_crossing(&cut).is_none());
        assert!(cut.iter().all(|z| z.im >= 0.0), "{cut:?}");
        assert!(cut.contains(&C64::new(0.5, 0.0)), "{cut:?}");
    }

    #[test]
    fn a_pinch_keeps_the_larger_part() {
        // Figure eight, both lobes counter-clockwise: a big one at x > 0, a small one at x < 0.
        let p: Vec<C64> = [
            (0.0, 0.0),
            (2.0, -1.0),
            (2.0, 1.0),
            (0.0, 0.0),
            (-0.5, 0.2),
            (-0.5, -0.2),
        ]
        .iter()
        .map(|&(x, y)| C64::new(x, y))
        .collect();
        // The touching vertex counts as a crossing of the segments around it.
        let cut = remove_loops(&p, true).expect("a simple curve remains");
        assert!(cut.iter().all(|z| z.re >= 0.0), "{cut:?}");
    }
}
