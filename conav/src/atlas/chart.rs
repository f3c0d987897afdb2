//! Charts: each piece of the decomposition dilated into its neighbours (a vestibule through
//! every door), its workspace traced by today's grid pipeline on a masked copy of the map, and
//! its own conformal map — all charts built in parallel.
//!
//! Masking: the chart's mask is every free cell within geodesic distance δ of the piece (through
//! free cells only, so a thin wall is never crossed), δ = r + overlap·s_max + 2·res with s_max
//! the largest clearance of the piece's doors. Every free cell outside the mask is blocked and
//! the copy goes through [`grid_workspace`]: the virtual boundaries come out as smooth curves
//! like every other boundary, and keep the robot radius from the real obstacles and from the
//! mask's edge, checked the same way. Neighbouring charts therefore overlap in a band about
//! 2·overlap·s long across each door. A decomposition of one piece is served by one chart built
//! from the unmasked map: exactly today's path.

use super::AtlasError;
use super::decompose::{Decomposition, multi_source};
use crate::C64;
use crate::conformal::{ConformalMap, KoebeParams, Termination};
use crate::geometry::Region;
use crate::occupancy::{
    Cell, CellIndex, DEFAULT_SMOOTHING_CELLS, GridParams, OccupancyGrid, grid_workspace,
};
use crate::transform::{Location, Transformation};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering as AtomicOrdering};
use std::time::Instant;

/// What the build of one chart found.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartReport {
    pub termination: Termination,
    pub sweeps: usize,
    /// The smallest change per sweep reached.
    pub best_change: f64,
    /// Nodes per boundary, outer first.
    pub nodes: Vec<usize>,
    /// The piece's aspect, and its crowding estimate e^{−π·cost} ([`super::decompose`], step 3;
    /// NaN for a piece made by [`Decomposition::split`]).
    pub aspect: f64,
    pub crowding_estimate: f64,
    /// Measured crowding: min |T′| over the piece's cells in the chart over |T′(centre)|.
    pub crowding: f64,
    /// The clearance the traced boundaries keep from the blocked cells.
    pub clearance: f64,
    pub build_seconds: f64,
}

impl ChartReport {
    /// The report of a chart whose map is `map` (termination, sweeps, best change and nodes
    /// from the map's own report) and whose piece has the given facts.
    pub fn new(
        map: &ConformalMap,
        aspect: f64,
        crowding_estimate: f64,
        crowding: f64,
        clearance: f64,
        build_seconds: f64,
    ) -> ChartReport {
        let r = map.report();
        ChartReport {
            termination: r.termination,
            sweeps: r.sweeps,
            best_change: r.best_change(),
            nodes: r.nodes.clone(),
            aspect,
            crowding_estimate,
            crowding,
            clearance,
            build_seconds,
        }
    }
}

/// One chart: a region, its map and where it came from.
#[derive(Clone, Debug)]
pub struct Chart {
    /// The piece of the decomposition at its core.
    pub piece: usize,
    /// T(center) = 0.
    pub center: C64,
    pub map: ConformalMap,
    pub report: ChartReport,
}

impl Chart {
    pub fn region(&self) -> &Region {
        self.map.region()
    }

    /// Whether `z` lies in the open chart, and its smallest clearance from the chart's
    /// boundaries (0 outside).
    pub fn clearance(&self, z: C64) -> f64 {
        let region = self.region();
        if !region.bounding_box().contains(z) || region.locate(z) != Location::Inside {
            return 0.0;
        }
        let mut out = Vec::new();
        region.clearances(z, &mut out);
        out.into_iter().fold(f64::INFINITY, f64::min)
    }
}

/// Options of the chart builds.
#[derive(Clone, Debug)]
pub struct ChartParams {
    /// Overlap depth through each door, in units of the door's clearance.
    pub overlap: f64,
    pub grid: GridParams,
    pub koebe: KoebeParams,
    /// The most nodes a boundary of a chart may get (of an atlas of more than one piece): a
    /// piece that needs more is cut in two ([`super::Atlas::build`]).
    pub max_nodes: usize,
}

