//! The shortest collision-free path between two points of a region, on a fine grid: the yardstick
//! for a navigation run's path length.
//!
//! 1. The region is rasterised ([`super::rasterize`]): a cell is free only if no boundary
//!    passes through it and its centre is in the workspace, so the union of free cells lies in
//!    the open workspace.
//! 2. Dijkstra over the free cells with 16-neighbour moves (the 8 king moves and the 8 knight
//!    moves (±1, ±2), (±2, ±1)); a knight move also needs the two cells its segment crosses
//!    free. Each move's segment then lies in free cells. The 16-neighbour metric overestimates
//!    a Euclidean length by at most 2.7 % (the worst direction between two move directions).
//! 3. The cell path is pulled taut: from each anchor, the farthest later path cell that is in
//!    line of sight (the segment sampled every 1/8 cell, every sample in a free cell) becomes
//!    the next anchor. This removes the metric's zig-zag, leaving an error of about a cell.
//!
//! The result is the length of a real collision-free polyline (start → cell centres → goal),
//! so it bounds the true shortest length from above, within a few cells of it; the start and
//! the goal are joined to the nearest free cell centre by a straight segment.

use super::OccupancyGrid;
use super::raster::rasterize;
use crate::C64;
use crate::geometry::Region;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A shortest path found on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct ShortestPath {
    /// The length of [`Self::points`] (workspace units).
    pub length: f64,
    /// The polyline from the start to the goal.
    pub points: Vec<C64>,
    /// The grid cell size used.
    pub resolution: f64,
}

#[derive(Clone, Copy, PartialEq)]
struct Entry {
    cost: f64,
    cell: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.cost.total_cmp(&self.cost)
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The 16 moves (Δcol, Δrow).
const MOVES: [(isize, isize); 16] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
    (2, 1),
    (2, -1),
    (-2, 1),
    (-2, -1),
    (1, 2),
    (1, -2),
    (-1, 2),
    (-1, -2),
];

/// The shortest path from `start` to `goal` in `region` on a grid of cell size `resolution`;
/// `None` if no free cell lies within 3 cells of the start or the goal, or they are not
/// connected through free cells.
pub fn shortest_path(
    region: &Region,
    start: C64,
    goal: C64,
    resolution: f64,
) -> Option<ShortestPath> {
    let grid = rasterize(region, resolution);
    shortest_on_grid(&grid, start, goal)
}

/// [`shortest_path`] on an already rasterised grid (blocked cells are obstacles).
pub fn shortest_on_grid(grid: &OccupancyGrid, start: C64, goal: C64) -> Option<ShortestPath> {
    let (w, h) = (grid.width() as isize, grid.height() as isize);
    let free = |col: isize, row: isize| !grid.blocked(row, col);
    let s = nearest_free(grid, start)?;
    let t = nearest_free(grid, goal)?;
    let n = grid.width() * grid.height();
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let index = |c: isize, r: isize| (r * w + c) as usize;
    let mut heap = BinaryHeap::new();
    dist[index(s.0, s.1)] = 0.0;
    heap.push(Entry {
        cost: 0.0,
        cell: index(s.0, s.1),
    });
    let target = index(t.0, t.1);
    while let Some(Entry { cost, cell }) = heap.pop() {
        if cost > dist[cell] {
            continue;
        }
        if cell == target {
            break;
        }
        let (c, r) = ((cell as isize) % w, (cell as isize) / w);
        for &(dc, dr) in &MOVES {
            let (nc, nr) = (c + dc, r + dr);
            if nc < 0 || nr < 0 || nc >= w || nr >= h || !free(nc, nr) {
                continue;
            }
            // King diagonals cross only the corner; knight moves cross two cells.
            let clear = match (dc.abs(), dr.abs()) {
                (2, 1) => free(c + dc / 2, r) && free(c + dc / 2, r + dr),
                (1, 2) => free(c, r + dr / 2) && free(c + dc, r + dr / 2),
                (1, 1) => free(c + dc, r) && free(c, r + dr),
                _ => true,
            };
            if !clear {
                continue;
            }
            let next = index(nc, nr);
            let cand = cost + ((dc * dc + dr * dr) as f64).sqrt();
            if cand < dist[next] {
                dist[next] = cand;
                prev[next] = cell;
                heap.push(Entry {
                    cost: cand,
                    cell: next,
                });
            }
        }
    }
    if !dist[target].is_finite() {
        return None;
    }
    let mut cells = vec![target];
    while let Some(&last) = cells.last() {
        if prev[last] == usize::MAX {
            break;
        }
        cells.push(prev[last]);
    }
    cells.reverse();
    let centre = |cell: usize| {
        C64::new(
            (cell % grid.width()) as f64 + 0.5,
            (cell / grid.width()) as f64 + 0.5,
        )
    };
    let path: Vec<C64> = cells.iter().map(|&c| centre(c)).collect();
    // Pull taut (grid coordinates).
    let mut anchors = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = i + 1;
        while j + 1 < path.len() && sight(grid, path[i], path[j + 1]) {
            j += 1;
        }
        anchors.push(path[j]);
        i = j;
    }
    let mut points = vec![start];
    points.extend(anchors.iter().map(|&q| grid.from_grid(q)));
    points.push(goal);
    let length = points.windows(2).map(|p| (p[1] - p[0]).norm()).sum();
    Some(ShortestPath {
        length,
        points,
        resolution: grid.resolution(),
    })
}

/// The free cell (col, row) whose centre is nearest to `p`, within 3 cells.
fn nearest_free(grid: &OccupancyGrid, p: C64) -> Option<(isize, isize)> {
    let q = grid.to_grid(p);
    let (c0, r0) = (q.re.floor() as isize, q.im.floor() as isize);
    let mut best: Option<((isize, isize), f64)> = None;
    for dr in -3..=3 {
        for dc in -3..=3 {
            let (c, r) = (c0 + dc, r0 + dr);
            if grid.blocked(r, c) {
                continue;
            }
            let d = (C64::new(c as f64 + 0.5, r as f64 + 0.5) - q).norm();
            if best.is_none_or(|b| d < b.1) {
                best = Some(((c, r), d));
            }
        }
    }
    best.map(|b| b.0)
}

/// Whether the segment a → b (grid coordinates) stays in free cells (sampled every 1/8 cell).
fn sight(grid: &OccupancyGrid, a: C64, b: C64) -> bool {
    let steps = ((b - a).norm() * 8.0).ceil().max(1.0) as usize;
    (0..=steps).all(|k| {
        let p = a + (b - a) * (k as f64 / steps as f64);
        !grid.blocked(p.im.floor() as isize, p.re.floor() as isize)
    })
}
