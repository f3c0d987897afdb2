//! Scalar fields sampled on regular grids and their level sets, shared by drawing and by
//! occupancy maps.
//!
//! * [`grid`] — a sampled scalar field with NaN masking ([`ScalarGrid`]).
//! * [`contour`] — marching-squares level sets ([`contour_lines`]).

pub mod contour;
pub mod grid;

pub use contour::{Closure, ContourLine, contour_lines, contour_lines_at};
pub use grid::ScalarGrid;
