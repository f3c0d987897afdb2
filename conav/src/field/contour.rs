//! Contour lines of a sampled scalar field by marching squares, with NaN masking.
//!
//! Each grid cell whose four corner values are finite is classified by which corners are
//! ≥ the level; the level set crosses the cell edges whose end values straddle it, at the
//! linearly interpolated point. Saddle cells (two opposite corners above) are resolved by the
//! cell-centre average, the asymptotic-decider's usual cheap stand-in. Cells with a NaN corner
//! produce nothing, so lines end at the edge of the data instead of running along it.
//! Segments are joined into polylines through the edges they share (each crossed edge belongs
//! to at most two cells), giving open lines (ending on the grid border or the mask) and closed
//! loops.
//!
//! Accuracy: the crossing points are exact for a field linear along cell edges; for a smooth
//! field the error is O(h²) in the grid spacing h.
//!
//! Reference: W. E. Lorensen and H. E. Cline, "Marching cubes", SIGGRAPH 1987 (the 2-D case).

use super::ScalarGrid;
use crate::C64;
use std::collections::HashMap;

/// Whether a polyline returns to its start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Closure {
    /// The last point is joined back to the first.
    Closed,
    /// The line has two ends.
    Open,
}

/// One connected piece of the level set {f = level}.
#[derive(Clone, Debug, PartialEq)]
pub struct ContourLine {
    pub level: f64,
    /// The vertices in order; a closed line does not repeat its first vertex.
    pub points: Vec<C64>,
    pub closure: Closure,
}

/// Cell edges: bottom, right, top, left.
const B: u8 = 0;
const R: u8 = 1;
const T: u8 = 2;
const L: u8 = 3;

/// The contour lines of `grid` at `level`. A non-finite level gives no lines.
pub fn contour_lines(grid: &ScalarGrid, level: f64) -> Vec<ContourLine> {
    if !level.is_finite() {
        return Vec::new();
    }
    let segments = cell_segments(grid, level);
    join(grid, level, &segments)
}

/// The contour lines of `grid` at each of `levels`, in the order of `levels`.
pub fn contour_lines_at(grid: &ScalarGrid, levels: &[f64]) -> Vec<ContourLine> {
    levels
        .iter()
        .flat_map(|&level| contour_lines(grid, level))
        .collect()
}

/// Edge identifiers: the horizontal edge from node (i, j) to (i+1, j) is 2(j·nx + i), the
/// vertical edge from (i, j) to (i, j+1) is 2(j·nx + i) + 1.
fn edge_id(grid: &ScalarGrid, i: usize, j: usize, side: u8) -> usize {
    let nx = grid.nx();
    match side {
        B => 2 * (j * nx + i),
        R => 2 * (j * nx + i + 1) + 1,
        T => 2 * ((j + 1) * nx + i),
        _ => 2 * (j * nx + i) + 1,
    }
}

/// Where the level set crosses edge `e` (whose end values straddle `level`).
fn edge_point(grid: &ScalarGrid, e: usize, level: f64) -> C64 {
    let node = e / 2;
    let (i, j) = (node % grid.nx(), node / grid.nx());
    let (i1, j1) = if e.is_multiple_of(2) {
        (i + 1, j)
    } else {
        (i, j + 1)
    };
    let (a, b) = (grid.value(i, j), grid.value(i1, j1));
    let t = ((level - a) / (b - a)).clamp(0.0, 1.0);
    let (pa, pb) = (grid.point(i, j), grid.point(i1, j1));
    pa + (pb - pa) * t
}

/// All cell segments of the level set, as pairs of crossed edge ids.
fn cell_segments(grid: &ScalarGrid, level: f64) -> Vec<[usize; 2]> {
    let mut segments = Vec::new();
    for j in 0..grid.ny() - 1 {
        for i in 0..grid.nx() - 1 {
            let v = [
                grid.value(i, j),
                grid.value(i + 1, j),
                grid.value(i + 1, j + 1),
                grid.value(i, j + 1),
            ];
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let case = v
                .iter()
                .enumerate()
                .fold(0u8, |c, (k, &x)| c | (((x >= level) as u8) << k));
            let center_above = || v.iter().sum::<f64>() / 4.0 >= level;
            // Corner k ∈ {0: (i,j), 1: (i+1,j), 2: (i+1,j+1), 3: (i,j+1)}; each pair of
            // sides below cuts off the corner between them.
            let pairs: &[[u8; 2]] = match case {
                0 | 15 => &[],
                1 | 14 => &[[L, B]],
                2 | 13 => &[[B, R]],
                4 | 11 => &[[R, T]],
                8 | 7 => &[[T, L]],
                3 | 12 => &[[L, R]],
                6 | 9 => &[[B, T]],
                // Corners 0 and 2 above: if the centre is above they are connected and the
                // lines cut off corners 1 and 3, else they cut off corners 0 and 2.
                5 if center_above() => &[[B, R], [T, L]],
                5 => &[[L, B], [R, T]],
                // Corners 1 and 3 above.
                10 if center_above() => &[[L, B], [R, T]],
                _ => &[[B, R], [T, L]],
            };
            for &[s0, s1] in pairs {
                segments.push([edge_id(grid, i, j, s0), edge_id(grid, i, j, s1)]);
            }
        }
    }
    segments
}

