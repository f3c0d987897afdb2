//! A validated region rasterised into an occupancy grid that covers every obstacle: how
//! obstacles that merge once grown by a robot radius become one — the grid's free space,
//! traced at the robot radius ([`super::grid_workspace`]), follows their union.
//!
//! A cell is blocked if its centre lies outside the workspace (even–odd rule over every
//! boundary's polyline, row by row) or if any boundary segment passes through the cell (each
//! segment walked cell by cell, Amanatides–Woo). Every cell that meets an obstacle or the
//! outside is therefore blocked: one that meets it either contains a piece of its boundary or
//! lies inside it. The polylines are the region's sampled boundaries (within ~1e-7 of the
//! curves, far below a cell). A ring of blocked cells surrounds the whole map.

use super::{Cell, OccupancyGrid};
use crate::C64;
use crate::geometry::Region;
use crate::geometry::sampling::length;
use std::f64::consts::TAU;

/// Samples per boundary polyline: at most a quarter cell apart, at least this many.
const MIN_POLYLINE_POINTS: usize = 2048;

/// The region `region` as a grid of cells of side `resolution` (free inside the workspace,
/// occupied elsewhere), with one blocked ring around its bounding box.
pub fn rasterize(region: &Region, resolution: f64) -> OccupancyGrid {
    let bb = region.bounding_box();
    let origin = bb.min - C64::new(2.0 * resolution, 2.0 * resolution);
    let size = (bb.max - origin) / resolution;
    let (width, height) = (size.re.ceil() as usize + 2, size.im.ceil() as usize + 2);
    let polylines: Vec<Vec<C64>> = region
        .roles()
        .map(|role| {
            let curve = region.boundary(role);
            let n =
                ((4.0 * length(curve, 256) / resolution).ceil() as usize).max(MIN_POLYLINE_POINTS);
            (0..n)
                .map(|j| (curve.point(TAU * j as f64 / n as f64) - origin) / resolution)
                .collect()
        })
        .collect();
    let mut cells = vec![Cell::Occupied; width * height];
    // Centres inside the workspace: an odd number of boundary crossings to their left.
    for (row, line) in cells.chunks_mut(width).enumerate() {
        let y = row as f64 + 0.5;
        let mut crossings: Vec<f64> = Vec::new();
        for poly in &polylines {
            for (k, &a) in poly.iter().enumerate() {
                let b = poly[(k + 1) % poly.len()];
                if (a.im <= y) != (b.im <= y) {
                    crossings.push(a.re + (y - a.im) / (b.im - a.im) * (b.re - a.re));
                }
            }
        }
        crossings.sort_by(f64::total_cmp);
        for pair in crossings.chunks_exact(2) {
            let from = (pair[0] - 0.5).ceil().max(0.0) as usize;
            let to = ((pair[1] - 0.5).floor() + 1.0).clamp(0.0, width as f64) as usize;
            for cell in line.iter_mut().take(to).skip(from) {
                *cell = Cell::Free;
            }
        }
    }
    // Cells a boundary passes through.
    for poly in &polylines {
        for (k, &a) in poly.iter().enumerate() {
            walk(a, poly[(k + 1) % poly.len()], |col, row| {
                if col < width && row < height {
                    cells[row * width + col] = Cell::Occupied;
                }
            });
        }
    }
    OccupancyGrid::new(width, height, resolution, origin, 0.0, cells)
}

/// Calls `visit(col, row)` for every cell the segment from `a` to `b` (grid coordinates)
/// passes through.
fn walk(a: C64, b: C64, mut visit: impl FnMut(usize, usize)) {
    let (mut col, mut row) = (a.re.floor() as i64, a.im.floor() as i64);
    let (end_col, end_row) = (b.re.floor() as i64, b.im.floor() as i64);
    let d = b - a;
    let step_col = if d.re > 0.0 { 1 } else { -1 };
    let step_row = if d.im > 0.0 { 1 } else { -1 };
    // Parameter t along the segment at the next vertical and horizontal grid line.
    let next = |p: f64, cell: i64, step: i64, dp: f64| {
        if dp == 0.0 {
            f64::INFINITY
        } else {
            let line = if step > 0 { cell + 1 } else { cell } as f64;
            (line - p) / dp
        }
    };
    let mut t_col = next(a.re, col, step_col, d.re);
    let mut t_row = next(a.im, row, step_row, d.im);
    let dt_col = if d.re == 0.0 {
        f64::INFINITY
    } else {
        1.0 / d.re.abs()
    };
    let dt_row = if d.im == 0.0 {
        f64::INFINITY
    } else {
        1.0 / d.im.abs()
    };
    loop {
        if col >= 0 && row >= 0 {
            visit(col as usize, row as usize);
        }
        if (col == end_col && row == end_row) || (t_col > 1.0 && t_row > 1.0) {
            break;
        }
        if t_col < t_row {
            col += step_col;
            t_col += dt_col;
        } else {
            row += step_row;
            t_row += dt_row;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Circle, Shape};
    use crate::occupancy::DistanceField;

    #[test]
    fn every_cell_touching_an_obstacle_is_blocked() {
        let outer = Shape::from(Circle::new(C64::new(0.0, 0.0), 2.0).unwrap());
        let hole = Shape::from(Circle::new(C64::new(0.3, 0.2), 0.5).unwrap());
        let region = Region::new(outer, vec![hole]).unwrap();
        let grid = rasterize(&region, 0.05);
        let field = DistanceField::compute(&grid);
        // Points of the obstacle and just outside the outer circle are in blocked cells;
        // points 0.08 (more than a cell diagonal) inside the free space are not.
        for j in 0..2000 {
            let e = C64::from_polar(1.0, TAU * j as f64 / 2000.0);
            for r in [0.0, 0.25, 0.4999] {
                assert_eq!(field.distance_to_blocked(C64::new(0.3, 0.2) + e * r), 0.0);
            }
            assert_eq!(field.distance_to_blocked(e * 2.0001), 0.0);
            assert!(field.distance_to_blocked(C64::new(0.3, 0.2) + e * 0.58) > 0.0);
            assert!(field.distance_to_blocked(e * 1.92) > 0.0);
        }
    }
}