/// Default [`ChartParams::max_nodes`]. Why: every chart that converged on the real maps had at
/// most 2048 nodes per boundary; a chart refined to 4096 (nav2 warehouse piece 11: 36 s,
/// 810 MB peak) stagnated there too, and its two halves built in 2.2 s and 3.4 s.
pub const DEFAULT_CHART_MAX_NODES: usize = 2048;

impl Default for ChartParams {
    fn default() -> Self {
        ChartParams {
            overlap: 1.0,
            grid: GridParams::default(),
            koebe: KoebeParams::default(),
            max_nodes: DEFAULT_CHART_MAX_NODES,
        }
    }
}

/// The masked map of chart `i` (every free cell further than δ from piece `i` blocked),
/// cropped to the mask's bounding box plus [`CROP_MARGIN`] cells.
pub fn chart_grid(
    grid: &OccupancyGrid,
    decomposition: &Decomposition,
    i: usize,
    overlap: f64,
) -> OccupancyGrid {
    let (w, h, res) = (grid.width(), grid.height(), grid.resolution());
    let s_max = decomposition
        .doors
        .iter()
        .filter(|d| d.a == i || d.b == i)
        .map(|d| d.clearance)
        .fold(0.0, f64::max);
    let delta = (decomposition.robot_radius + overlap * s_max + 2.0 * res) / res;
    let sources: Vec<usize> = (0..w * h)
        .filter(|&k| decomposition.labels[k] == Some(i as u32))
        .collect();
    let free = |k: usize| !grid.cells()[k].is_blocked();
    let dist = multi_source(&free, w, h, &sources, delta);
    let mut masked = grid.clone();
    let (mut r0, mut r1, mut c0, mut c1) = (h, 0, w, 0);
    for (k, dk) in dist.iter().enumerate() {
        if free(k) {
            if dk.is_finite() {
                let (r, c) = (k / w, k % w);
                (r0, r1, c0, c1) = (r0.min(r), r1.max(r), c0.min(c), c1.max(c));
            } else {
                masked.set(CellIndex::new(k / w, k % w), Cell::Occupied);
            }
        }
    }
    if r0 > r1 {
        return masked;
    }
    // Cropped to the mask with a margin of blocked cells (everything beyond is blocked
    // anyway), so that tracing a chart costs what the chart's size needs, not the map's.
    let m = CROP_MARGIN;
    masked.crop(
        r0.saturating_sub(m)..(r1 + m + 1).min(h),
        c0.saturating_sub(m)..(c1 + m + 1).min(w),
    )
}

/// Smallest default smoothing width of a chart's boundaries (metres; a single chart keeps
/// today's [`DEFAULT_SMOOTHING_CELLS`] cells). Why: the node count of a boundary is about
/// 3.4·perimeter/σ, so on fine maps (3 cm cells: σ = 12 cm) four cells cost far more nodes than
/// the rooms and aisles need; 0.2 m is four cells of the common 5 cm map.
pub const MIN_CHART_SMOOTHING: f64 = 0.2;

/// Blocked cells kept around a chart's mask when it is cropped.
const CROP_MARGIN: usize = 3;

