//! [`ChartIndex`]: per cell of the atlas's grid, the charts whose region can hold a point of
//! the cell — so a chart lookup tests the one to three charts of the point's cell instead of
//! every chart (17–26 on the real maps).
//!
//! Built once per atlas (at build; a saved atlas carries it) from each chart's signed distance
//! to its own boundary, s(z) = +clearance inside the chart, −distance outside. s is
//! 1-Lipschitz, so for a block of cells with centre c and circumradius ρ:
//!
//! ```text
//! s(c) >  ρ + μ   every point of the block lies in the chart, more than μ from its boundary
//!                 (Cover::Whole)
//! s(c) < −ρ − μ   no point of the block lies in the chart
//! otherwise       the block is cut in two across its longer side; a single cell that is
//!                 neither is a border cell (Cover::Border)
//! ```
//!
//! starting from the chart's bounding box, so the work grows with the boundary's length in
//! cells, not with the chart's area. s is bounded from below from the boundaries' sampled
//! polylines (see `signed_distance`: only ever too small, so both conclusions stay true), and
//! the margin μ = half a cell covers the cell a point rounds to, many orders of magnitude
//! over. A chart that holds a point of a cell is therefore always among
//! the cell's candidates; the lookup then applies the exact test to the candidates only.
//! Points off the grid (where no chart reaches: the charts are traced on the grid) have no
//! cell, and callers test them against every chart, which keeps the lookup exact everywhere.
//!
//! Storage: one list number per cell (u32) into a table of distinct candidate lists (a few
//! hundred on a building: most cells share the list of the room they lie in). A saved atlas
//! stores the table and the cells' numbers (`saved_index`), so a load need not build it again.

use super::chart::Chart;
use crate::C64;
use crate::geometry::Region;
use crate::geometry::locate::NEAR_SEGMENTS;
use crate::occupancy::OccupancyGrid;
use rayon::prelude::*;
use std::collections::HashMap;
use std::time::Instant;

/// How much of a cell a candidate chart covers (saved as "whole" / "border").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cover {
    /// Every point of the cell lies in the chart, more than half a cell from its boundary.
    Whole,
    /// The chart's boundary passes within about a cell: points of the cell may lie on either
    /// side.
    Border,
}

/// A chart that may hold points of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Candidate {
    /// Index into [`super::Atlas::charts`].
    pub chart: usize,
    pub cover: Cover,
}

/// The charts that can hold points of each grid cell (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct ChartIndex {
    width: usize,
    height: usize,
    origin: C64,
    /// e^{−i·yaw} / resolution: world offset → grid coordinates, as the grid converts.
    to_grid: C64,
    /// Per cell (row-major from the bottom row, as the grid), its list in `offsets`.
    cells: Vec<u32>,
    /// List l is `entries[offsets[l]..offsets[l + 1]]`, charts in increasing order; list 0 is
    /// empty.
    offsets: Vec<u32>,
    entries: Vec<Candidate>,
    /// Signed-distance evaluations made by the build (0 for an index read from a saved atlas).
    pub evaluations: usize,
    /// Wall time of the build (or of the read, for an index read from a saved atlas).
    pub build_seconds: f64,
}

/// Two indexes are equal when they give every point the same candidates: same grid placement,
/// same cells, same lists (the build's diagnostics, `evaluations` and `build_seconds`, aside).
impl PartialEq for ChartIndex {
    fn eq(&self, other: &ChartIndex) -> bool {
        (self.width, self.height, self.origin, self.to_grid)
            == (other.width, other.height, other.origin, other.to_grid)
            && self.cells == other.cells
            && self.offsets == other.offsets
            && self.entries == other.entries
    }
}

