//! Rounded polygons: a simple polygon whose corners are rounded by Gaussian smoothing of its
//! arc-length parametrisation ([`SmoothCurve::smoothed_polyline`]), giving an entire curve
//! that the integral equation resolves with spectral accuracy.
//!
//! A rounding of width σ gives a right-angle corner the radius of curvature √π/2·σ at its apex
//! (MATH: κ = |Δu| φ(0)/(σ |γ′|²) with |γ′| = cos 45°, φ(0) = 1/√(2π)), so a requested
//! `corner_radius` r becomes σ = 2r/√π. Sharper corners get a smaller radius, blunter ones a
//! larger. Straight parts farther than ~4σ from a corner are reproduced to rounding, and no
//! point moves by more than σ√(2/π) ≈ 0.9r; convex corners are cut inwards, reflex ones filled.

use super::error::{ShapeError, check_point, check_positive};
use super::polyline::cross;
use super::ring::signed_area;
use super::smooth::SmoothCurve;
use crate::C64;

/// The smoothing width σ for a corner radius r: σ = 2r/√π.
pub fn sigma_for_corner_radius(corner_radius: f64) -> f64 {
    2.0 * corner_radius / std::f64::consts::PI.sqrt()
}

/// The polygon through `vertices` (either orientation, not closed explicitly) with corners
/// rounded to radius about `corner_radius` (at most half the shortest edge).
pub fn rounded_polygon(vertices: &[C64], corner_radius: f64) -> Result<SmoothCurve, ShapeError> {
    const SHAPE: &str = "polygon";
    check_positive(SHAPE, "corner_radius", corner_radius)?;
    for (i, &v) in vertices.iter().enumerate() {
        check_point(SHAPE, &format!("vertices[{i}]"), v)?;
    }
    let m = vertices.len();
    if m < 3 {
        return Err(ShapeError::TooFewVertices {
            shape: SHAPE,
            count: m,
        });
    }
    let scale = vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for i in 0..m {
        let previous = (i + m - 1) % m;
        if (vertices[i] - vertices[previous]).norm() <= 1e-14 * scale {
            return Err(ShapeError::RepeatedVertex {
                index: i,
                previous,
                point: vertices[i],
            });
        }
    }
    let area = signed_area(vertices);
    let perimeter: f64 = (0..m)
        .map(|i| (vertices[(i + 1) % m] - vertices[i]).norm())
        .sum();
    check_simple(vertices)?;
    if area.abs() <= 1e-12 * perimeter * perimeter {
        return Err(ShapeError::ZeroArea { shape: SHAPE });
    }
    let (from, shortest) = (0..m)
        .map(|i| (i, (vertices[(i + 1) % m] - vertices[i]).norm()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least 3 edges");
    if corner_radius > 0.5 * shortest {
        return Err(ShapeError::CornerRadiusTooLarge {
            shape: SHAPE,
            corner_radius,
            edge_length: shortest,
            from,
        });
    }
    SmoothCurve::smoothed_polyline(SHAPE, vertices, sigma_for_corner_radius(corner_radius))
}

/// Every pair of non-adjacent edges must be disjoint (O(m²): polygons in scene files are small).
fn check_simple(vertices: &[C64]) -> Result<(), ShapeError> {
    let m = vertices.len();
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % m]);
    for i in 0..m {
        for j in i + 1..m {
            let adjacent = j == i + 1 || (i == 0 && j == m - 1);
            let (a, b) = edge(i);
            let (c, d) = edge(j);
            let hit = if adjacent {
                // Adjacent edges share one vertex; they overlap only if they fold back.
                let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                let (u, v) = (p - shared, q - shared);
                (cross(u, v) == 0.0 && (u.conj() * v).re > 0.0).then_some(shared)
            } else {
                segments_meet(a, b, c, d)
            };
            if let Some(point) = hit {
                return Err(ShapeError::PolygonSelfIntersection {
                    from: i,
                    to: (i + 1) % m,
                    other_from: j,
                    other_to: (j + 1) % m,
                    point,
                });
            }
        }
    }
    Ok(())
}

/// A point common to the closed segments [a, b] and [c, d], if any.
fn segments_meet(a: C64, b: C64, c: C64, d: C64) -> Option<C64> {
    let (r, s) = (b - a, d - c);
    let denom = cross(r, s);
    let on_segment = |p: C64, q0: C64, q1: C64| {
        cross(q1 - q0, p - q0) == 0.0 && ((p - q0).conj() * (p - q1)).re <= 0.0
    };
    if denom == 0.0 {
        // Parallel: they meet only if collinear and overlapping.
        return [c, d]
            .into_iter()
            .find(|&p| on_segment(p, a, b))
            .or_else(|| [a, b].into_iter().find(|&p| on_segment(p, c, d)));
    }
    let t = cross(c - a, s) / denom;
    let u = cross(c - a, r) / denom;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| a + r * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Curve;

    fn pts(v: &[[f64; 2]]) -> Vec<C64> {
        v.iter().map(|&[x, y]| C64::new(x, y)).collect()
    }

    #[test]
    fn bow_tie_is_refused() {
        let error = rounded_polygon(&pts(&[[0., 0.], [1., 1.], [1., 0.], [0., 1.]]), 0.05);
        assert!(matches!(
            error,
            Err(ShapeError::PolygonSelfIntersection {
                from: 0,
                other_from: 2,
                ..
            })
        ));
    }

    #[test]
    fn degenerate_polygons_are_refused() {
        // Collinear vertices fold back onto themselves.
        let line = pts(&[[0., 0.], [1., 0.], [2., 0.]]);
        assert!(matches!(
            rounded_polygon(&line, 0.1),
            Err(ShapeError::PolygonSelfIntersection { .. })
        ));
        let repeated = pts(&[[0., 0.], [1., 0.], [1., 0.], [0., 1.]]);
        assert!(matches!(
            rounded_polygon(&repeated, 0.1),
            Err(ShapeError::RepeatedVertex {
                index: 2,
                previous: 1,
                ..
            })
        ));
        let square = pts(&[[0., 0.], [1., 0.], [1., 1.], [0., 1.]]);
        assert!(matches!(
            rounded_polygon(&square, 0.6),
            Err(ShapeError::CornerRadiusTooLarge { .. })
        ));
        assert!(matches!(
            rounded_polygon(&square, 0.0),
            Err(ShapeError::NotPositive { .. })
        ));
    }

    #[test]
    fn corner_radius_is_the_apex_radius_of_a_right_angle() {
        let square = pts(&[[0., 0.], [2., 0.], [2., 1.], [0., 1.]]);
        let r = 0.1;
        let curve = rounded_polygon(&square, r).unwrap();
        // The corner (2, 0) sits at arc length 2 of perimeter 6.
        let t = std::f64::consts::TAU * 2.0 / 6.0;
        let (d, d2) = (curve.deriv(t), curve.deriv2(t));
        let radius = d.norm().powi(3) / (d.conj() * d2).im.abs();
        assert!((radius - r).abs() < 1e-9 * r, "radius {radius}");
    }
}
