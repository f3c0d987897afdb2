//! [`Atlas`]: a grid map's free space decomposed, its charts built, and the chart lookup
//! (through the [`ChartIndex`] of its grid cells).

use super::AtlasError;
use super::chart::{Chart, ChartParams, build_charts};
use super::decompose::{DecomposeParams, Decomposition, decompose};
use super::index::{ChartIndex, Cover};
use crate::C64;
use crate::occupancy::{DistanceField, OccupancyGrid, remove_specks};
use std::time::Instant;

/// Rounds of cutting pieces whose maps failed in two.
pub const MAX_SPLITS: usize = 6;

/// Options of [`Atlas::build`].
#[derive(Clone, Debug, Default)]
pub struct AtlasParams {
    pub decompose: DecomposeParams,
    pub charts: ChartParams,
}

/// A grid map readied for charts: specks removed, its distance transform and its
/// decomposition — computed once and handed to [`Atlas::build_decomposed`] (a scene's atlas
/// plan decides from it whether an atlas is needed) or to a saved atlas's load.
#[derive(Clone, Debug)]
pub struct Decomposed {
    /// The map after speck removal.
    pub grid: OccupancyGrid,
    /// Its distance transform.
    pub field: DistanceField,
    pub decomposition: Decomposition,
    /// The pieces cut in two since, in order ([`Decomposed::replay`]).
    pub splits: Vec<usize>,
    /// Wall time of the three steps.
    pub seconds: f64,
}