impl ChartIndex {
    /// The index of `charts` over the cells of `grid` (charts classified in parallel).
    pub fn build(grid: &OccupancyGrid, charts: &[Chart]) -> ChartIndex {
        let t0 = Instant::now();
        let width = grid.width();
        let mut index = ChartIndex::empty(grid);
        let blocks: Vec<(Vec<Block>, usize)> = charts
            .par_iter()
            .map(|chart| classify(grid, chart.region()))
            .collect();
        // Each cell's list grows by one chart at a time, charts in increasing order; the lists
        // are interned, and the step (list, candidate) → list is remembered.
        let mut lists: Vec<Vec<Candidate>> = vec![Vec::new()];
        let mut known: HashMap<Vec<Candidate>, u32> = HashMap::from([(Vec::new(), 0)]);
        let mut steps: HashMap<(u32, Candidate), u32> = HashMap::new();
        for (chart, (blocks, evaluations)) in blocks.into_iter().enumerate() {
            index.evaluations += evaluations;
            for block in blocks {
                let candidate = Candidate {
                    chart,
                    cover: block.cover,
                };
                for row in block.rows.0..block.rows.1 {
                    for col in block.cols.0..block.cols.1 {
                        let cell = &mut index.cells[row * width + col];
                        let current = *cell;
                        *cell = *steps.entry((current, candidate)).or_insert_with(|| {
                            let mut list = lists[current as usize].clone();
                            list.push(candidate);
                            let next = lists.len() as u32;
                            *known.entry(list.clone()).or_insert_with(|| {
                                lists.push(list);
                                next
                            })
                        });
                    }
                }
            }
        }
        index.push_lists(&lists[1..]);
        index.build_seconds = t0.elapsed().as_secs_f64();
        index
    }

    /// The index of `grid` with per cell its list number `cells[k]` into `lists` (list 0
    /// empty, as every list's charts in increasing order): an index as a saved atlas stores it,
    /// checked by the caller.
    pub(super) fn from_lists(
        grid: &OccupancyGrid,
        lists: &[Vec<Candidate>],
        cells: Vec<u32>,
    ) -> ChartIndex {
        assert!(
            cells.len() == grid.width() * grid.height(),
            "{} cell lists for a {}×{} grid",
            cells.len(),
            grid.width(),
            grid.height()
        );
        assert!(
            lists.first().is_some_and(Vec::is_empty),
            "list 0 must be the empty list"
        );
        let mut index = ChartIndex::empty(grid);
        index.cells = cells;
        index.push_lists(&lists[1..]);
        index
    }

    /// Every cell on the empty list 0.
    fn empty(grid: &OccupancyGrid) -> ChartIndex {
        let (width, height) = (grid.width(), grid.height());
        ChartIndex {
            width,
            height,
            origin: grid.origin(),
            to_grid: C64::from_polar(1.0, grid.yaw()).conj() / grid.resolution(),
            cells: vec![0; width * height],
            offsets: vec![0, 0],
            entries: Vec::new(),
            evaluations: 0,
            build_seconds: 0.0,
        }
    }

    /// Appends `lists` as lists 1, 2, … after the empty list 0.
    fn push_lists(&mut self, lists: &[Vec<Candidate>]) {
        for list in lists {
            self.entries.extend_from_slice(list);
            self.offsets.push(self.entries.len() as u32);
        }
    }

    /// Per cell (row-major from the bottom row), its list number into [`ChartIndex::list`].
    pub(super) fn cell_lists(&self) -> &[u32] {
        &self.cells
    }

    /// List `l`'s candidates (`l` < [`ChartIndex::lists`]; list 0 is empty).
    #[inline]
    pub(super) fn list(&self, l: usize) -> &[Candidate] {
        &self.entries[self.offsets[l] as usize..self.offsets[l + 1] as usize]
    }

    /// The candidates of the cell holding `z` (every chart holding `z` is among them, in
    /// increasing chart order), or `None` for a point off the grid (or not finite).
    #[inline]
    pub fn candidates(&self, z: C64) -> Option<&[Candidate]> {
        let q = (z - self.origin) * self.to_grid;
        let (col, row) = (q.re.floor(), q.im.floor());
        // Written so that NaN fails every comparison.
        if !(col >= 0.0 && row >= 0.0 && col < self.width as f64 && row < self.height as f64) {
            return None;
        }
        Some(self.list(self.cells[row as usize * self.width + col as usize] as usize))
    }

    /// How chart `chart` covers the cell of `z`: `None` if it holds no point of that cell;
    /// `Some(None)` off the grid (the index cannot tell).
    #[inline]
    pub fn cover(&self, z: C64, chart: usize) -> Option<Option<Cover>> {
        match self.candidates(z) {
            None => Some(None),
            Some(list) => list
                .iter()
                .find(|c| c.chart == chart)
                .map(|c| Some(c.cover)),
        }
    }

