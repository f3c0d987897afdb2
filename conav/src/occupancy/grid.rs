//! An occupancy grid: square cells, each free, occupied or unknown, placed in the world by an
//! origin, a resolution and a yaw.
//!
//! Conventions (those of ROS map_server):
//!
//! ```text
//! row 0 is the bottom row of the map (the image's last row), column 0 the left one;
//! cell (i, j) = (row, column) covers the square of side res with lower-left corner
//!     origin + R(yaw)·(j·res, i·res),        R(yaw) the rotation by yaw;
//! grid coordinates q = R(−yaw)·(p − origin)/res put cell (i, j) at [j, j+1] × [i, i+1].
//! ```
//!
//! A cell is *blocked* if it is occupied or unknown (a robot plans only through space it has
//! seen free), and everything outside the image counts as blocked, so a map's free space is
//! always bounded.

use crate::C64;
use std::fmt;

/// The state of one cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cell {
    Free,
    Occupied,
    Unknown,
}

impl Cell {
    /// Occupied or unknown: a robot may not enter it.
    pub fn is_blocked(self) -> bool {
        !matches!(self, Cell::Free)
    }
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Cell::Free => "free",
            Cell::Occupied => "occupied",
            Cell::Unknown => "unknown",
        })
    }
}

/// A cell's position in the grid: row 0 at the bottom, column 0 at the left.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CellIndex {
    pub row: usize,
    pub col: usize,
}

impl CellIndex {
    pub fn new(row: usize, col: usize) -> Self {
        CellIndex { row, col }
    }
}

impl fmt::Display for CellIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "row {}, column {}", self.row, self.col)
    }
}

/// A `width × height` grid of cells stored row by row from the bottom
/// (`cells[row·width + col]`), with its placement in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: f64,
    origin: C64,
    yaw: f64,
    /// e^{i·yaw}, kept so conversions do not recompute it.
    rotation: C64,
    cells: Vec<Cell>,
}

impl OccupancyGrid {
    /// A grid from its cells, bottom row first.
    ///
    /// # Panics
    /// If `cells.len() != width·height`, if the grid is empty, or if `resolution` is not
    /// positive and finite or `origin`/`yaw` not finite (caller bugs: files are validated by
    /// [`crate::scene::load_occupancy_map`]).
    pub fn new(
        width: usize,
        height: usize,
        resolution: f64,
        origin: C64,
        yaw: f64,
        cells: Vec<Cell>,
    ) -> Self {
        assert!(
            width > 0 && height > 0,
            "an occupancy grid needs at least one cell, got {width}×{height}"
        );
        assert_eq!(
            cells.len(),
            width * height,
            "a {width}×{height} occupancy grid needs {} cells, got {}",
            width * height,
            cells.len()
        );
        assert!(
            resolution > 0.0 && resolution.is_finite(),
            "the resolution must be positive and finite, got {resolution}"
        );
        assert!(
            origin.re.is_finite() && origin.im.is_finite() && yaw.is_finite(),
            "origin ({}, {}) and yaw {yaw} must be finite",
            origin.re,
            origin.im
        );
        OccupancyGrid {
            width,
            height,
            resolution,
            origin,
            yaw,
            rotation: C64::from_polar(1.0, yaw),
            cells,
        }
    }

    /// A grid with every cell set to `cell`.
    pub fn filled(
        width: usize,
        height: usize,
        resolution: f64,
        origin: C64,
        yaw: f64,
        cell: Cell,
    ) -> Self {
        OccupancyGrid::new(
            width,
            height,
            resolution,
            origin,
            yaw,
            vec![cell; width * height],
        )
    }

