//! Occupied and unknown cells of a grid map drawn over a workspace figure, so the margin the
//! robot radius keeps between the smoothed boundaries and the real walls is visible.
//!
//! Each row's runs of blocked cells are merged into one rectangle, and equal runs of consecutive
//! rows into one taller rectangle (a 220 × 160 map draws a few hundred rectangles, not
//! thousands of squares, and rectangular furniture shows no seams); cells outside the figure
//! are skipped.

use crate::C64;
use crate::occupancy::{Cell, CellIndex, OccupancyGrid};
use crate::plot::{Color, Figure, Fill, LegendKey};

/// Fill of blocked cells: darker than the grown obstacles' grey, opaque (touching translucent
/// rectangles would show their anti-aliased seams).
pub const CELL_FILL: Fill = Fill::solid(Color::rgb(0x6a, 0x6a, 0x6a));

/// Cells of margin kept around the known part of a map in figures.
const KNOWN_MARGIN_CELLS: f64 = 4.0;

/// The corners (lower left, upper right, world coordinates) of the part of `grid` worth
/// drawing: the box of its known (free or occupied) cells and a margin of a few cells, so a
/// SLAM map that is mostly unknown shows its building, not the empty image around it. The
/// whole grid if no cell is known.
pub fn known_extent(grid: &OccupancyGrid) -> (C64, C64) {
    let (mut c0, mut c1, mut r0, mut r1) = (usize::MAX, 0, usize::MAX, 0);
    for row in 0..grid.height() {
        for col in 0..grid.width() {
            if grid.cell(CellIndex::new(row, col)) != Cell::Unknown {
                (c0, c1, r0, r1) = (c0.min(col), c1.max(col + 1), r0.min(row), r1.max(row + 1));
            }
        }
    }
    if c0 == usize::MAX {
        (c0, c1, r0, r1) = (0, grid.width(), 0, grid.height());
    }
    let m = KNOWN_MARGIN_CELLS;
    let corner = |x: f64, y: f64| {
        let x = x.clamp(0.0, grid.width() as f64);
        let y = y.clamp(0.0, grid.height() as f64);
        grid.from_grid(C64::new(x, y))
    };
    let (a, b) = (
        corner(c0 as f64 - m, r0 as f64 - m),
        corner(c1 as f64 + m, r1 as f64 + m),
    );
    (
        C64::new(a.re.min(b.re), a.im.min(b.im)),
        C64::new(a.re.max(b.re), a.im.max(b.im)),
    )
}

/// Draws the blocked cells of `grid` on `fig` with a legend entry.
pub fn blocked_cells(fig: &mut Figure, grid: &OccupancyGrid) {
    let bounds = *fig.bounds();
    let mut draw = |cols: (usize, usize), rows: (usize, usize)| {
        // Stacked rectangles of different widths overlap by a tenth of a cell, so their
        // anti-aliased edges leave no light seam between rows.
        let (y0, y1) = (rows.0 as f64 - 0.05, rows.1 as f64 + 0.05);
        let corners = [
            (cols.0 as f64, y0),
            (cols.1 as f64, y0),
            (cols.1 as f64, y1),
            (cols.0 as f64, y1),
        ]
        .map(|(x, y)| grid.from_grid(C64::new(x, y)));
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
