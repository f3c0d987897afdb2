//! Speck removal: tiny isolated blocked blobs (sensor noise) become free.
//!
//! The blocked cells (occupied or unknown) are split into 8-connected components by flood
//! fill in scan order. A component with fewer than `min_speck_cells` cells that does not touch
//! the image border is set free; components on the border are kept whatever their size, since
//! they may be the visible part of something outside the map. 8-connectivity for blocked cells
//! pairs with 4-connectivity for free space everywhere in [`crate::occupancy`]: a diagonal
//! chain of blocked cells is one wall, and free space does not leak through it.
//!
//! This is a judgement about the map, not a numerical approximation: a real obstacle thinner
//! than the threshold (a chair leg at 5 cm resolution is 1–2 cells) is removed too, so set
//! `min_speck_cells = 0` for maps whose small blobs are real.

use super::{Cell, CellIndex, OccupancyGrid};

/// Components of fewer blocked cells than this are noise: one or two laser hits, or a 2×2
/// blob at most 3 cells of which were hit. 4 cells are a 10 cm square at the usual 5 cm
/// resolution, about the smallest obstacle a robot's map reliably shows.
pub const DEFAULT_MIN_SPECK_CELLS: usize = 4;

/// What speck removal changed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SpeckRemoval {
    /// The removed components, each as its first cell in scan order (bottom row first) and
    /// its size.
    pub specks: Vec<(CellIndex, usize)>,
}

impl SpeckRemoval {
    /// The number of cells set free.
    pub fn cells(&self) -> usize {
        self.specks.iter().map(|&(_, n)| n).sum()
    }
}

/// Sets free every 8-connected blocked component of fewer than `min_speck_cells` cells that
/// does not touch the image border, and reports what it removed. Deterministic: components
/// are found in scan order.
pub fn remove_specks(grid: &mut OccupancyGrid, min_speck_cells: usize) -> SpeckRemoval {
    let (w, h) = (grid.width(), grid.height());
    let mut removal = SpeckRemoval::default();
    if min_speck_cells <= 1 {
        return removal;
    }
    let mut seen = vec![false; w * h];
    let mut stack = Vec::new();
    let mut component = Vec::new();
    for start in 0..w * h {
        if seen[start] || !grid.cells()[start].is_blocked() {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        component.clear();
        let mut on_border = false;
        while let Some(k) = stack.pop() {
            component.push(k);
            let (row, col) = (k / w, k % w);
            on_border |= row == 0 || col == 0 || row == h - 1 || col == w - 1;
            for dr in -1isize..=1 {
                for dc in -1isize..=1 {
                    let (r, c) = (row as isize + dr, col as isize + dc);
                    if r < 0 || c < 0 || r as usize >= h || c as usize >= w {
                        continue;
                    }
                    let n = r as usize * w + c as usize;
                    if !seen[n] && grid.cells()[n].is_blocked() {
                        seen[n] = true;
                        stack.push(n);
                    }
                }
            }
        }
        if !on_border && component.len() < min_speck_cells {
            for &k in &component {
                grid.set(CellIndex::new(k / w, k % w), Cell::Free);
            }
            removal
                .specks
                .push((CellIndex::new(start / w, start % w), component.len()));
        }
    }
    removal
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::C64;

    fn grid(rows: &[&str]) -> OccupancyGrid {
        // Rows given top first, as in an image.
        let h = rows.len();
        let w = rows[0].len();
        let cells = rows
            .iter()
            .rev()
            .flat_map(|r| {
                r.chars().map(|c| match c {
                    '#' => Cell::Occupied,
                    '?' => Cell::Unknown,
                    _ => Cell::Free,
                })
            })
            .collect();
        OccupancyGrid::new(w, h, 1.0, C64::new(0.0, 0.0), 0.0, cells)
    }

    #[test]
    fn small_inner_blobs_go_border_blobs_and_large_ones_stay() {
        let mut g = grid(&[
            "#.......", //
            "..#.....", //
            "...?..##", //
            "......##", //
            "........", //
        ]);
        let removal = remove_specks(&mut g, 4);
        // The diagonal pair (#, ?) is one 8-connected speck of 2; the corner cell touches the
        // border; the 2×2 block has 4 cells and also touches the border.
        assert_eq!(
            removal.specks,
            vec![(CellIndex::new(2, 3), 2)],
            "{removal:?}"
        );
        assert_eq!(g.count(Cell::Occupied), 5);
        assert_eq!(g.count(Cell::Unknown), 0);
        let mut g = grid(&["......", ".##...", ".##...", "......"]);
        assert!(
            remove_specks(&mut g, 4).specks.is_empty(),
            "a 2×2 block stays"
        );
        assert!(
            remove_specks(&mut g, 5).cells() == 4,
            "but not with threshold 5"
        );
    }
}
