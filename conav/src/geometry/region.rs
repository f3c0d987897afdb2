//! [`Region`]: a workspace bounded by an outer curve with obstacles inside, validated once and
//! stored with the orientation the numerics need (outer boundary counter-clockwise, obstacles
//! clockwise: the workspace lies on the left of every boundary).
//!
//! Construction samples each boundary ([`Shape::sample_count`] points), checks it (see
//! the private `validate` module), detects its orientation from the signed area of the samples
//! (trapezoidal rule, spectrally accurate) and keeps the oriented polyline for point location
//! and distances.

use super::error::GeometryError;
use super::nearest::{Foot, closest_pair, nearest};
use super::orientation::{Direction, Oriented};
use super::polyline::{Polyline, Samples, cross};
use super::validate::{self, Checked, name_of};
use super::{BoundingBox, Curve, Shape};
use crate::C64;
use crate::transform::BoundaryRole;

/// A validated workspace: the outer boundary and the obstacles, oriented with the workspace on
/// the left. Boundaries are indexed outer first (index 0), then obstacle i at index i + 1.
#[derive(Clone, Debug)]
pub struct Region {
    curves: Vec<Oriented<Shape>>,
    polylines: Vec<Polyline>,
    diameter: f64,
}

/// The closest approach of a boundary to its nearest neighbour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gap {
    /// The boundary and its nearest neighbour.
    pub between: [BoundaryRole; 2],
    /// The distance between them.
    pub distance: f64,
    /// The nearest points, on `between[0]` and on `between[1]`.
    pub points: [C64; 2],
}

impl Region {
    /// Validates and orients a workspace: `outer` bounds it, `obstacles` (in scene order,
    /// `obstacles[i]` is [`BoundaryRole::Obstacle`]`(i)`) are holes in it. Shapes may come in
    /// either orientation.
    ///
    /// Errors, checked in this order and naming the boundary: absurd scales (coordinates beyond
    /// [`super::error::MAX_COORDINATE`], a workspace size outside [`super::error::MIN_EXTENT`] …
    /// [`super::error::MAX_EXTENT`] or too far from the origin), non-finite samples, a degenerate
    /// parametrisation (γ′ ≈ 0), a self-intersecting curve, an obstacle smaller than
    /// [`super::MIN_SIZE_RELATIVE`] × diameter, an obstacle crossing or outside the outer
    /// boundary, overlapping or nested obstacles, and boundaries closer than
    /// [`super::MIN_GAP_RELATIVE`] × diameter.
    pub fn new(outer: Shape, obstacles: Vec<Shape>) -> Result<Self, GeometryError> {
        let shapes: Vec<Shape> = std::iter::once(outer).chain(obstacles).collect();
        let roles: Vec<BoundaryRole> = (0..shapes.len()).map(role_of).collect();
        let names: Vec<_> = roles
            .iter()
            .zip(&shapes)
            .map(|(&r, s)| name_of(r, s))
            .collect();
        let samples: Vec<Samples> = shapes
            .iter()
            .map(|s| Samples::of_fn(s.sample_count(), |t| s.point_and_deriv(t)))
            .collect();
        for (name, samples) in names.iter().zip(&samples) {
            validate::check_scale(*name, samples)?;
            validate::check_regular(*name, samples)?;
        }
        let diameter = BoundingBox::of_points(&samples[0].p).diagonal();
        for (name, samples) in names.iter().zip(&samples) {
            validate::check_simple(*name, samples)?;
        }
        let mut curves = Vec::with_capacity(shapes.len());
        let mut polylines = Vec::with_capacity(shapes.len());
        for (index, (shape, samples)) in shapes.into_iter().zip(&samples).enumerate() {
            let counter_clockwise = signed_area(samples) > 0.0;
            let want_counter_clockwise = index == 0;
            if counter_clockwise == want_counter_clockwise {
                curves.push(Oriented::new(shape, Direction::Forward));
                polylines.push(Polyline::new(samples));
            } else {
                curves.push(Oriented::new(shape, Direction::Reversed));
                polylines.push(Polyline::new_reversed(samples));
            }
        }
        let checked: Vec<Checked<_>> = (0..curves.len())
            .map(|i| Checked {
                name: names[i],
                curve: &curves[i],
                poly: &polylines[i],
            })
            .collect();
        for obstacle in &checked[1..] {
            validate::check_size(obstacle.name, obstacle.poly, diameter)?;
        }
        for obstacle in &checked[1..] {
            validate::check_against_outer(&checked[0], obstacle, diameter)?;
        }
        for (i, first) in checked.iter().enumerate().skip(1) {
            for second in &checked[i + 1..] {
                validate::check_pair(first, second, diameter)?;
            }
        }
        Ok(Self {
            curves,
            polylines,
            diameter,
        })
    }

    /// The number of obstacles M.
    pub fn obstacle_count(&self) -> usize {
        self.curves.len() - 1
    }

    /// The outer boundary, counter-clockwise.
    pub fn outer(&self) -> &dyn Curve {
        &self.curves[0]
    }

    /// Obstacle `i` (0-based), clockwise. Panics if `i` ≥ [`Self::obstacle_count`].
    pub fn obstacle(&self, i: usize) -> &dyn Curve {
        self.boundary(BoundaryRole::Obstacle(i))
    }

