//! Validation of a workspace's boundaries before any numerics: finite, regular, simple curves;
//! obstacles strictly inside the outer boundary, disjoint, not nested, and apart.
//!
//! Everything works on the sampled polylines (≥ 2048 points per curve): self-intersection by
//! sweep-and-prune over the segments' x-extents (adjacent segments share a vertex and do not
//! count); crossings and gaps between two curves by [`closest_pair`], which prunes chunk pairs
//! by their bounding boxes and so only looks at places closer than the minimum gap.

use super::error::{
    BoundaryName, DEGENERATE_SPEED_RELATIVE, GeometryError, MAX_COORDINATE, MAX_EXTENT,
    MAX_OFFSET_RELATIVE, MIN_EXTENT, MIN_GAP_RELATIVE, MIN_SIZE_RELATIVE,
};
use super::nearest::closest_pair;
use super::polyline::{Polyline, Samples, segments_intersection};
use super::{Curve, Shape};
use crate::C64;

/// Checks that a boundary's finite sample points lie within [`MAX_COORDINATE`] of the origin
/// and, for the outer boundary, that its size lies in [`MIN_EXTENT`, `MAX_EXTENT`] and that it is
/// not so far from the origin that rounding swamps its size ([`MAX_OFFSET_RELATIVE`]).
pub(crate) fn check_scale(name: BoundaryName, samples: &Samples) -> Result<(), GeometryError> {
    let finite: Vec<C64> = samples
        .p
        .iter()
        .copied()
        .filter(|p| p.re.is_finite() && p.im.is_finite())
        .collect();
    let Some(&far) = finite.iter().max_by(|a, b| {
        a.re.abs()
            .max(a.im.abs())
            .total_cmp(&b.re.abs().max(b.im.abs()))
    }) else {
        return Ok(());
    };
    let offset = far.re.abs().max(far.im.abs());
    if offset > MAX_COORDINATE {
        return Err(GeometryError::AbsurdScale {
            boundary: name,
            detail: format!(
                "its point ({:.3e}, {:.3e}) is more than {MAX_COORDINATE:e} from the origin",
                far.re, far.im
            ),
        });
    }
    if name.role != crate::transform::BoundaryRole::Outer {
        return Ok(());
    }
    let extent = super::BoundingBox::of_points(&finite).diagonal();
    if !(MIN_EXTENT..=MAX_EXTENT).contains(&extent) {
        return Err(GeometryError::AbsurdScale {
            boundary: name,
            detail: format!(
                "the workspace is {extent:.3e} across, outside the accepted {MIN_EXTENT:e} … \
                 {MAX_EXTENT:e}"
            ),
        });
    }
    if offset > MAX_OFFSET_RELATIVE * extent {
        return Err(GeometryError::AbsurdScale {
            boundary: name,
            detail: format!(
                "the workspace is {extent:.3e} across but lies {offset:.3e} from the origin; \
                 move it closer to the origin (coordinates this large lose the precision of its \
                 size)"
            ),
        });
    }
    Ok(())
}

/// Checks that the samples are finite and the parametrisation regular (|γ′| not ≈ 0).
pub(crate) fn check_regular(name: BoundaryName, samples: &Samples) -> Result<(), GeometryError> {
    let n = samples.len();
    for j in 0..n {
        let (p, d) = (samples.p[j], samples.d[j]);
        let finite = [p.re, p.im, d.re, d.im, samples.sag[j]]
            .iter()
            .all(|v| v.is_finite());
        if !finite {
            let point = if p.re.is_finite() && p.im.is_finite() {
                d
            } else {
                p
            };
            return Err(GeometryError::NotFinite {
                boundary: name,
                t: samples.t[j],
                point,
            });
        }
    }
    let speed = |j: usize| samples.d[j].norm_sqr().sqrt();
    let mean_speed = (0..n).map(speed).sum::<f64>() / n as f64;
    for j in 0..n {
        let speed = speed(j);
        if speed <= DEGENERATE_SPEED_RELATIVE * mean_speed {
            return Err(GeometryError::DegenerateDerivative {
                boundary: name,
                t: samples.t[j],
                point: samples.p[j],
                speed,
                mean_speed,
            });
        }
    }
    Ok(())
}

/// Checks that an obstacle is not absurdly small against the region.
pub(crate) fn check_size(
    name: BoundaryName,
    poly: &Polyline,
    region_diameter: f64,
) -> Result<(), GeometryError> {
    let size = poly.bbox.diagonal();
    if size < MIN_SIZE_RELATIVE * region_diameter {
        return Err(GeometryError::TooSmall {
            boundary: name,
            size,
            region_diameter,
        });
    }
    Ok(())
}

