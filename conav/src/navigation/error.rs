//! Errors of navigation-function construction.

use crate::C64;
use crate::transform::{BoundaryRole, EvalError, Location};

/// Why a navigation function could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NavigationError {
    /// The Koditschek–Rimon exponent is outside `1..=MAX_EXPONENT`.
    #[error(
        "navigation exponent k = {k} is out of range: use a whole number from 1 to {max} (default 6)",
        max = super::MAX_EXPONENT
    )]
    InvalidExponent { k: u32 },
    /// An obstacle disk of the sphere world is not a proper disk inside the unit disk.
    #[error(
        "sphere world obstacles[{obstacle}] (centre ({x}, {y}), radius {radius}) is invalid: {defect}",
        x = .center.re, y = .center.im
    )]
    InvalidObstacle {
        obstacle: usize,
        center: C64,
        radius: f64,
        defect: ObstacleDefect,
    },
    /// The goal (in the sphere world) is not in the open free space.
    #[error(
        "goal ({x}, {y}) in the sphere world is not in the free space: clearance {clearance:e} from {boundary}",
        x = .goal.re, y = .goal.im
    )]
    GoalNotInFreeSpace {
        goal: C64,
        boundary: BoundaryRole,
        clearance: f64,
    },
    /// The goal (in the workspace) is not strictly inside the workspace.
    #[error(
        "goal ({x}, {y}) is not inside the workspace ({location:?}): pick a goal in the open free space",
        x = .goal.re, y = .goal.im
    )]
    GoalNotInWorkspace { goal: C64, location: Location },
    /// The harmonic function's Green's function did not reach its accuracy.
    #[error(
        "the Green's function of the sphere world did not converge: boundary residual {residual:e} with {terms} terms per circle (obstacle disks too close together)"
    )]
    GreenNotConverged { residual: f64, terms: usize },
    /// The map could not be evaluated at the goal.
    #[error("the map cannot be evaluated at the goal: {0}")]
    GoalEval(#[from] EvalError),
}

/// What is wrong with a sphere-world obstacle disk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObstacleDefect {
    /// Radius not a positive finite number.
    NonPositiveRadius,
    /// Not contained in the open unit disk.
    NotInsideUnitDisk,
    /// Intersects or touches the obstacle with this index.
    Overlaps(usize),
}

impl std::fmt::Display for ObstacleDefect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ObstacleDefect::NonPositiveRadius => {
                write!(f, "the radius must be positive and finite")
            }
            ObstacleDefect::NotInsideUnitDisk => {
                write!(f, "the disk must lie strictly inside the unit disk")
            }
            ObstacleDefect::Overlaps(j) => write!(f, "it intersects or touches obstacles[{j}]"),
        }
    }
}
