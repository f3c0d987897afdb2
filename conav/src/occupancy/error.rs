//! [`OccupancyError`]: why a grid map's free space cannot be extracted, naming the seed point,
//! the cell and the numbers.

use super::{Cell, CellIndex, MapExtent};
use crate::C64;

/// What is wrong with a free-space request. Seeds are named as the caller named them
/// (`navigation.goal`, `robots[2].start`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OccupancyError {
    #[error("the clearance must be positive and finite, got {clearance}")]
    InvalidClearance { clearance: f64 },
    #[error("free-space parameter {name} = {value} {expected}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error(
        "no seed points: the free space is the region around the goal and the robots' starts, \
         and none was given"
    )]
    NoSeeds,
    #[error("{name} ({x}, {y}) lies outside the map ({extent})", x = .point.re, y = .point.im)]
    SeedOutsideMap {
        name: String,
        point: C64,
        extent: MapExtent,
    },
    #[error("{name} ({x}, {y}) lies in an {cell} cell ({index})", x = .point.re, y = .point.im)]
    SeedBlocked {
        name: String,
        point: C64,
        cell: Cell,
        index: CellIndex,
    },
    #[error(
        "{name} ({x}, {y}) is {distance:.3} from the nearest blocked cell ({at}), less than the \
         clearance {clearance}",
        x = .point.re, y = .point.im, at = describe(.nearest)
    )]
    SeedTooClose {
        name: String,
        point: C64,
        distance: f64,
        clearance: f64,
        /// The blocked cell attaining the distance; `None` for the outside of the map.
        nearest: Option<CellIndex>,
    },
    #[error(
        "{name} ({x}, {y}) is {distance:.3} from the nearest blocked cell, too close to the \
         clearance {clearance} for the grid to certify it (points {certain:.3} or more from \
         blocked cells always are); move it away from the walls",
        x = .point.re, y = .point.im
    )]
    SeedUnresolved {
        name: String,
        point: C64,
        distance: f64,
        clearance: f64,
        /// clearance + √2·resolution: seeds this far from blocked cells are always inside.
        certain: f64,
    },
    #[error(
        "{name} ({x}, {y}) is not connected to {reference}: the free space around it is \
         separated by walls or by passages narrower than twice the clearance {clearance}",
        x = .point.re, y = .point.im
    )]
    NotConnected {
        name: String,
        point: C64,
        reference: String,
        clearance: f64,
    },
    #[error(
        "the free space around {name} reaches the map border at {index}: the map must enclose \
         it with occupied or unknown cells (open_border = \"refuse\"), or leave out \
         open_border to take what lies beyond the image as unknown"
    )]
    OpenMap { name: String, index: CellIndex },
    #[error(
        "{source}; that clearance is the robot radius {robot_radius} plus a margin of \
         {margin:.3} so that the smoothed boundaries keep the radius from every blocked cell \
         ({how}): give the point or the passage that much more room, or trace closer with a \
         smaller workspace.smoothing (default 4 cells; it costs more boundary nodes)",
        margin = .level - .robot_radius,
        how = if *.attempts > 1 {
            format!("half a cell, raised {} times after smoothing cut corners", .attempts - 1)
        } else {
            "half a cell for the grid".to_string()
        }
    )]
    ForRadius {
        robot_radius: f64,
        /// The clearance the free space was traced at.
        level: f64,
        /// The trace that failed (1 = the first, at robot radius + res/2).
        attempts: usize,
        source: Box<OccupancyError>,
    },
    #[error("a free-space contour cannot be smoothed into a boundary: {message}")]
    Smoothing { message: String },
    #[error(
        "the smoothed free-space boundaries keep only {kept:.4} from the blocked cells after \
         {attempts} attempts, less than the required {required}; reduce the smoothing \
         ({smoothing}) or the robot radius"
    )]
    ClearanceNotReached {
        attempts: usize,
        kept: f64,
        required: f64,
        smoothing: f64,
    },
}

fn describe(nearest: &Option<CellIndex>) -> String {
    match nearest {
        Some(index) => index.to_string(),
        None => "outside the map".to_string(),
    }
}