/// Joins segments sharing an edge into polylines: first the open ones from their free ends,
/// then the closed loops.
fn join(grid: &ScalarGrid, level: f64, segments: &[[usize; 2]]) -> Vec<ContourLine> {
    const NONE: usize = usize::MAX;
    let mut by_edge: HashMap<usize, [usize; 2]> = HashMap::with_capacity(segments.len() * 2);
    for (s, seg) in segments.iter().enumerate() {
        for &e in seg {
            let slot = by_edge.entry(e).or_insert([NONE, NONE]);
            if slot[0] == NONE {
                slot[0] = s;
            } else {
                slot[1] = s;
            }
        }
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();

    // Walk from edge `start` through segment `s`, marking segments used; returns the edges.
    let walk = |start: usize, mut s: usize, used: &mut Vec<bool>| {
        let mut edges = vec![start];
        let mut e = start;
        loop {
            used[s] = true;
            let seg = segments[s];
            e = if seg[0] == e { seg[1] } else { seg[0] };
            edges.push(e);
            let slots = by_edge[&e];
            let next = if slots[0] == s { slots[1] } else { slots[0] };
            if next == NONE || used[next] {
                return edges;
            }
            s = next;
        }
    };

    // Open lines start at an edge used by one segment only.
    let mut ends: Vec<(usize, usize)> = by_edge
        .iter()
        .filter(|(_, slots)| slots[1] == NONE)
        .map(|(&e, slots)| (e, slots[0]))
        .collect();
    ends.sort_unstable(); // deterministic output regardless of hashing
    for (e, s) in ends {
        if !used[s] {
            let edges = walk(e, s, &mut used);
            lines.push(line(grid, level, &edges, Closure::Open));
        }
    }
    for s in 0..segments.len() {
        if !used[s] {
            let mut edges = walk(segments[s][0], s, &mut used);
            edges.pop(); // the loop returns to its first edge
            lines.push(line(grid, level, &edges, Closure::Closed));
        }
    }
    lines
}

fn line(grid: &ScalarGrid, level: f64, edges: &[usize], closure: Closure) -> ContourLine {
    ContourLine {
        level,
        points: edges.iter().map(|&e| edge_point(grid, e, level)).collect(),
        closure,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(nx: usize, ny: usize, f: impl Fn(f64, f64) -> f64) -> ScalarGrid {
        let values = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (i, j)))
            .map(|(i, j)| f(i as f64, j as f64))
            .collect();
        ScalarGrid::new(C64::new(0.0, 0.0), 1.0, 1.0, nx, ny, values)
    }

    #[test]
    fn a_plane_gives_one_straight_open_line() {
        let g = grid(5, 4, |x, _| x);
        let lines = contour_lines(&g, 1.5);
        assert_eq!(lines.len(), 1, "lines {lines:?}");
        assert_eq!(lines[0].closure, Closure::Open);
        assert_eq!(lines[0].points.len(), 4);
        assert!(lines[0].points.iter().all(|p| (p.re - 1.5).abs() < 1e-12));
    }

    #[test]
    fn nan_cells_end_lines_and_draw_no_mask_edge() {
        // x − 1.5 with column 3 masked: the line x = 1.5 survives; no line along the mask.
        let g = grid(6, 4, |x, _| if x == 3.0 { f64::NAN } else { x });
        let lines = contour_lines(&g, 1.5);
        assert_eq!(lines.len(), 1, "lines {lines:?}");
        let lines = contour_lines(&g, 4.5);
        assert_eq!(lines.len(), 1, "lines {lines:?}");
        assert!(lines[0].points.iter().all(|p| (p.re - 4.5).abs() < 1e-12));
        // Level 2.5 would cross only masked cells.
        assert!(contour_lines(&g, 2.5).is_empty());
    }

    #[test]
    fn a_saddle_cell_gives_two_segments() {
        let g = ScalarGrid::new(C64::new(0.0, 0.0), 1.0, 1.0, 2, 2, vec![1.0, 0.0, 0.0, 1.0]);
        assert_eq!(contour_lines(&g, 0.5).len(), 2);
    }
}
