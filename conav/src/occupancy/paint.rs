//! Drawing synthetic occupancy maps in world coordinates: rectangles, frames, disks and the
//! letter C, for the shipped office map, tests and benchmarks.
//!
//! A shape sets every cell whose *centre* lies inside it, so edges on multiples of the
//! resolution (measured from the canvas corner) give exact cell-aligned walls. Later shapes
//! paint over earlier ones. Only the cells in a shape's bounding box are visited.

use super::{Cell, CellIndex, OccupancyGrid};
use crate::C64;

/// An axis-aligned (yaw 0) grid being painted.
#[derive(Clone, Debug)]
pub struct Canvas {
    grid: OccupancyGrid,
}

impl Canvas {
    /// A canvas covering the rectangle from `lower_left` to `upper_right` (rounded to whole
    /// cells), every cell `background`.
    ///
    /// # Panics
    /// If the rectangle holds no cell or `resolution` is not positive.
    pub fn new(lower_left: C64, upper_right: C64, resolution: f64, background: Cell) -> Self {
        let size = (upper_right - lower_left) / resolution;
        let (w, h) = (size.re.round(), size.im.round());
        assert!(
            w >= 1.0 && h >= 1.0,
            "a canvas from {lower_left} to {upper_right} at resolution {resolution} has no cell"
        );
        Canvas {
            grid: OccupancyGrid::filled(
                w as usize, h as usize, resolution, lower_left, 0.0, background,
            ),
        }
    }

    /// Sets `cell` where `inside(centre)` holds, for the cells whose centres lie in the box
    /// from `lo` to `hi`.
    pub fn fill(
        &mut self,
        lo: C64,
        hi: C64,
        cell: Cell,
        inside: impl Fn(C64) -> bool,
    ) -> &mut Self {
        let g = &self.grid;
        let (qlo, qhi) = (g.to_grid(lo), g.to_grid(hi));
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n);
        let (c0, c1) = (
            clamp(qlo.re.floor(), g.width()),
            clamp(qhi.re.ceil(), g.width()),
        );
        let (r0, r1) = (
            clamp(qlo.im.floor(), g.height()),
            clamp(qhi.im.ceil(), g.height()),
        );
        for row in r0..r1 {
            for col in c0..c1 {
                let index = CellIndex::new(row, col);
                let z = self.grid.cell_center(index);
                if inside(z) {
                    self.grid.set(index, cell);
                }
            }
        }
        self
    }

    /// The axis-aligned rectangle from `lo` to `hi`.
    pub fn rect(&mut self, lo: C64, hi: C64, cell: Cell) -> &mut Self {
        self.fill(lo, hi, cell, |z| {
            z.re > lo.re && z.re < hi.re && z.im > lo.im && z.im < hi.im
        })
    }

    /// The band of width `thickness` just inside the rectangle from `lo` to `hi` (a wall).
    pub fn frame(&mut self, lo: C64, hi: C64, thickness: f64, cell: Cell) -> &mut Self {
        let t = C64::new(thickness, thickness);
        let (ilo, ihi) = (lo + t, hi - t);
        self.fill(lo, hi, cell, |z| {
            let in_outer = z.re > lo.re && z.re < hi.re && z.im > lo.im && z.im < hi.im;
            let in_inner = z.re > ilo.re && z.re < ihi.re && z.im > ilo.im && z.im < ihi.im;
            in_outer && !in_inner
        })
    }

    /// Everything outside the rectangle from `lo` to `hi`.
    pub fn outside(&mut self, lo: C64, hi: C64, cell: Cell) -> &mut Self {
        let g = &self.grid;
        let (all_lo, all_hi) = (
            g.origin(),
            g.from_grid(C64::new(g.width() as f64, g.height() as f64)),
        );
        self.fill(all_lo, all_hi, cell, |z| {
            !(z.re > lo.re && z.re < hi.re && z.im > lo.im && z.im < hi.im)
        })
    }

    /// The disk of `radius` about `center`.
    pub fn disk(&mut self, center: C64, radius: f64, cell: Cell) -> &mut Self {
        let r = C64::new(radius, radius);
        self.fill(center - r, center + r, cell, |z| {
            (z - center).norm() < radius
        })
    }

    /// A letter C: the annulus between `outer_radius − thickness` and `outer_radius` about
    /// `center`, less a straight slot of width `opening` from the centre out along direction
    /// `angle` (the mouth of the C).
    pub fn letter_c(
        &mut self,
        center: C64,
        outer_radius: f64,
        thickness: f64,
        opening: f64,
        angle: f64,
        cell: Cell,
    ) -> &mut Self {
        let r = C64::new(outer_radius, outer_radius);
        let turn = C64::from_polar(1.0, -angle);
        self.fill(center - r, center + r, cell, |z| {
            let w = (z - center) * turn;
            let rho = w.norm();
            let in_ring = rho < outer_radius && rho > outer_radius - thickness;
            let in_slot = w.re > 0.0 && w.im.abs() < opening / 2.0;
            in_ring && !in_slot
        })
    }

    /// The grid painted so far.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    pub fn into_grid(self) -> OccupancyGrid {
        self.grid
    }
}