/// Builds the charts of `decomposition` on `grid` (in parallel) — every piece's, or those of
/// `only` — each one's result in piece order (in the order of `only`).
///
/// The pieces are handed to the threads largest first (longest-processing-time order: one
/// large chart takes most of a build, and started last it would run alone at the end).
pub fn build_charts(
    grid: &OccupancyGrid,
    decomposition: &Decomposition,
    params: &ChartParams,
    only: Option<&[usize]>,
) -> Vec<Result<Chart, AtlasError>> {
    let which: Vec<usize> = match only {
        Some(list) => list.to_vec(),
        None => (0..decomposition.pieces.len()).collect(),
    };
    let mut order: Vec<usize> = (0..which.len()).collect();
    order.sort_by_key(|&k| std::cmp::Reverse(decomposition.pieces[which[k]].cells));
    let slots: Vec<Mutex<Option<Result<Chart, AtlasError>>>> =
        which.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    rayon::scope(|scope| {
        for _ in 0..rayon::current_num_threads().min(which.len()) {
            scope.spawn(|_| {
                while let Some(&k) = order.get(next.fetch_add(1, AtomicOrdering::Relaxed)) {
                    let built = build_chart(grid, decomposition, params, which[k]);
                    *slots[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(built);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|slot| {
            slot.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every piece was taken by a thread")
        })
        .collect()
}

/// Builds the chart of piece `i` of `decomposition` on `grid`.
fn build_chart(
    grid: &OccupancyGrid,
    decomposition: &Decomposition,
    params: &ChartParams,
    i: usize,
) -> Result<Chart, AtlasError> {
    let single = decomposition.pieces.len() == 1;
    let res = grid.resolution();
    let t0 = Instant::now();
    let piece = &decomposition.pieces[i];
    // The trace is at level r + res/2: a piece whose best cell is not clearly above
    // it holds no robot position worth a chart.
    let peak = piece.peak_clearance - std::f64::consts::FRAC_1_SQRT_2 * res;
    if !single && peak < decomposition.robot_radius + res {
        return Err(AtlasError::ChartWorkspace {
            chart: i,
            message: format!(
                "too small for the robot: clearance {peak:.3} at its best cell ({:.3}, {:.3})",
                piece.peak.re, piece.peak.im
            ),
        });
    }
    let masked;
    let chart_grid = if single {
        grid
    } else {
        masked = chart_grid(grid, decomposition, i, params.overlap);
        &masked
    };
    let seeds = [(format!("chart {i} centre"), piece.peak)];
    let mut grid_params = params.grid;
    if !single && grid_params.smoothing.is_none() {
        grid_params.smoothing = Some((DEFAULT_SMOOTHING_CELLS * res).max(MIN_CHART_SMOOTHING));
    }
    let space = grid_workspace(chart_grid, decomposition.robot_radius, &seeds, &grid_params)
        .map_err(|e| AtlasError::ChartWorkspace {
            chart: i,
            message: e.to_string(),
        })?;
    let region = space
        .region("chart contour")
        .map_err(|e| AtlasError::ChartWorkspace {
            chart: i,
            message: e.to_string(),
        })?;
    let center = if region.locate(piece.peak) == Location::Inside {
        piece.peak
    } else {
        region.default_center()
    };
    let mut koebe = params.koebe.clone();
    if !single {
        koebe.max_nodes = koebe.max_nodes.min(params.max_nodes);
    }
    let map = ConformalMap::compute(&region, Some(center), &koebe, &mut |_| {}).map_err(|e| {
        AtlasError::ChartMap {
            chart: i,
            message: e.to_string(),
        }
    })?;
    let crowding = measured_crowding(grid, decomposition, i, &map, center);
    let report = ChartReport::new(
        &map,
        piece.aspect,
        piece.crowding_estimate(),
        crowding,
        space.clearance,
        t0.elapsed().as_secs_f64(),
    );
    Ok(Chart {
        piece: i,
        center,
        map,
        report,
    })
}

/// Samples of piece `i`'s cells at most this many.
const CROWDING_SAMPLES: usize = 2000;

/// min |T′| over (a sample of) piece `i`'s cells inside the chart, over |T′(centre)|.
fn measured_crowding(
    grid: &OccupancyGrid,
    decomposition: &Decomposition,
    i: usize,
    map: &ConformalMap,
    center: C64,
) -> f64 {
    let w = grid.width();
    let cells: Vec<usize> = (0..decomposition.labels.len())
        .filter(|&k| decomposition.labels[k] == Some(i as u32))
        .collect();
    let stride = cells.len().div_ceil(CROWDING_SAMPLES).max(1);
    let Ok(at_center) = map.eval(center) else {
        return f64::NAN;
    };
    cells
        .iter()
        .step_by(stride)
        .filter_map(|&k| {
            map.eval(grid.cell_center(CellIndex::new(k / w, k % w)))
                .ok()
        })
        .map(|v| v.dw.norm() / at_center.dw.norm())
        .fold(f64::INFINITY, f64::min)
}
