//! Occupancy-grid maps (the ROS map_server model) turned into free-space polygons: the
//! workspace boundaries a robot of a given radius may use.
//!
//! * [`grid`] — [`OccupancyGrid`]: cells free, occupied or unknown, placed in the world;
//!   world ↔ cell conversions; blocked = occupied, unknown or outside.
//! * [`specks`] — removal of tiny blocked blobs (sensor noise).
//! * [`distance`] — the exact Euclidean distance transform, the conservative clearance field
//!   and exact point-to-blocked-cells distances ([`DistanceField`]).
//! * [`free_space`](mod@free_space) — the connected free region around seed points at a
//!   clearance, as an outer polygon and holes ([`FreeSpace`]).
//! * [`workspace`] — [`grid_workspace`]: the free space as smooth boundaries that keep the
//!   robot's clearance from every blocked cell (smoothed, checked, level raised until kept).
//! * [`raster`] — [`rasterize`]: a region as a grid whose blocked cells cover every obstacle
//!   (for merging obstacles grown by a robot radius).
//! * [`shortest`] — [`shortest_path`]: the shortest collision-free path on a fine grid
//!   (Dijkstra, 16 neighbours, pulled taut), the yardstick for run path lengths.
//! * [`paint`] — drawing synthetic maps (rectangles, disks, letter C) in world coordinates.
//! * [`samples`] — the shipped office floor plan and a scattered-obstacles test map.
//! * [`error`] — [`OccupancyError`].
//!
//! Files in the map_server format (YAML + PGM/PNG) are read by
//! [`crate::scene::load_occupancy_map`].

pub mod distance;
pub mod error;
pub mod free_space;
pub mod grid;
pub mod paint;
pub mod raster;
pub mod samples;
pub mod shortest;
pub mod specks;
pub mod workspace;

pub use distance::{DistanceField, distance_to_blocked, squared_distance_transform};
pub use error::OccupancyError;
pub use free_space::{DEFAULT_MIN_HOLE_AREA, FreeSpace, FreeSpaceParams, OpenBorder, free_space};
pub use grid::{Cell, CellIndex, MapExtent, OccupancyGrid};
pub use raster::rasterize;
pub use shortest::{ShortestPath, shortest_on_grid, shortest_path};
pub use specks::{DEFAULT_MIN_SPECK_CELLS, SpeckRemoval, remove_specks};
pub use workspace::{DEFAULT_SMOOTHING_CELLS, GridParams, GridWorkspace, grid_workspace};