/// Checks that the closed polyline through `samples` does not intersect itself.
pub(crate) fn check_simple(name: BoundaryName, samples: &Samples) -> Result<(), GeometryError> {
    let n = samples.len();
    let p = &samples.p;
    let extent = |j: usize| {
        let (a, b) = (p[j], p[j + 1]);
        (
            a.re.min(b.re),
            a.re.max(b.re),
            a.im.min(b.im),
            a.im.max(b.im),
        )
    };
    let extents: Vec<_> = (0..n).map(extent).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_unstable_by(|&i, &k| extents[i].0.total_cmp(&extents[k].0));
    let adjacent = |i: usize, k: usize| {
        let (lo, hi) = (i.min(k), i.max(k));
        hi - lo == 1 || (lo == 0 && hi == n - 1)
    };
    for (rank, &i) in order.iter().enumerate() {
        let (_, max_x, min_y, max_y) = extents[i];
        for &k in &order[rank + 1..] {
            let (min_xk, _, min_yk, max_yk) = extents[k];
            if min_xk > max_x {
                break;
            }
            if min_yk > max_y || max_yk < min_y || adjacent(i, k) {
                continue;
            }
            if let Some(point) = segments_intersection(p[i], p[i + 1], p[k], p[k + 1]) {
                let (lo, hi) = (i.min(k), i.max(k));
                return Err(GeometryError::SelfIntersection {
                    boundary: name,
                    point,
                    t1: samples.t[lo],
                    t2: samples.t[hi],
                });
            }
        }
    }
    Ok(())
}

/// One validated boundary: its name, oriented curve and oriented polyline.
pub(crate) struct Checked<'a, C: Curve> {
    pub name: BoundaryName,
    pub curve: &'a C,
    pub poly: &'a Polyline,
}

/// Checks obstacle `obstacle` against the outer boundary: no crossing, inside, apart.
pub(crate) fn check_against_outer<C: Curve>(
    outer: &Checked<C>,
    obstacle: &Checked<C>,
    diameter: f64,
) -> Result<(), GeometryError> {
    let min_gap = MIN_GAP_RELATIVE * diameter;
    let search = min_gap + obstacle.poly.max_sag() + outer.poly.max_sag();
    let pair = closest_pair(
        (obstacle.curve, obstacle.poly),
        (outer.curve, outer.poly),
        search,
    );
    if let Some(pair) = pair.filter(|p| p.distance == 0.0) {
        return Err(GeometryError::CrossesOuter {
            obstacle: obstacle.name,
            point: pair.points[0],
        });
    }
    let probe = obstacle.poly.p[0];
    if outer.poly.winding(probe) != 1 {
        return Err(GeometryError::OutsideOuter {
            obstacle: obstacle.name,
            outer: outer.name,
            point: probe,
        });
    }
    if let Some(pair) = pair.filter(|p| p.distance < min_gap) {
        return Err(too_close(
            obstacle.name,
            outer.name,
            pair.distance,
            min_gap,
            pair.points,
        ));
    }
    Ok(())
}

/// Checks two obstacles against each other: no crossing, not nested, apart.
pub(crate) fn check_pair<C: Curve>(
    first: &Checked<C>,
    second: &Checked<C>,
    diameter: f64,
) -> Result<(), GeometryError> {
    let min_gap = MIN_GAP_RELATIVE * diameter;
    let search = min_gap + first.poly.max_sag() + second.poly.max_sag();
    let pair = closest_pair(
        (first.curve, first.poly),
        (second.curve, second.poly),
        search,
    );
    if let Some(pair) = pair.filter(|p| p.distance == 0.0) {
        return Err(GeometryError::ObstaclesOverlap {
            first: first.name,
            second: second.name,
            point: pair.points[0],
        });
    }
    for (inner, outer) in [(first, second), (second, first)] {
        let probe = inner.poly.p[0];
        if outer.poly.bbox.contains_box(&inner.poly.bbox) && outer.poly.winding(probe) != 0 {
            return Err(GeometryError::NestedObstacles {
                inner: inner.name,
                outer: outer.name,
                point: probe,
            });
        }
    }
    if let Some(pair) = pair.filter(|p| p.distance < min_gap) {
        return Err(too_close(
            first.name,
            second.name,
            pair.distance,
            min_gap,
            pair.points,
        ));
    }
    Ok(())
}

fn too_close(
    first: BoundaryName,
    second: BoundaryName,
    gap: f64,
    min_gap: f64,
    points: [C64; 2],
) -> GeometryError {
    GeometryError::TooClose {
        first,
        second,
        gap,
        min_gap,
        points,
    }
}

/// The shape's name in a given role.
pub(crate) fn name_of(role: crate::transform::BoundaryRole, shape: &Shape) -> BoundaryName {
    BoundaryName {
        role,
        kind: shape.kind(),
    }
}
