//! Occupied and unknown cells of a grid map drawn over a workspace figure, so the margin the
//! robot radius keeps between the smoothed boundaries and the real walls is visible.
//!
//! Each row's runs of blocked cells are merged into one rectangle, and equal runs of consecutive
//! rows into one taller rectangle (a 220 × 160 map draws a few hundred rectangles, not
//! thousands of squares, and rectangular furniture shows no seams); cells outside the figure
//! are skipped.

use crate::C64;
use crate::occupancy::OccupancyGrid;
use crate::plot::{Color, Figure, Fill, LegendKey};

/// Fill of blocked cells: darker than the grown obstacles' grey, opaque (touching translucent
/// rectangles would show their anti-aliased seams).
pub const CELL_FILL: Fill = Fill::solid(Color::rgb(0x6a, 0x6a, 0x6a));

/// Draws the blocked cells of `grid` on `fig` with a legend entry.
pub fn blocked_cells(fig: &mut Figure, grid: &OccupancyGrid) {
    let bounds = *fig.bounds();
    let mut draw = |cols: (usize, usize), rows: (usize, usize)| {
        let corners = [
            (cols.0, rows.0),
            (cols.1, rows.0),
            (cols.1, rows.1),
            (cols.0, rows.1),
        ]
        .map(|(x, y)| grid.from_grid(C64::new(x as f64, y as f64)));
        if corners.iter().any(|&p| bounds.contains(p)) {
            fig.filled_closed_curve(&corners, CELL_FILL);
        }
    };
    // Runs of the previous rows still growing: (first col, end col) → first row.
    let mut open: Vec<((usize, usize), usize)> = Vec::new();
    for row in 0..=grid.height() {
        let runs = if row < grid.height() {
            row_runs(grid, row)
        } else {
            Vec::new()
        };
        let mut still = Vec::with_capacity(open.len());
        for (run, first) in open.drain(..) {
            if runs.contains(&run) {
                still.push((run, first));
            } else {
                draw(run, (first, row));
            }
        }
        for run in runs {
            if !still.iter().any(|(r, _)| *r == run) {
                still.push((run, row));
            }
        }
        open = still;
    }
    fig.legend_entry("occupied / unknown cells", LegendKey::Area(CELL_FILL));
}

/// The runs [first, end) of blocked cells in `row`.
fn row_runs(grid: &OccupancyGrid, row: usize) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut col = 0;
    while col < grid.width() {
        if grid.blocked(row as isize, col as isize) {
            let start = col;
            while col < grid.width() && grid.blocked(row as isize, col as isize) {
                col += 1;
            }
            runs.push((start, col));
        } else {
            col += 1;
        }
    }
    runs
}