    /// The boundary in `role`, oriented with the workspace on its left.
    pub fn boundary(&self, role: BoundaryRole) -> &dyn Curve {
        &self.curves[self.index(role)]
    }

    /// The boundary in `role` with its orientation, as the shape it was given as.
    pub fn oriented(&self, role: BoundaryRole) -> &Oriented<Shape> {
        &self.curves[self.index(role)]
    }

    /// The shape given for `role`, in its own parametrisation and orientation.
    pub fn shape(&self, role: BoundaryRole) -> &Shape {
        self.curves[self.index(role)].inner()
    }

    /// All boundaries, outer first then obstacles in order (see [`Self::roles`]).
    pub fn boundaries(&self) -> impl ExactSizeIterator<Item = &dyn Curve> + '_ {
        self.curves.iter().map(|c| c as &dyn Curve)
    }

    /// The roles of [`Self::boundaries`], in the same order.
    pub fn roles(&self) -> impl ExactSizeIterator<Item = BoundaryRole> + use<> {
        (0..self.curves.len()).map(role_of)
    }

    /// The diagonal of the outer boundary's bounding box: the length scale of all relative
    /// tolerances (at most √2 × the true diameter).
    pub fn diameter(&self) -> f64 {
        self.diameter
    }

    /// The bounding box of the outer boundary (of its sampled polyline, within ~1e-6·diameter).
    pub fn bounding_box(&self) -> BoundingBox {
        self.polylines[0].bbox
    }

    /// The bounding box of one boundary (of its sampled polyline).
    pub fn boundary_box(&self, role: BoundaryRole) -> BoundingBox {
        self.polylines[self.index(role)].bbox
    }

    /// The nearest point of the boundary in `role` to `z` (global, Newton-refined).
    pub fn nearest(&self, role: BoundaryRole, z: C64) -> Foot {
        let i = self.index(role);
        nearest(&self.curves[i], &self.polylines[i], z)
    }

    /// For each boundary (outer first), the closest approach to any other boundary (empty for
    /// a region without obstacles). Costs a few milliseconds for tens of obstacles; a conformal
    /// solver can use it to choose node counts (node spacing should stay below the gap).
    pub fn gaps(&self) -> Vec<Gap> {
        let n = self.curves.len();
        let mut gaps: Vec<Option<Gap>> = vec![None; n];
        let bound = |g: &Option<Gap>| g.map_or(f64::INFINITY, |g| g.distance);
        // Nearest boxes first, so that the bounds prune the far pairs.
        let mut pairs: Vec<(f64, usize, usize)> = (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .map(|(i, j)| {
                let d = self.polylines[i]
                    .bbox
                    .distance_to_box(&self.polylines[j].bbox);
                (d, i, j)
            })
            .collect();
        pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for (_, i, j) in pairs {
            let threshold = bound(&gaps[i]).max(bound(&gaps[j]));
            let (a, b) = (&self.curves[i], &self.curves[j]);
            let (pa, pb) = (&self.polylines[i], &self.polylines[j]);
            let slack = pa.max_sag() + pb.max_sag();
            let Some(pair) = closest_pair((a, pa), (b, pb), threshold + slack) else {
                continue;
            };
            let (ri, rj) = (role_of(i), role_of(j));
            if pair.distance < bound(&gaps[i]) {
                gaps[i] = Some(Gap {
                    between: [ri, rj],
                    distance: pair.distance,
                    points: pair.points,
                });
            }
            if pair.distance < bound(&gaps[j]) {
                gaps[j] = Some(Gap {
                    between: [rj, ri],
                    distance: pair.distance,
                    points: [pair.points[1], pair.points[0]],
                });
            }
        }
        // Every boundary has a neighbour once there is an obstacle.
        gaps.into_iter().flatten().collect()
    }

    /// The smallest of [`Self::gaps`]; `None` for a region without obstacles.
    pub fn min_gap(&self) -> Option<Gap> {
        self.gaps()
            .into_iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
    }

    pub(crate) fn index(&self, role: BoundaryRole) -> usize {
        match role {
            BoundaryRole::Outer => 0,
            BoundaryRole::Obstacle(i) => {
                assert!(
                    i < self.obstacle_count(),
                    "obstacle index {i} out of range: the region has {} obstacles",
                    self.obstacle_count()
                );
                i + 1
            }
        }
    }

    pub(crate) fn curve_at(&self, index: usize) -> &Oriented<Shape> {
        &self.curves[index]
    }

    pub(crate) fn polyline_at(&self, index: usize) -> &Polyline {
        &self.polylines[index]
    }

    pub(crate) fn boundary_count(&self) -> usize {
        self.curves.len()
    }
}

/// The role of boundary index `i` (0: outer).
pub(crate) fn role_of(i: usize) -> BoundaryRole {
    match i {
        0 => BoundaryRole::Outer,
        i => BoundaryRole::Obstacle(i - 1),
    }
}

/// The signed area of the sampled curve by the trapezoidal rule, ½ h Σ Im(conj(γ_j − γ_0) γ′_j).
fn signed_area(samples: &Samples) -> f64 {
    let n = samples.len();
    let origin = samples.p[0];
    let h = std::f64::consts::TAU / n as f64;
    0.5 * h
        * (0..n)
            .map(|j| cross(samples.p[j] - origin, samples.d[j]))
            .sum::<f64>()
}
