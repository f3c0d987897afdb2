//! [`AtlasError`]: why an atlas could not be decomposed, built, planned on or run, naming the
//! chart, door or point concerned.

use crate::C64;

/// Failure of an atlas step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AtlasError {
    #[error("{name} = {value}: {expected}")]
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("geometry: {0}")]
    Geometry(String),
    #[error("the free space holds no cell with clearance above the robot radius {robot_radius}")]
    NoFreeSpace { robot_radius: f64 },
    #[error(
        "{what} ({x}, {y}) is not in the robot's free space (clearance {clearance:.3} from the blocked cells, robot radius {robot_radius})",
        x = .point.re, y = .point.im
    )]
    NotInFreeSpace {
        what: String,
        point: C64,
        clearance: f64,
        robot_radius: f64,
    },
    #[error(
        "{what} ({x}, {y}) lies in piece {piece}, whose chart could not be built: {reason}",
        x = .point.re, y = .point.im
    )]
    ChartMissing {
        what: String,
        point: C64,
        piece: usize,
        reason: String,
    },
    #[error("chart {chart}: its workspace could not be traced: {message}")]
    ChartWorkspace { chart: usize, message: String },
    #[error("chart {chart}: its conformal map could not be built: {message}")]
    ChartMap { chart: usize, message: String },
    #[error(
        "no route from {from} to {to}: they lie in parts of the free space that no door of width above the robot's diameter connects{note}"
    )]
    NoRoute {
        from: String,
        to: String,
        /// Empty, or why some charts are missing.
        note: String,
    },
    #[error(
        "charts {a} and {b} do not overlap deeply enough at their door near ({x:.3}, {y:.3}) (depth {depth:.3e}): the door is too narrow for the robot",
        x = .door.re, y = .door.im
    )]
    ShallowOverlap {
        a: usize,
        b: usize,
        door: C64,
        depth: f64,
    },
    #[error("chart {chart}: navigation: {message}")]
    Navigation { chart: usize, message: String },
}
