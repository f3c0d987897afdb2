//! Atlases of overlapping conformal charts: workspaces too crowded for one map (rooms behind
//! doors, long corridors) covered by fat sub-domains, each with its own map and navigation
//! function, composed in sequence (Burridge, Rizzi, Koditschek, IJRR 18(6), 1999).
//!
//! * [`family`] — the exact crowding family Ω_L = atanh(tanh L · 𝔻) and its map tanh z / tanh L.
//! * [`decompose`] — the free space cut at narrow places and across long channels
//!   ([`Decomposition`], the criterion in its doc).
//! * [`crowding`] — whether one chart serves a free space: the grid harmonic-measure estimate.
//! * [`chart`] — each piece dilated into its neighbours, masked, traced and mapped ([`Chart`]).
//! * [`build`] — [`Atlas`]: decomposition + charts, the chart lookup.
//! * [`index`] — [`ChartIndex`]: per grid cell the charts that can hold its points (O(1) lookup).
//! * [`route`] — the chart graph, the shortest route, local goals and switching balls.
//! * [`run`] — a kinematic robot driven through the route, with its hand-overs.
//! * [`figure`] — the atlas drawn: walls, chart outlines, doors, runs with balls and switches.
//! * [`saved`] — saved atlases: every chart's region and map in one versioned JSON file.
//! * `saved_decomposition` — the decomposition in a saved atlas: labels run-length encoded,
//!   pieces, doors.
//! * `saved_index` — the chart index in a saved atlas: candidate lists, cells run-length encoded.
//! * [`samples`] — synthetic buildings: a two-room dumbbell, a corridor with three rooms.
//! * [`error`] — [`AtlasError`].
//!
//! # Why the composed controller keeps the paper's guarantees
//!
//! Let the route be charts C₀ … C_n with local goals g₀ … g_{n−1} and switching balls
//! B_i = B(g_i, ρ_i), and g_n the real goal. By construction (see [`route`]) B_i lies in the
//! interior of C_i ∩ C_{i+1}, with margin ρ_i from both charts' boundaries.
//!
//! 1. *Each stage is a navigation problem of the paper.* C_i is a workspace bounded by smooth
//!    curves (real walls and virtual cuts alike, [`chart`]), mapped conformally onto a sphere
//!    world, and φ_i (Koditschek–Rimon on the sphere world, pulled back) is a navigation
//!    function on C_i with its minimum at g_i: it is 1 on all of ∂C_i, its only minimum is g_i,
//!    its other critical points are saddles (checked per stage by the critical-point test).
//! 2. *Safety.* Along stage i, φ_i is non-increasing (gradient flow) and starts below 1, so the
//!    robot never reaches ∂C_i — in particular never a virtual boundary — before it switches.
//!    Every point of C_i keeps the robot radius from every occupied cell: the traced boundary
//!    does, and every segment from a point of C_i to a blocked cell crosses ∂C_i. The
//!    discrete steps keep this (each moves by at most 0.4 × the clearance in C_i, [`run`]).
//! 3. *Prepares.* Stage i converges to g_i from every start in C_i but a set of measure zero
//!    (the stable manifolds of the saddles), so it enters B_i in finite time; B_i ⊂ int C_{i+1},
//!    so the hand-over starts stage i+1 inside its domain: controller i prepares controller i+1.
//! 4. *No chattering, finite switching.* The stage index only increases (a hand-over is never
//!    undone unless the route is planned again), and the route is finite, so there are at most n
//!    switches. A start that lies in several charts of the route begins in the last of them.
//! 5. *Convergence.* The last stage converges to the goal from almost every point of C_n; a
//!    start fails to arrive only if some stage's entry point lies on a saddle's stable
//!    manifold, a finite union of measure-zero sets pulled back through the (smooth,
//!    invertible on a full-measure set) flows of the earlier stages — measure zero.
//!
//! The tests check each step: the switching balls inside both charts, every recorded switch
//! inside its ball, the stage index monotone, the clearance to the occupied cells along the
//! densified path, and arrival.

pub mod build;
pub mod chart;
pub mod crowding;
pub mod decompose;
pub mod error;
pub mod family;
#[cfg(feature = "figures")]
pub mod figure;
pub mod index;
pub mod route;
pub mod run;
pub mod samples;
pub mod saved;
mod saved_decomposition;
mod saved_index;

pub use build::{Atlas, AtlasParams, Decomposed};
pub use chart::{Chart, ChartParams, ChartReport};
pub use decompose::{DecomposeParams, Decomposition, Door, Piece, decompose};
pub use error::AtlasError;
pub use family::{stadium, stadium_curve, stadium_map};
#[cfg(feature = "figures")]
pub use figure::atlas_figure;
pub use index::{Candidate, ChartIndex, Cover};
pub use route::{Route, Stage};
pub use run::{AtlasRun, AtlasRunParams, AtlasSample, Switch};
pub use saved::SavedAtlasError;
