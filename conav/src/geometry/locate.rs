//! Point location and distances in a [`Region`].
//!
//! Which side of a boundary a point lies on: far from the boundary (more than
//! [`NEAR_SEGMENTS`] polyline segments away) by the winding number of the polyline, which
//! cannot differ from the curve's there; near it, by the exact nearest point (Newton-refined,
//! see the private `nearest` module) and the side of the tangent: the workspace is on the left,
//! Im(conj(γ′(t))·(z − γ(t))) > 0. This is correct down to [`ON_BOUNDARY_TOL`] × diameter.

use super::nearest::nearest;
use super::polyline::cross;
use super::region::role_of;
use super::{Curve, Region};
use crate::C64;
use crate::transform::{BoundaryRole, Location};

/// Points within this fraction of the region's diameter of a boundary are on it.
///
/// Why: 1e-12 leaves four digits above the ~1e-16 accuracy of the nearest-point computation
/// and is far below any physically meaningful clearance.
pub const ON_BOUNDARY_TOL: f64 = 1e-12;

/// Within this many (longest) polyline segments of a boundary, the side is decided from the
/// exact nearest point rather than the polyline's winding number.
pub const NEAR_SEGMENTS: f64 = 4.0;

/// The side of one boundary a point is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    /// The workspace side.
    Left,
    On,
    Right,
}

impl Region {
    /// Where `z` lies: [`Location::Inside`] the open workspace, [`Location::OnBoundary`] within
    /// [`ON_BOUNDARY_TOL`] × [`Region::diameter`] of a boundary, or [`Location::Outside`]
    /// (beyond the outer boundary, or inside `obstacles[i]`).
    ///
    /// Non-finite points are reported as `Outside(BoundaryRole::Outer)`.
    pub fn locate(&self, z: C64) -> Location {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Location::Outside(BoundaryRole::Outer);
        }
        for index in 0..self.boundary_count() {
            let role = role_of(index);
            match self.side(index, z) {
                Side::Left => {}
                Side::On => return Location::OnBoundary(role),
                Side::Right => return Location::Outside(role),
            }
        }
        Location::Inside
    }

    /// The (unsigned) distance from `z` to each boundary, outer first then the obstacles in
    /// order, written into `out` (cleared first). For points of the workspace these are the
    /// clearances; for other points use [`Region::locate`] to tell the side.
    pub fn clearances(&self, z: C64, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.boundary_count()).map(|i| self.distance_at(i, z)));
    }

    /// The (unsigned) distance from `z` to the boundary in `role`.
    pub fn distance(&self, role: BoundaryRole, z: C64) -> f64 {
        self.distance_at(self.index(role), z)
    }

    fn distance_at(&self, index: usize, z: C64) -> f64 {
        nearest(self.curve_at(index), self.polyline_at(index), z).distance
    }

    fn side(&self, index: usize, z: C64) -> Side {
        let poly = self.polyline_at(index);
        let near = NEAR_SEGMENTS * poly.max_segment;
        // The side away from the enclosed region: outside the outer curve is not the workspace,
        // outside an obstacle is.
        let away = if index == 0 { Side::Right } else { Side::Left };
        if poly.bbox.distance(z) > near {
            return away;
        }
        if poly.distance(z) > near {
            return if poly.winding(z) == 0 {
                away
            } else if index == 0 {
                Side::Left
            } else {
                Side::Right
            };
        }
        let curve = self.curve_at(index);
        let foot = nearest(curve, poly, z);
        if foot.distance <= ON_BOUNDARY_TOL * self.diameter() {
            Side::On
        } else if cross(curve.deriv(foot.t), z - foot.point) > 0.0 {
            Side::Left
        } else {
            Side::Right
        }
    }
}
