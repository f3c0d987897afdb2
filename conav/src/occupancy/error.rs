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
         it with occupied or unknown cells, or the image edge would be taken for a wall"
    )]
    OpenMap { name: String, index: CellIndex },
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