impl Decomposed {
    /// Removes `grid`'s specks, computes its distance transform and decomposes it for a robot
    /// of radius `robot_radius`.
    pub fn new(
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Decomposed, AtlasError> {
        let t0 = Instant::now();
        let mut cleaned = grid.clone();
        remove_specks(&mut cleaned, params.charts.grid.free_space.min_speck_cells);
        let field = DistanceField::compute(&cleaned);
        let decomposition = decompose(&field, robot_radius, &params.decompose)?;
        Ok(Decomposed {
            grid: cleaned,
            field,
            decomposition,
            splits: Vec::new(),
            seconds: t0.elapsed().as_secs_f64(),
        })
    }

    /// Cuts each piece of `splits` in two, in order ([`Decomposition::split`]), as a build
    /// did whose charts failed; the first piece named that is not there is an error.
    pub fn replay(&mut self, splits: &[usize]) -> Result<(), usize> {
        for &i in splits {
            if i >= self.decomposition.pieces.len() {
                return Err(i);
            }
            self.decomposition.split(&self.field, i);
            self.splits.push(i);
        }
        Ok(())
    }
}

/// Overlapping conformal charts covering a grid map's free space.
#[derive(Clone, Debug)]
pub struct Atlas {
    /// The map after speck removal (what the decomposition and the charts saw).
    pub grid: OccupancyGrid,
    /// Its distance transform.
    pub field: DistanceField,
    pub decomposition: Decomposition,
    /// The pieces cut in two because their charts failed, in the order cut (a saved atlas
    /// replays them at load).
    pub splits: Vec<usize>,
    /// The charts built, in piece order ([`Chart::piece`]).
    pub charts: Vec<Chart>,
    /// The pieces whose chart could not be built, and why (never on a route).
    pub failed: Vec<AtlasError>,
    /// Per grid cell, the charts that can hold its points (the chart lookup's index).
    pub index: ChartIndex,
    /// Wall time of the whole build (the decomposition included).
    pub build_seconds: f64,
}

impl Atlas {
    /// Decomposes `grid` for a robot of radius `robot_radius` and builds every chart.
    pub fn build(
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Atlas, AtlasError> {
        let decomposed = Decomposed::new(grid, robot_radius, params)?;
        Atlas::build_decomposed(grid, decomposed, params)
    }

    /// Builds every chart of `grid`'s decomposition (`decomposed`, made from `grid` with the
    /// same `params`).
    pub fn build_decomposed(
        grid: &OccupancyGrid,
        decomposed: Decomposed,
        params: &AtlasParams,
    ) -> Result<Atlas, AtlasError> {
        let t0 = Instant::now();
        let Decomposed {
            grid: cleaned,
            field,
            mut decomposition,
            mut splits,
            seconds: decompose_seconds,
        } = decomposed;
        // One piece: the unmasked map, as today (grid_workspace removes the specks itself).
        let single = decomposition.pieces.len() == 1;
        let source = if single { grid } else { &cleaned };
        let mut results: Vec<Option<Result<Chart, AtlasError>>> =
            build_charts(source, &decomposition, &params.charts, None)
                .into_iter()
                .map(Some)
                .collect();
        // A piece whose map crowds past double precision (the engine failed, not the trace)
        // is cut in two and its charts built again, up to MAX_SPLITS rounds.
        for _ in 0..MAX_SPLITS {
            let crowded: Vec<usize> = (0..results.len())
                .filter(|&i| matches!(results[i], Some(Err(AtlasError::ChartMap { .. }))))
                .collect();
            if crowded.is_empty() || single {
                break;
            }
            let mut rebuild = Vec::new();
            for i in crowded {
                let added = decomposition.split(&field, i);
                splits.push(i);
                if !added.is_empty() {
                    rebuild.push(i);
                    rebuild.extend(added);
                }
            }
            if rebuild.is_empty() {
                break;
            }
            results.resize_with(decomposition.pieces.len(), || None);
            for (i, built) in rebuild.iter().zip(build_charts(
                source,
                &decomposition,
                &params.charts,
                Some(&rebuild),
            )) {
                results[*i] = Some(built);
            }
        }
        let (mut charts, mut failed) = (Vec::new(), Vec::new());
        for built in results.into_iter().flatten() {
            match built {
                Ok(chart) => charts.push(chart),
                Err(error) => failed.push(error),
            }
        }
        if charts.is_empty() {
            return Err(failed.swap_remove(0));
        }
        let index = ChartIndex::build(&cleaned, &charts);
        Ok(Atlas {
            grid: cleaned,
            field,
            decomposition,
            splits,
            charts,
            failed,
            index,
            build_seconds: decompose_seconds + t0.elapsed().as_secs_f64(),
        })
    }

    /// Whether one chart serves the whole free space.
    pub fn is_single(&self) -> bool {
        self.charts.len() == 1
    }

    /// The charts whose open region holds `z`, with `z`'s clearance in each, in chart order.
    /// Only the candidates of `z`'s grid cell are tested ([`ChartIndex`]); a point off the
    /// grid is tested against every chart.
    pub fn charts_at(&self, z: C64) -> Vec<(usize, f64)> {
        let clearance = |i: usize| (i, self.charts[i].clearance(z));
        match self.index.candidates(z) {
            Some(list) => list
                .iter()
                .map(|c| clearance(c.chart))
                .filter(|&(_, c)| c > 0.0)
                .collect(),
            None => (0..self.charts.len())
                .map(clearance)
                .filter(|&(_, c)| c > 0.0)
                .collect(),
        }
    }

    /// The chart holding `z` deepest (the largest clearance from its boundaries; of equally
    /// deep ones the last), with that clearance; `None` outside every chart.
    pub fn deepest_chart(&self, z: C64) -> Option<(usize, f64)> {
        self.charts_at(z)
            .into_iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Whether chart `chart` holds `z` (in its open region), from the index where it can
    /// tell (a cell wholly inside the chart, or one the chart does not reach), else by the
    /// exact test.
    ///
    /// # Panics
    /// If `chart` is out of range.
    #[inline]
    pub fn chart_holds(&self, chart: usize, z: C64) -> bool {
        match self.index.cover(z, chart) {
            None => false,
            Some(Some(Cover::Whole)) => true,
            Some(_) => self.charts[chart].clearance(z) > 0.0,
        }
    }

    /// The piece of the decomposition holding `z`, or why there is none.
    pub fn piece_at(&self, what: &str, z: C64) -> Result<usize, AtlasError> {
        self.decomposition
            .piece_at(&self.grid, z)
            .ok_or_else(|| AtlasError::NotInFreeSpace {
                what: what.to_string(),
                point: z,
                clearance: self.field.distance_to_blocked(z),
                robot_radius: self.decomposition.robot_radius,
            })
    }
}