    /// The number of distinct candidate lists (the empty one included).
    pub fn lists(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The largest number of candidates of any cell.
    pub fn max_candidates(&self) -> usize {
        self.offsets
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }
}

/// A rectangle of cells, rows and columns half-open, with how the chart covers it.
struct Block {
    rows: (usize, usize),
    cols: (usize, usize),
    cover: Cover,
}

/// The blocks of `grid`'s cells that `region` covers, and the distance evaluations made.
fn classify(grid: &OccupancyGrid, region: &Region) -> (Vec<Block>, usize) {
    let bb = region.bounding_box();
    let corners = [
        bb.min,
        bb.max,
        C64::new(bb.min.re, bb.max.im),
        C64::new(bb.max.re, bb.min.im),
    ]
    .map(|z| grid.to_grid(z));
    // One cell beyond the box on every side (the box is the sampled polyline's).
    let span = |lo: f64, hi: f64, n: usize| {
        let lo = (lo.floor() - 1.0).max(0.0) as usize;
        let hi = ((hi.floor() + 2.0).max(0.0) as usize).min(n);
        (lo.min(hi), hi)
    };
    let cols = span(
        corners.iter().map(|q| q.re).fold(f64::INFINITY, f64::min),
        corners
            .iter()
            .map(|q| q.re)
            .fold(f64::NEG_INFINITY, f64::max),
        grid.width(),
    );
    let rows = span(
        corners.iter().map(|q| q.im).fold(f64::INFINITY, f64::min),
        corners
            .iter()
            .map(|q| q.im)
            .fold(f64::NEG_INFINITY, f64::max),
        grid.height(),
    );
    let mut out = Vec::new();
    let mut evaluations = 0;
    let mut todo = vec![(rows, cols)];
    let res = grid.resolution();
    let margin = 0.5 * res;
    while let Some((rows, cols)) = todo.pop() {
        let (nr, nc) = (rows.1 - rows.0, cols.1 - cols.0);
        if nr == 0 || nc == 0 {
            continue;
        }
        let centre = grid.from_grid(C64::new(
            0.5 * (cols.0 + cols.1) as f64,
            0.5 * (rows.0 + rows.1) as f64,
        ));
        let reach = 0.5 * res * (nr as f64).hypot(nc as f64) + margin;
        evaluations += 1;
        let s = signed_distance(region, centre);
        if s > reach {
            out.push(Block {
                rows,
                cols,
                cover: Cover::Whole,
            });
        } else if s < -reach {
            // No point of the block lies in the chart.
        } else if nr == 1 && nc == 1 {
            out.push(Block {
                rows,
                cols,
                cover: Cover::Border,
            });
        } else if nr >= nc {
            let mid = rows.0 + nr / 2;
            todo.push(((rows.0, mid), cols));
            todo.push(((mid, rows.1), cols));
        } else {
            let mid = cols.0 + nc / 2;
            todo.push((rows, (cols.0, mid)));
            todo.push((rows, (mid, cols.1)));
        }
    }
    (out, evaluations)
}

/// A lower bound of the distance from `z` to `region`'s boundary, positive inside, negative
/// outside, 0 where the side is not certain. From the boundaries' sampled polylines (exact
/// distances to the chords, boundaries whose box is further than the nearest found skipped):
/// every arc lies within its chord's sag bound, so the polyline distance less the largest sag
/// bounds the curve's from below; the side comes from the polylines' winding numbers, which
/// agree with the curves' further than [`NEAR_SEGMENTS`] segments from them (as
/// [`Region::locate`] decides far from a boundary). Far cheaper than the Newton-refined
/// nearest points, and only ever too small.
fn signed_distance(region: &Region, z: C64) -> f64 {
    let n = region.boundary_count();
    let mut best = f64::INFINITY;
    let (mut sag, mut near) = (0.0f64, 0.0f64);
    for i in 0..n {
        let poly = region.polyline_at(i);
        sag = sag.max(poly.max_sag());
        near = near.max(NEAR_SEGMENTS * poly.max_segment);
        if poly.bbox.distance(z) < best {
            best = best.min(poly.distance(z));
        }
    }
    if !(best > near && best > sag) {
        return 0.0;
    }
    // Inside the outer boundary and outside every obstacle.
    let inside = (0..n).all(|i| (region.polyline_at(i).winding(z) != 0) == (i == 0));
    if inside { best - sag } else { sag - best }
}
