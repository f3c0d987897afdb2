//! The chart index in a saved atlas (version 3): its table of candidate lists and, per cell,
//! the list's number, run-length encoded in grid order — so a load reads the index instead of
//! building it again (seconds on a warehouse map of 1.7 million cells).
//!
//! ```text
//! "index": {
//!   "lists": [[], [[0, "whole"]], [[0, "border"], [2, "whole"]], …],
//!                 (list l's candidates as [chart, cover], charts increasing; list 0 is empty)
//!   "cells": [l₀, n₀, l₁, n₁, …]
//!                 (cells row-major from the bottom row: n₀ cells on list l₀, then n₁ on l₁, …)
//! }
//! ```
//!
//! Most cells share the list of the room they lie in, so the runs are the rows' crossings of
//! chart boundaries: a few per row. The read checks what is cheap to check — every chart
//! number in range and increasing within its list, list 0 empty, every run's list in range and
//! of at least one cell, the runs covering exactly the grid's cells, and every chart's centre
//! (T(centre) = 0, a point of the chart) among its cell's candidates — and names what is
//! wrong; it does not prove the index exact, which the saved charts and grid hashes vouch for.

use super::chart::Chart;
use super::index::{Candidate, ChartIndex, Cover};
use crate::occupancy::OccupancyGrid;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A chart index as a saved atlas stores it (see the module doc).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SavedIndex {
    lists: Vec<Vec<(usize, Cover)>>,
    cells: Vec<u32>,
}

impl SavedIndex {
    /// The saved form of `index`.
    pub(super) fn of(index: &ChartIndex) -> SavedIndex {
        let lists = (0..index.lists())
            .map(|l| index.list(l).iter().map(|c| (c.chart, c.cover)).collect())
            .collect();
        let mut cells = Vec::new();
        for run in index.cell_lists().chunk_by(|a, b| a == b) {
            // A run longer than u32::MAX cells is cut (no grid of this crate has that many).
            for part in run.chunks(u32::MAX as usize) {
                cells.extend([part[0], part.len() as u32]);
            }
        }
        SavedIndex { lists, cells }
    }

    /// The index of `charts` over `grid`'s cells that this saved form describes, or what is
    /// wrong with it (see the module doc for the checks).
    pub(super) fn into_index(
        self,
        grid: &OccupancyGrid,
        charts: &[Chart],
    ) -> Result<ChartIndex, String> {
        let t0 = Instant::now();
        if self.lists.first().is_none_or(|l| !l.is_empty()) {
            return Err("\"lists\" must begin with the empty list".to_string());
        }
        let lists = self
            .lists
            .iter()
            .enumerate()
            .map(|(l, list)| {
                let mut previous = None;
                list.iter()
                    .map(|&(chart, cover)| {
                        if chart >= charts.len() {
                            return Err(format!(
                                "list {l} names chart {chart}, and the atlas has {} charts",
                                charts.len()
                            ));
                        }
                        if previous.is_some_and(|p| p >= chart) {
                            return Err(format!("list {l}: charts not in increasing order"));
                        }
                        previous = Some(chart);
                        Ok(Candidate { chart, cover })
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        if lists.len() > u32::MAX as usize {
            return Err(format!("{} lists", lists.len()));
        }
        let total = grid.width() * grid.height();
        let grid_size = || format!("the {}×{} grid's {total}", grid.width(), grid.height());
        if !self.cells.len().is_multiple_of(2) {
            return Err(format!(
                "\"cells\" holds {} numbers, not pairs (list, count)",
                self.cells.len()
            ));
        }
        let mut cells = Vec::with_capacity(total);
        for (k, run) in self.cells.chunks_exact(2).enumerate() {
            let (l, n) = (run[0], run[1] as usize);
            if l as usize >= lists.len() {
                return Err(format!(
                    "run {k} is on list {l}, and there are {} lists",
                    lists.len()
                ));
            }
            if n == 0 {
                return Err(format!("run {k} is of no cells"));
            }
            if n > total - cells.len() {
                return Err(format!("the runs cover more cells than {}", grid_size()));
            }
            cells.resize(cells.len() + n, l);
        }
        if cells.len() != total {
            return Err(format!(
                "the runs cover {} cells, not {}",
                cells.len(),
                grid_size()
            ));
        }
        let mut index = ChartIndex::from_lists(grid, &lists, cells);
        for (i, chart) in charts.iter().enumerate() {
            let listed = index
                .candidates(chart.center)
                .is_none_or(|list| list.iter().any(|c| c.chart == i));
            if !listed {
                return Err(format!(
                    "the cell of chart {i}'s centre {} does not list chart {i}",
                    chart.center
                ));
            }
        }
        index.build_seconds = t0.elapsed().as_secs_f64();
        Ok(index)
    }
}
