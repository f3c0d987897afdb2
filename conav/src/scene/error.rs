//! [`SceneError`]: what is wrong with a scene file, naming the file, the table or field
//! (`obstacles[2].radius`) and the numbers.

use crate::C64;
use crate::geometry::{BoundaryName, GeometryError, ShapeError};
use crate::transform::Location;

/// A scene file that cannot be used: where it came from and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{source_name}: {problem}")]
pub struct SceneError {
    /// The file name (or whatever name the text was given).
    pub source_name: String,
    /// Boxed: some problems carry a lot of data, and errors should be cheap to return.
    pub problem: Box<SceneProblem>,
}

/// What is wrong with a scene.
#[derive(Debug, thiserror::Error)]
pub enum SceneProblem {
    #[error("cannot read the file: {0}")]
    Io(#[source] std::io::Error),
    /// Malformed TOML, an unknown key or shape, a missing field or a wrong type; the message
    /// comes from the TOML parser and shows the line and column.
    #[error("{0}")]
    Syntax(String),
    /// A table with an unknown key or shape, a missing field or a wrong type.
    #[error("{field} (line {line}): {message}")]
    Table {
        field: String,
        line: usize,
        message: String,
    },
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: String, value: f64 },
    #[error("{field} = {value} {expected}")]
    OutOfRange {
        field: String,
        value: f64,
        expected: &'static str,
    },
    #[error("{field} = {value} must be an integer frequency with |k| ≤ 4096")]
    NotInteger { field: String, value: f64 },
    #[error(
        "workspace.nodes = {value} must be a power of two between {} and {}",
        super::MIN_NODES,
        super::MAX_NODES
    )]
    InvalidNodes { value: i64 },
    #[error("{field} is only allowed for {allowed} robots, but this robot is {model}")]
    NotForModel {
        field: String,
        allowed: &'static str,
        model: &'static str,
    },
    #[error(
        "{field} is set but law = \"gradient\" has no speed: drop one (\"normalised\" drives at the speed)"
    )]
    SpeedWithGradientLaw { field: String },
    #[error("{field}: {error}")]
    Shape {
        field: String,
        #[source]
        error: ShapeError,
    },
    #[error("{field}: {message}")]
    Svg { field: String, message: String },
    #[error("{message}")]
    Conflict { message: String },
    /// Grown boundaries met, and merging them on a grid failed too.
    #[error(
        "with workspace.robot_radius = {robot_radius}, {grown}; merging the grown obstacles \
         failed: {merge}"
    )]
    Merged {
        robot_radius: f64,
        /// Boxed: both errors carry points and names.
        grown: Box<GeometryError>,
        #[source]
        merge: Box<crate::occupancy::OccupancyError>,
    },
    #[error("workspace.occupancy_map: {0}")]
    OccupancyFile(#[source] super::OccupancyFileError),
    #[error("workspace.occupancy_map ({map}): {error}")]
    Occupancy {
        map: String,
        #[source]
        error: crate::occupancy::OccupancyError,
    },
    #[error("{0}")]
    Geometry(#[source] GeometryError),
    /// The region is invalid only once grown by the robot radius.
    #[error(
        "with workspace.robot_radius = {robot_radius} (obstacles grown and the boundary shrunk \
         by it): {error}; the robot does not fit — reduce robot_radius or move the boundaries apart"
    )]
    Grown {
        robot_radius: f64,
        #[source]
        error: GeometryError,
    },
    #[error(
        "{field} ({x}, {y}) is {place}; it must lie strictly inside the workspace",
        x = .point.re, y = .point.im, place = describe(.location, .boundary, *.robot_radius)
    )]
    Placement {
        field: String,
        point: C64,
        location: Location,
        boundary: BoundaryName,
        /// Set when the region is grown by a robot radius.
        robot_radius: Option<f64>,
    },
}

fn describe(location: &Location, boundary: &BoundaryName, robot_radius: Option<f64>) -> String {
    let place = match location {
        Location::Inside => return "inside the workspace".to_string(),
        Location::OnBoundary(_) => format!("on {boundary}"),
        Location::Outside(crate::transform::BoundaryRole::Outer) => format!("beyond {boundary}"),
        Location::Outside(_) => format!("inside {boundary}"),
    };
    match (robot_radius, location) {
        (None, _) => place,
        (Some(r), Location::Outside(crate::transform::BoundaryRole::Outer)) => {
            format!("{place} shrunk by the robot radius {r} (too close to it for the robot)")
        }
        (Some(r), _) => {
            format!("{place} grown by the robot radius {r} (too close to it for the robot)")
        }
    }
}