    /// The window of rows `rows` and columns `cols` as a grid of its own, placed where it lies
    /// (cells beyond the window count as outside, hence blocked).
    ///
    /// # Panics
    /// If the window is empty or not inside the grid (a caller bug).
    pub fn crop(&self, rows: std::ops::Range<usize>, cols: std::ops::Range<usize>) -> Self {
        assert!(
            rows.start < rows.end
                && rows.end <= self.height
                && cols.start < cols.end
                && cols.end <= self.width,
            "crop {rows:?} × {cols:?} of a {}×{} grid",
            self.width,
            self.height
        );
        let cells = rows
            .clone()
            .flat_map(|r| {
                self.cells[r * self.width + cols.start..r * self.width + cols.end]
                    .iter()
                    .copied()
            })
            .collect();
        let origin = self.from_grid(C64::new(cols.start as f64, rows.start as f64));
        OccupancyGrid::new(
            cols.end - cols.start,
            rows.end - rows.start,
            self.resolution,
            origin,
            self.yaw,
            cells,
        )
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Side of a cell, in world units (metres in map_server files).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
    /// The world position of the lower-left corner of cell (0, 0).
    pub fn origin(&self) -> C64 {
        self.origin
    }
    /// The rotation of the grid's axes against the world's, in radians.
    pub fn yaw(&self) -> f64 {
        self.yaw
    }
    /// All cells, bottom row first.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The cell at `index`.
    ///
    /// # Panics
    /// If `index` lies outside the grid.
    pub fn cell(&self, index: CellIndex) -> Cell {
        self.cells[self.flat(index)]
    }

    /// Sets the cell at `index`.
    ///
    /// # Panics
    /// If `index` lies outside the grid.
    pub fn set(&mut self, index: CellIndex, cell: Cell) {
        let k = self.flat(index);
        self.cells[k] = cell;
    }

    /// Whether the cell at (`row`, `col`) is blocked: occupied, unknown, or outside the grid.
    pub fn blocked(&self, row: isize, col: isize) -> bool {
        if row < 0 || col < 0 || row as usize >= self.height || col as usize >= self.width {
            return true;
        }
        self.cells[row as usize * self.width + col as usize].is_blocked()
    }

    /// World point → grid coordinates (x = column direction, y = row direction, in cells).
    pub fn to_grid(&self, p: C64) -> C64 {
        (p - self.origin) * self.rotation.conj() / self.resolution
    }

    /// Grid coordinates → world point.
    pub fn from_grid(&self, q: C64) -> C64 {
        self.origin + q * self.rotation * self.resolution
    }

    /// The cell containing world point `p`, if it lies on the map (cells are half-open
    /// squares [j, j+1) × [i, i+1) in grid coordinates).
    pub fn cell_at(&self, p: C64) -> Option<CellIndex> {
        let q = self.to_grid(p);
        let (col, row) = (q.re.floor(), q.im.floor());
        let inside =
            col >= 0.0 && row >= 0.0 && col < self.width as f64 && row < self.height as f64;
        inside.then(|| CellIndex::new(row as usize, col as usize))
    }

    /// The world position of the centre of cell `index`.
    pub fn cell_center(&self, index: CellIndex) -> C64 {
        self.from_grid(C64::new(index.col as f64 + 0.5, index.row as f64 + 0.5))
    }

    /// The number of cells in state `cell`.
    pub fn count(&self, cell: Cell) -> usize {
        self.cells.iter().filter(|&&c| c == cell).count()
    }

    /// The map's footprint, for messages.
    pub fn extent(&self) -> MapExtent {
        MapExtent {
            origin: self.origin,
            yaw: self.yaw,
            size: C64::new(
                self.width as f64 * self.resolution,
                self.height as f64 * self.resolution,
            ),
        }
    }

    fn flat(&self, index: CellIndex) -> usize {
        assert!(
            index.row < self.height && index.col < self.width,
            "cell ({index}) outside the {}×{} grid",
            self.width,
            self.height
        );
        index.row * self.width + index.col
    }
}

/// The rectangle a map covers: lower-left corner `origin`, sides `size` (width, height) along
/// the grid's axes, rotated by `yaw`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapExtent {
    pub origin: C64,
    pub yaw: f64,
    pub size: C64,
}

impl fmt::Display for MapExtent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (o, s) = (self.origin, self.size);
        if self.yaw == 0.0 {
            write!(
                f,
                "x from {} to {}, y from {} to {}",
                o.re,
                o.re + s.re,
                o.im,
                o.im + s.im
            )
        } else {
            write!(
                f,
                "a {} × {} rectangle with lower-left corner ({}, {}), rotated by {} rad",
                s.re, s.im, o.re, o.im, self.yaw
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn world_and_grid_coordinates_round_trip_with_yaw() {
        let g = OccupancyGrid::filled(10, 5, 0.5, C64::new(1.0, -2.0), 0.3, Cell::Free);
        let p = C64::new(2.2, -0.7);
        let back = g.from_grid(g.to_grid(p));
        assert!((back - p).norm() < 1e-12, "round trip {back} vs {p}");
        let c = CellIndex::new(3, 7);
        assert_eq!(g.cell_at(g.cell_center(c)), Some(c));
        // The origin is the lower-left corner of cell (0, 0); one step along the rotated x
        // axis is one column.
        let step = C64::from_polar(0.5, 0.3);
        let up = step * C64::i();
        let at = |x: f64, y: f64| g.cell_at(g.origin() + x * step + y * up);
        assert_eq!(at(0.5, 0.5), Some(CellIndex::new(0, 0)));
        assert_eq!(at(1.5, 0.5), Some(CellIndex::new(0, 1)));
        assert_eq!(at(1.5, 2.5), Some(CellIndex::new(2, 1)));
        assert_eq!(at(-0.5, 0.5), None);
        assert_eq!(at(0.5, 5.5), None);
    }

    #[test]
    fn outside_and_unknown_are_blocked() {
        let mut g = OccupancyGrid::filled(3, 2, 1.0, C64::new(0.0, 0.0), 0.0, Cell::Free);
        g.set(CellIndex::new(1, 2), Cell::Unknown);
        g.set(CellIndex::new(0, 0), Cell::Occupied);
        assert!(g.blocked(0, 0) && g.blocked(1, 2) && !g.blocked(0, 1));
        assert!(g.blocked(-1, 1) && g.blocked(0, 3) && g.blocked(2, 0));
        assert_eq!(g.count(Cell::Free), 4);
        assert_eq!(
            g.extent().to_string(),
            "x from 0 to 3, y from 0 to 2",
            "extent"
        );
    }
}
