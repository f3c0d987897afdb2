//! Rings — closed polylines (first point not repeated): signed area, point containment,
//! orientation; used for traced contours, trimmed offsets and polygon checks.
//!
//! The area is the shoelace sum ½ Σ (x_k y_{k+1} − x_{k+1} y_k) about the first point (so it
//! does not cancel for rings far from the origin), positive for a counter-clockwise ring. Containment is the even–odd crossing rule along a horizontal
//! ray, with the half-open convention (an edge counts if one end is strictly above the point
//! and the other is not) so vertices on the ray are counted once.

use crate::C64;

/// The signed area: positive when `points` run counter-clockwise (0 for fewer than 3 points).
pub fn signed_area(points: &[C64]) -> f64 {
    let Some(&origin) = points.first() else {
        return 0.0;
    };
    (1..points.len().saturating_sub(1))
        .map(|k| {
            let (a, b) = (points[k] - origin, points[k + 1] - origin);
            a.re * b.im - b.re * a.im
        })
        .sum::<f64>()
        / 2.0
}

/// Whether `p` lies inside the polygon (even–odd rule; points on an edge may go either way).
pub fn contains(points: &[C64], p: C64) -> bool {
    let n = points.len();
    let mut inside = false;
    for k in 0..n {
        let (a, b) = (points[k], points[(k + 1) % n]);
        if (a.im > p.im) != (b.im > p.im) {
            let x = a.re + (p.im - a.im) / (b.im - a.im) * (b.re - a.re);
            if x > p.re {
                inside = !inside;
            }
        }
    }
    inside
}

/// Reverses `points` in place if their orientation is not the wanted one
/// (`counter_clockwise = true` for positive area).
pub fn orient(points: &mut [C64], counter_clockwise: bool) {
    if (signed_area(points) > 0.0) != counter_clockwise {
        points.reverse();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square() {
        let mut sq = vec![
            C64::new(0.0, 0.0),
            C64::new(0.0, 1.0),
            C64::new(1.0, 1.0),
            C64::new(1.0, 0.0),
        ];
        assert_eq!(signed_area(&sq), -1.0);
        orient(&mut sq, true);
        assert_eq!(signed_area(&sq), 1.0);
        assert!(contains(&sq, C64::new(0.5, 0.5)));
        assert!(!contains(&sq, C64::new(1.5, 0.5)));
        // A ray through a vertex counts one crossing.
        assert!(contains(&sq, C64::new(0.5, 0.0 + 1e-9)));
    }
}
