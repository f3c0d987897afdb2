//! A scalar field sampled on a regular grid, with NaN marking "no data" (e.g. outside the
//! workspace), ready for contouring.
//!
//! Shared by drawing (level sets of the navigation function) and occupancy maps (the clearance
//! field of a grid map); `plot` adds sampling over its `Bounds`.

use crate::C64;
use rayon::prelude::*;

/// Values f(x₀ + i·dx, y₀ + j·dy) for i < nx, j < ny, stored row-major (`values[j·nx + i]`,
/// row j at height y₀ + j·dy). A NaN value means "no data there": contour lines stop at it.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarGrid {
    origin: C64,
    dx: f64,
    dy: f64,
    nx: usize,
    ny: usize,
    values: Vec<f64>,
}

impl ScalarGrid {
    /// A grid with lower-left node `origin`, spacings `dx`, `dy` and `nx × ny` row-major values.
    ///
    /// # Panics
    /// If `values.len() != nx·ny`, if `nx` or `ny` is below 2, or if a spacing is not positive
    /// and finite (caller bugs).
    pub fn new(origin: C64, dx: f64, dy: f64, nx: usize, ny: usize, values: Vec<f64>) -> Self {
        assert!(
            nx >= 2 && ny >= 2,
            "a scalar grid needs at least 2×2 nodes, got {nx}×{ny}"
        );
        assert_eq!(
            values.len(),
            nx * ny,
            "a {nx}×{ny} scalar grid needs {} values, got {}",
            nx * ny,
            values.len()
        );
        assert!(
            dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite(),
            "grid spacings must be positive and finite, got dx={dx}, dy={dy}"
        );
        ScalarGrid {
            origin,
            dx,
            dy,
            nx,
            ny,
            values,
        }
    }

    /// Samples `f` on `nx × ny` nodes spanning the rectangle with corners `lower_left` and
    /// `upper_right`, corner to corner, rows in parallel. `f` returns NaN where there is no data.
    ///
    /// # Panics
    /// If `nx` or `ny` is below 2, or if the rectangle is empty or not finite.
    pub fn sample_rect(
        lower_left: C64,
        upper_right: C64,
        nx: usize,
        ny: usize,
        f: impl Fn(C64) -> f64 + Sync,
    ) -> Self {
        assert!(
            nx >= 2 && ny >= 2,
            "a scalar grid needs at least 2×2 nodes, got {nx}×{ny}"
        );
        let origin = lower_left;
        let dx = (upper_right.re - lower_left.re) / (nx - 1) as f64;
        let dy = (upper_right.im - lower_left.im) / (ny - 1) as f64;
        let mut values = vec![0.0; nx * ny];
        values.par_chunks_mut(nx).enumerate().for_each(|(j, row)| {
            for (i, v) in row.iter_mut().enumerate() {
                *v = f(origin + C64::new(i as f64 * dx, j as f64 * dy));
            }
        });
        ScalarGrid::new(origin, dx, dy, nx, ny, values)
    }

    /// The node (i, j).
    pub fn point(&self, i: usize, j: usize) -> C64 {
        self.origin + C64::new(i as f64 * self.dx, j as f64 * self.dy)
    }

    /// The value at node (i, j).
    pub fn value(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }

    pub fn origin(&self) -> C64 {
        self.origin
    }
    pub fn dx(&self) -> f64 {
        self.dx
    }
    pub fn dy(&self) -> f64 {
        self.dy
    }
    pub fn nx(&self) -> usize {
        self.nx
    }
    pub fn ny(&self) -> usize {
        self.ny
    }
    /// All values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The smallest and largest finite value, if any.
    pub fn finite_range(&self) -> Option<(f64, f64)> {
        self.values
            .iter()
            .filter(|v| v.is_finite())
            .fold(None, |acc, &v| match acc {
                None => Some((v, v)),
                Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
            })
    }
}
