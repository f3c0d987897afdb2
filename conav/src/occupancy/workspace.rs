//! A grid map's free space as smooth workspace boundaries that keep a robot's clearance: the
//! free-space polygons ([`mod@super::free_space`]) rounded by Gaussian smoothing into entire curves
//! the conformal engine resolves to machine precision, and checked against the grid.
//!
//! Algorithm:
//!
//! 1. Trace the free space at level L = r + res/2 (r: the required clearance, the robot
//!    radius).
//! 2. Smooth the outer polygon and every hole with width σ (default [`DEFAULT_SMOOTHING_CELLS`]
//!    cells): [`SmoothCurve::smoothed_polyline`].
//! 3. Measure the clearance actually kept: the exact distance from the smoothed curves to the
//!    blocked cells, at samples no further apart than res/4 (and 8 per wave of the curve's top
//!    frequency), less half the largest step between samples.
//! 4. If it is below r, raise L by the shortfall plus res/10 and repeat (at most
//!    [`MAX_ATTEMPTS`] times).
//!
//! Why this converges: smoothing moves corners of the free space *into* it (away from the
//! walls: the corners of a level set of the distance to the walls are convex corners of the
//! free space) and cuts arcs around convex wall corners by about σ²/(2L); raising L by the
//! shortfall moves every curve away from the walls by about as much. Obstacles whose grown
//! shapes touch are merged automatically: the level set traces their union.

use super::free_space::{FreeSpace, FreeSpaceParams, free_space};
use super::{OccupancyError, OccupancyGrid};
use crate::C64;
use crate::geometry::sampling::{length, lipschitz_min};
use crate::geometry::{GeometryError, Region, Shape, SmoothCurve};

/// Default smoothing width, in cells: wide enough to round the level set's cell-scale kinks,
/// narrow enough to keep passages (every σ costs about 3.4·perimeter/σ boundary nodes).
pub const DEFAULT_SMOOTHING_CELLS: f64 = 4.0;

/// Level raises before giving up.
pub const MAX_ATTEMPTS: usize = 6;

/// Options of [`grid_workspace`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GridParams {
    /// The smoothing width σ in world units; `None`: [`DEFAULT_SMOOTHING_CELLS`] cells.
    pub smoothing: Option<f64>,
    pub free_space: FreeSpaceParams,
}

/// The smooth boundaries of a grid map's free space and what it took to make them.
#[derive(Clone, Debug)]
pub struct GridWorkspace {
    /// The outer boundary (counter-clockwise).
    pub outer: SmoothCurve,
    /// The obstacles (clockwise), as traced.
    pub holes: Vec<SmoothCurve>,
    /// The smoothing width σ used.
    pub smoothing: f64,
    /// The clearance kept: a lower bound on the distance from every boundary point to the
    /// blocked cells of [`FreeSpace::field`]'s grid (after speck removal), ≥ the required one.
    pub clearance: f64,
    /// The level of the last trace (the free space it came from).
    pub free_space: FreeSpace,
    /// Traces made.
    pub attempts: usize,
}

impl GridWorkspace {
    /// The validated region bounded by these curves, each named `kind` in messages.
    pub fn region(&self, kind: &'static str) -> Result<Region, GeometryError> {
        let shape = |c: &SmoothCurve| Shape::from(c.clone().with_kind(kind));
        Region::new(shape(&self.outer), self.holes.iter().map(shape).collect())
    }
}

/// The free space of `grid` around `seeds` for a robot of radius `robot_radius` (0 for a
/// point robot, which must still keep a positive distance) as smooth boundaries.
pub fn grid_workspace(
    grid: &OccupancyGrid,
    robot_radius: f64,
    seeds: &[(String, C64)],
    params: &GridParams,
) -> Result<GridWorkspace, OccupancyError> {
    if !(robot_radius >= 0.0 && robot_radius.is_finite()) {
        return Err(OccupancyError::InvalidClearance {
            clearance: robot_radius,
        });
    }
    let res = grid.resolution();
    let smoothing = params.smoothing.unwrap_or(DEFAULT_SMOOTHING_CELLS * res);
    if !(smoothing > 0.0 && smoothing.is_finite()) {
        return Err(OccupancyError::InvalidParameter {
            name: "smoothing",
            value: smoothing,
            expected: "must be positive and finite",
        });
    }
    let mut level = robot_radius + 0.5 * res;
    let mut kept = f64::NEG_INFINITY;
    for attempt in 1..=MAX_ATTEMPTS {
        let space = free_space(grid, level, seeds, &params.free_space)
            .map_err(|e| for_radius(e, robot_radius, level, attempt))?;
        let smooth = |points: &[C64]| {
            SmoothCurve::smoothed_polyline("occupancy contour", points, smoothing).map_err(
                |error| OccupancyError::Smoothing {
                    message: error.to_string(),
                },
            )
        };
        let outer = smooth(&space.outer)?;
        let holes = space
            .holes
            .iter()
            .map(|h| smooth(h))
            .collect::<Result<Vec<_>, _>>()?;
        kept = std::iter::once(&outer)
            .chain(&holes)
            .map(|c| kept_clearance(c, &space, res))
            .fold(f64::INFINITY, f64::min);
        if kept >= robot_radius && kept > 0.0 {
            return Ok(GridWorkspace {
                outer,
                holes,
                smoothing,
                clearance: kept,
                free_space: space,
                attempts: attempt,
            });
        }
        level += (robot_radius - kept).max(0.0) + 0.1 * res;
    }
    Err(OccupancyError::ClearanceNotReached {
        attempts: MAX_ATTEMPTS,
        kept,
        required: robot_radius,
        smoothing,
    })
}

/// A seed's or passage's error at trace level `level` restated for the robot radius the user
/// asked for, so that the internal level is explained where it is quoted.
fn for_radius(
    error: OccupancyError,
    robot_radius: f64,
    level: f64,
    attempts: usize,
) -> OccupancyError {
    match error {
        OccupancyError::SeedTooClose { .. }
        | OccupancyError::SeedUnresolved { .. }
        | OccupancyError::NotConnected { .. } => OccupancyError::ForRadius {
            robot_radius,
            level,
            attempts,
            source: Box::new(error),
        },
        other => other,
    }
}

/// A lower bound on the distance from `curve` to the blocked cells (step 3 of the module doc).
fn kept_clearance(curve: &SmoothCurve, space: &FreeSpace, res: f64) -> f64 {
    let m = ((4.0 * length(curve, 256) / res).ceil() as usize).max(8 * curve.max_frequency());
    lipschitz_min(curve, m, |p| space.field.distance_to_blocked(p))
}
