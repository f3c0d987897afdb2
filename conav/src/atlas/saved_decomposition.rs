//! The decomposition in a saved atlas (version 4): every cell's piece, run-length encoded in
//! grid order, and the pieces and doors — so a load reads the decomposition instead of
//! computing it again (the watershed, the merging by crowding cost and the single-chart
//! estimate: half of a 17 s load on a warehouse map of 1.7 million cells).
//!
//! ```text
//! "decomposition": {
//!   "labels": [l₀, n₀, l₁, n₁, …]
//!                 (cells row-major from the bottom row: n₀ cells labelled l₀, then n₁ l₁, …;
//!                  label 0: no piece (the robot cannot be there), label p + 1: piece p)
//!   "pieces": [ { "peak": [x, y], "peak_clearance", "cells", "aspect", "crowding_cost" }, … ],
//!   "doors": [ { "a", "b", "midpoint": [x, y], "clearance" }, … ],
//!   "single_chart_crowding", "single_chart_boundary"
//! }
//! ```
//!
//! The decomposition is the one the charts were built on, after the build's cuts. Numbers
//! that may be NaN (a cut piece's crowding cost, the single-chart estimate of a decomposition
//! whose steps 1–3 gave one piece) are written as null. The read checks what is cheap to check
//! — the runs covering exactly the grid's cells, every label naming a piece that is there,
//! every piece's cell count matching its labels, every door joining two different pieces that
//! are there, the positions and clearances finite — and names what is wrong; the grid hash
//! and the robot radius, checked by the caller, vouch that it belongs to this map.

use super::decompose::{Decomposition, Door, Piece};
use crate::C64;
use crate::occupancy::OccupancyGrid;
use serde::{Deserialize, Serialize};

/// A decomposition as a saved atlas stores it (see the module doc).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SavedDecomposition {
    labels: Vec<u32>,
    pieces: Vec<SavedPiece>,
    doors: Vec<SavedDoor>,
    #[serde(deserialize_with = "null_as_nan")]
    single_chart_crowding: f64,
    #[serde(deserialize_with = "null_as_nan")]
    single_chart_boundary: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedPiece {
    peak: [f64; 2],
    peak_clearance: f64,
    cells: usize,
    #[serde(deserialize_with = "null_as_nan")]
    aspect: f64,
    #[serde(deserialize_with = "null_as_nan")]
    crowding_cost: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedDoor {
    a: usize,
    b: usize,
    midpoint: [f64; 2],
    clearance: f64,
}

impl SavedDecomposition {
    /// The saved form of `d`.
    pub(super) fn of(d: &Decomposition) -> SavedDecomposition {
        let mut labels = Vec::new();
        for run in d.labels.chunk_by(|a, b| a == b) {
            let label = run[0].map_or(0, |l| l + 1);
            // A run longer than u32::MAX cells is cut (no grid of this crate has that many).
            for part in run.chunks(u32::MAX as usize) {
                labels.extend([label, part.len() as u32]);
            }
        }
        SavedDecomposition {
            labels,
            pieces: d
                .pieces
                .iter()
                .map(|p| SavedPiece {
                    peak: [p.peak.re, p.peak.im],
                    peak_clearance: p.peak_clearance,
                    cells: p.cells,
                    aspect: p.aspect,
                    crowding_cost: p.crowding_cost,
                })
                .collect(),
            doors: d
                .doors
                .iter()
                .map(|door| SavedDoor {
                    a: door.a,
                    b: door.b,
                    midpoint: [door.midpoint.re, door.midpoint.im],
                    clearance: door.clearance,
                })
                .collect(),
            single_chart_crowding: d.single_chart_crowding,
            single_chart_boundary: d.single_chart_boundary,
        }
    }

    /// The decomposition of `grid`'s cells for a robot of radius `robot_radius` that this
    /// saved form describes, or what is wrong with it (see the module doc for the checks).
    pub(super) fn into_decomposition(
        self,
        grid: &OccupancyGrid,
        robot_radius: f64,
    ) -> Result<Decomposition, String> {
        let n = self.pieces.len();
        if n == 0 {
            return Err("no pieces".to_string());
        }
        let total = grid.width() * grid.height();
        let grid_size = || format!("the {}×{} grid's {total}", grid.width(), grid.height());
        if !self.labels.len().is_multiple_of(2) {
            return Err(format!(
                "\"labels\" holds {} numbers, not pairs (label, count)",
                self.labels.len()
            ));
        }
        let mut labels: Vec<Option<u32>> = Vec::with_capacity(total);
        let mut counted = vec![0usize; n];
        for (k, run) in self.labels.chunks_exact(2).enumerate() {
            let (l, count) = (run[0], run[1] as usize);
            if l as usize > n {
                return Err(format!(
                    "label run {k} names piece {}, and there are {n} pieces",
                    l - 1
                ));
            }
            if count == 0 {
                return Err(format!("label run {k} is of no cells"));
            }
            if count > total - labels.len() {
                return Err(format!(
                    "the label runs cover more cells than {}",
                    grid_size()
                ));
            }
            let label = l.checked_sub(1);
            if let Some(p) = label {
                counted[p as usize] += count;
            }
            labels.resize(labels.len() + count, label);
        }
        if labels.len() != total {
            return Err(format!(
                "the label runs cover {} cells, not {}",
                labels.len(),
                grid_size()
            ));
        }
        let finite = |what: String, values: &[f64]| {
            if values.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(format!("{what} is not a finite number"))
            }
        };
        let pieces = self
            .pieces
            .iter()
            .enumerate()
            .map(|(i, p)| {
                finite(format!("piece {i}'s peak"), &p.peak)?;
                finite(format!("piece {i}'s peak clearance"), &[p.peak_clearance])?;
                if p.cells != counted[i] {
                    return Err(format!(
                        "piece {i} has {} cells, and the labels give it {}",
                        p.cells, counted[i]
                    ));
                }
                Ok(Piece {
                    peak: C64::new(p.peak[0], p.peak[1]),
                    peak_clearance: p.peak_clearance,
                    cells: p.cells,
                    aspect: p.aspect,
                    crowding_cost: p.crowding_cost,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let doors = self
            .doors
            .iter()
            .enumerate()
            .map(|(k, d)| {
                if d.a >= n || d.b >= n || d.a == d.b {
                    return Err(format!(
                        "door {k} joins pieces {} and {}, and there are {n} pieces",
                        d.a, d.b
                    ));
                }
                finite(format!("door {k}'s midpoint"), &d.midpoint)?;
                finite(format!("door {k}'s clearance"), &[d.clearance])?;
                Ok(Door {
                    a: d.a,
                    b: d.b,
                    midpoint: C64::new(d.midpoint[0], d.midpoint[1]),
                    clearance: d.clearance,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Decomposition {
            labels,
            pieces,
            doors,
            robot_radius,
            single_chart_crowding: self.single_chart_crowding,
            single_chart_boundary: self.single_chart_boundary,
        })
    }
}

/// A number written as null because it was NaN.
fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}
