//! Sampling a [`ScalarGrid`] over a figure's world rectangle ([`Bounds`]).
//!
//! The grid type and its contouring live in [`crate::field`] (occupancy maps use them too);
//! this adds the constructor figures use, so `ScalarGrid::sample(&bounds, …)` reads as before.

use super::Bounds;
use crate::C64;
use crate::field::ScalarGrid;

impl ScalarGrid {
    /// Samples `f` on `nx × ny` nodes spanning `bounds` corner to corner, rows in parallel.
    /// `f` returns NaN where there is no data.
    ///
    /// # Panics
    /// If `nx` or `ny` is below 2.
    pub fn sample(bounds: &Bounds, nx: usize, ny: usize, f: impl Fn(C64) -> f64 + Sync) -> Self {
        ScalarGrid::sample_rect(
            C64::new(bounds.x_min(), bounds.y_min()),
            C64::new(bounds.x_max(), bounds.y_max()),
            nx,
            ny,
            f,
        )
    }
}
