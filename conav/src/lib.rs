//! conav — conformal navigation transformations for robot navigation in 2-D workspaces.
//!
//! A workspace (a bounded region with M smooth obstacles) is mapped conformally onto a
//! *sphere world* (the unit disk minus M disks) by a Koebe-type iteration of simply connected
//! maps, each computed from a boundary integral equation with the generalized Neumann kernel.
//! A Koditschek–Rimon navigation function on the sphere world, pulled back through the map,
//! drives kinematic and dynamic robots to a goal without touching an obstacle.
//!
//! Modules, in dependency order:
//!
//! * [`geometry`] — closed curves with exact derivatives, orientation, validation, point location.
//! * [`field`] — scalar fields sampled on regular grids and their level sets (marching squares).
//! * [`occupancy`] — occupancy-grid maps: speck removal, distance transform, free-space contours.
//! * [`transform`] — the `Transformation` trait every workspace → sphere-world map implements.
//! * [`conformal`] — boundary discretisation, Neumann-kernel solver, simply and multiply connected maps.
//! * [`navigation`] — navigation function on the sphere world and its pull-back.
//! * [`control`] — the kinematic and dynamic feedback laws.
//! * [`sim`] — safe adaptive integration of robot trajectories.
//! * [`scene`] — scene files (TOML) parsed into validated library types.
//! * [`plot`] — figures (SVG and PNG; feature `figures`, on by default).
//! * [`atlas`] — overlapping conformal charts composed in sequence, for crowded workspaces.
//! * [`mission`] — a scene's robots run to its goal on one map, with the checks of the result.
//! * [`figures`] — the paper's figures (workspace, sphere world, first sweep, polar grid;
//!   feature `figures`).

pub mod atlas;
pub mod conformal;
pub mod control;
pub mod field;
#[cfg(feature = "figures")]
pub mod figures;
pub mod geometry;
pub mod mission;
pub mod navigation;
pub mod occupancy;
#[cfg(feature = "figures")]
pub mod plot;
pub mod report;
pub mod scene;
pub mod sim;
pub mod transform;

/// Complex numbers in double precision; points of the plane are `x + i·y`.
pub type C64 = num_complex::Complex64;
