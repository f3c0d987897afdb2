//! Saved atlases: every chart's region and map in one versioned JSON file, so a building's
//! charts are built once and reused (`conav map --save`, `--map`).
//!
//! ```text
//! {
//!   "format": "conav-atlas", "version": 3, "generator": "conav 0.1.0",
//!   "grid": { "width", "height", "resolution", "origin", "cells": "fnv1a64:…" },
//!   "robot_radius": 0.2,
//!   "splits": [3, …],                       (pieces cut because their charts failed, in order)
//!   "decomposition": { "pieces", "doors", "labels": "fnv1a64:…" },
//!   "charts": [ { "piece", "center", "aspect", "crowding_estimate", "crowding", "clearance",
//!                 "build_seconds", "outer": [[re, im], …], "holes": [[[re, im], …], …],
//!                 "map": "<the chart's saved map, conformal::saved's format, as text>" }, … ],
//!   "failed": [ { "piece", "stage": "workspace" | "map", "message" }, … ],
//!   "index": { "lists": [[], [[0, "whole"]], …], "cells": [list, count, …] }
//!                                           (the chart index, version 3: see saved_index)
//! }
//! ```
//!
//! A chart's region is stored as the Fourier coefficients c_{−K..=K} of its smooth
//! boundaries, so the loaded region is the same geometry bit for bit and each chart map's own
//! fingerprint check holds. Loading checks the grid (size, resolution, origin and a hash of
//! every cell) and the robot radius against the scene's, takes the grid's decomposition (a
//! fast, deterministic step that the scene's atlas plan has already made: the routes need the
//! pieces and doors), replays the build's cuts, checks the result against the saved
//! decomposition stamp (another conav may decompose differently), loads every chart's map and
//! reads the chart index, checked against the charts and the grid (`saved_index`). Versions 1
//! (no cuts, no stamp, no index) and 2 (no index) are read too, their index built again (3 s
//! on a warehouse map of 1.7 million cells). NaN numbers (a cut piece's crowding estimate) are
//! written as null.

use super::build::{Atlas, AtlasParams, Decomposed};
use super::chart::{Chart, ChartReport};
use super::decompose::Decomposition;
use super::error::AtlasError;
use super::index::ChartIndex;
use super::saved_index::SavedIndex;
use crate::C64;
use crate::conformal::ConformalMap;
use crate::geometry::{Region, Shape, SmoothCurve};
use crate::occupancy::{CellIndex, OccupancyGrid};
use crate::transform::BoundaryRole;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `format` of a saved atlas.
pub const ATLAS_FORMAT: &str = "conav-atlas";
/// The version written and read.
pub const ATLAS_VERSION: u64 = 3;
/// Versions read: 1 (no `splits`, no `decomposition` stamp, no `index`), 2 (no `index`) and 3.
const READ_VERSIONS: [u64; 3] = [1, 2, 3];

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AtlasFile {
    format: String,
    version: u64,
    generator: String,
    grid: GridStamp,
    robot_radius: f64,
    /// Pieces cut in two during the build, in order (version 2).
    #[serde(default)]
    splits: Vec<usize>,
    /// The decomposition the charts belong to (version 2).
    #[serde(default)]
    decomposition: Option<DecompositionStamp>,
    build_seconds: f64,
    charts: Vec<ChartFile>,
    failed: Vec<FailedFile>,
    /// The chart index (version 3).
    #[serde(default)]
    index: Option<SavedIndex>,
}

#[derive(Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct DecompositionStamp {
    pieces: usize,
    doors: usize,
    labels: String,
}

#[derive(Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct GridStamp {
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 2],
    cells: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ChartFile {
    piece: usize,
    center: [f64; 2],
    // NaN (a piece made by a cut has no crowding estimate) is written as null.
    #[serde(deserialize_with = "null_as_nan")]
    aspect: f64,
    #[serde(deserialize_with = "null_as_nan")]
    crowding_estimate: f64,
    #[serde(deserialize_with = "null_as_nan")]
    crowding: f64,
    clearance: f64,
    build_seconds: f64,
    outer: Vec<[f64; 2]>,
    holes: Vec<Vec<[f64; 2]>>,
    map: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FailedFile {
    piece: usize,
    stage: String,
    message: String,
}

/// Why an atlas could not be saved or loaded.
#[derive(Debug, thiserror::Error)]
pub enum SavedAtlasError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("not a saved atlas: {0}")]
    Format(String),
    #[error(
        "the atlas was saved for another map ({saved}); this scene's map is {here}: build it again"
    )]
    OtherGrid { saved: String, here: String },
    #[error("the atlas was saved for robot radius {saved}, this scene has {here}: build it again")]
    OtherRadius { saved: f64, here: f64 },
    #[error("chart {chart}: {message}")]
    Chart { chart: usize, message: String },
    #[error("the saved atlas's grid decomposes differently now: {0}")]
    Decompose(AtlasError),
    #[error(
        "the atlas was saved for another decomposition of this map ({saved}); this conav \
         decomposes it into {here}: build it again"
    )]
    OtherDecomposition { saved: String, here: String },
    #[error("the saved chart index does not fit the atlas: {0}; save the atlas again")]
    Index(String),
}

impl Atlas {
    /// The saved-atlas text (see the module doc).
    pub fn to_json(&self) -> Result<String, SavedAtlasError> {
        let charts = self
            .charts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let region = c.region();
                let coefficients = |role| match region.shape(role) {
                    Shape::Smooth(curve) => Ok(coefficients_of(curve)),
                    _ => Err(SavedAtlasError::Chart {
                        chart: i,
                        message: "a chart boundary is not a smooth traced curve".to_string(),
                    }),
                };
                let map = c.map.to_json().map_err(|e| SavedAtlasError::Chart {
                    chart: i,
                    message: e.to_string(),
                })?;
                Ok(ChartFile {
                    piece: c.piece,
                    center: [c.center.re, c.center.im],
                    aspect: c.report.aspect,
                    crowding_estimate: c.report.crowding_estimate,
                    crowding: c.report.crowding,
                    clearance: c.report.clearance,
                    build_seconds: c.report.build_seconds,
                    outer: coefficients(BoundaryRole::Outer)?,
                    holes: (0..region.obstacle_count())
                        .map(|k| coefficients(BoundaryRole::Obstacle(k)))
                        .collect::<Result<_, _>>()?,
                    map,
                })
            })
            .collect::<Result<Vec<_>, SavedAtlasError>>()?;
        let failed = self
            .failed
            .iter()
            .filter_map(|e| match e {
                AtlasError::ChartWorkspace { chart, message } => Some(FailedFile {
                    piece: *chart,
                    stage: "workspace".to_string(),
                    message: message.clone(),
                }),
                AtlasError::ChartMap { chart, message } => Some(FailedFile {
                    piece: *chart,
                    stage: "map".to_string(),
                    message: message.clone(),
                }),
                _ => None,
            })
            .collect();
        let file = AtlasFile {
            format: ATLAS_FORMAT.to_string(),
            version: ATLAS_VERSION,
            generator: format!("conav {}", env!("CARGO_PKG_VERSION")),
            grid: stamp(&self.grid),
            robot_radius: self.decomposition.robot_radius,
            splits: self.splits.clone(),
            decomposition: Some(decomposition_stamp(&self.decomposition)),
            build_seconds: self.build_seconds,
            charts,
            failed,
            index: Some(SavedIndex::of(&self.index)),
        };
        Ok(serde_json::to_string(&file).expect("the atlas file is plain data") + "\n")
    }

    /// Writes the atlas to `path` atomically (a temporary file beside it, then a rename).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SavedAtlasError> {
        let path = path.as_ref();
        let text = self.to_json()?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "atlas".to_string());
        let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let written = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
        written.map_err(|source| {
            let _ = std::fs::remove_file(&tmp);
            SavedAtlasError::Io {
                path: path.to_path_buf(),
                source,
            }
        })
    }

    /// Reads an atlas saved for `grid` (as read, before speck removal) and `robot_radius`,
    /// decomposed with `params` as when it was built.
    pub fn load(
        path: impl AsRef<Path>,
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Atlas, SavedAtlasError> {
        let decomposed =
            Decomposed::new(grid, robot_radius, params).map_err(SavedAtlasError::Decompose)?;
        Atlas::load_decomposed(path, decomposed)
    }

    /// Reads an atlas saved for the map `decomposed` was made from (see [`Atlas::load`]).
    pub fn load_decomposed(
        path: impl AsRef<Path>,
        decomposed: Decomposed,
    ) -> Result<Atlas, SavedAtlasError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SavedAtlasError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Atlas::from_json_decomposed(&text, decomposed)
    }

    /// An atlas from saved-atlas text (see [`Atlas::load`]).
    pub fn from_json(
        text: &str,
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Atlas, SavedAtlasError> {
        let decomposed =
            Decomposed::new(grid, robot_radius, params).map_err(SavedAtlasError::Decompose)?;
        Atlas::from_json_decomposed(text, decomposed)
    }

    /// An atlas from saved-atlas text for the map `decomposed` was made from.
    pub fn from_json_decomposed(
        text: &str,
        decomposed: Decomposed,
    ) -> Result<Atlas, SavedAtlasError> {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| SavedAtlasError::Format(format!("JSON: {e}")))?;
        match value.get("format").and_then(|f| f.as_str()) {
            Some(ATLAS_FORMAT) => {}
            Some(other) => {
                return Err(SavedAtlasError::Format(format!(
                    "\"format\": {other:?}, expected {ATLAS_FORMAT:?} (a map of one chart is loaded for a scene with workspace.atlas = \"off\")"
                )));
            }
            None => {
                return Err(SavedAtlasError::Format(format!(
                    "no \"format\" field, expected {ATLAS_FORMAT:?}"
                )));
            }
        }
        let file: AtlasFile =
            serde_json::from_value(value).map_err(|e| SavedAtlasError::Format(e.to_string()))?;
        if !READ_VERSIONS.contains(&file.version) {
            return Err(SavedAtlasError::Format(format!(
                "version {}, this conav reads versions {READ_VERSIONS:?}",
                file.version
            )));
        }
        if file.index.is_some() != (file.version >= 3) {
            return Err(SavedAtlasError::Format(format!(
                "version {} {} an \"index\"",
                file.version,
                if file.version >= 3 { "without" } else { "with" }
            )));
        }
        let mut decomposed = decomposed;
        let here = stamp(&decomposed.grid);
        if file.grid != here {
            return Err(SavedAtlasError::OtherGrid {
                saved: describe(&file.grid),
                here: describe(&here),
            });
        }
        let robot_radius = decomposed.decomposition.robot_radius;
        if file.robot_radius != robot_radius {
            return Err(SavedAtlasError::OtherRadius {
                saved: file.robot_radius,
                here: robot_radius,
            });
        }
        decomposed.replay(&file.splits).map_err(|piece| {
            SavedAtlasError::Format(format!(
                "\"splits\" names piece {piece}, which is not there"
            ))
        })?;
        let Decomposed {
            grid: cleaned,
            field,
            decomposition,
            splits,
            ..
        } = decomposed;
        if let Some(saved) = &file.decomposition {
            let here = decomposition_stamp(&decomposition);
            if *saved != here {
                return Err(SavedAtlasError::OtherDecomposition {
                    saved: describe_decomposition(saved),
                    here: describe_decomposition(&here),
                });
            }
        }
        let charts = file
            .charts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let fail = |message: String| SavedAtlasError::Chart { chart: i, message };
                if c.piece >= decomposition.pieces.len() {
                    return Err(fail(format!(
                        "piece {} of {} pieces: the decomposition changed",
                        c.piece,
                        decomposition.pieces.len()
                    )));
                }
                let curve = |coefficients: &[[f64; 2]]| {
                    let c: Vec<C64> = coefficients
                        .iter()
                        .map(|&[re, im]| C64::new(re, im))
                        .collect();
                    if c.len().is_multiple_of(2) {
                        return Err(fail("a boundary has an even number of coefficients".into()));
                    }
                    SmoothCurve::from_coefficients("chart contour", c)
                        .map(Shape::from)
                        .map_err(|e| fail(e.to_string()))
                };
                let region = Region::new(
                    curve(&c.outer)?,
                    c.holes.iter().map(|h| curve(h)).collect::<Result<_, _>>()?,
                )
                .map_err(|e| fail(e.to_string()))?;
                let map =
                    ConformalMap::from_json(&c.map, &region).map_err(|e| fail(e.to_string()))?;
                let report = ChartReport::new(
                    &map,
                    c.aspect,
                    c.crowding_estimate,
                    c.crowding,
                    c.clearance,
                    c.build_seconds,
                );
                Ok(Chart {
                    piece: c.piece,
                    center: C64::new(c.center[0], c.center[1]),
                    map,
                    report,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let failed = file
            .failed
            .into_iter()
            .map(|f| match f.stage.as_str() {
                "workspace" => AtlasError::ChartWorkspace {
                    chart: f.piece,
                    message: f.message,
                },
                _ => AtlasError::ChartMap {
                    chart: f.piece,
                    message: f.message,
                },
            })
            .collect();
        let index = match file.index {
            Some(saved) => saved
                .into_index(&cleaned, &charts)
                .map_err(SavedAtlasError::Index)?,
            None => ChartIndex::build(&cleaned, &charts),
        };
        Ok(Atlas {
            grid: cleaned,
            field,
            decomposition,
            splits,
            charts,
            failed,
            index,
            build_seconds: file.build_seconds,
        })
    }
}

fn coefficients_of(curve: &SmoothCurve) -> Vec<[f64; 2]> {
    let k = curve.max_frequency() as isize;
    (-k..=k)
        .map(|j| {
            let c = curve.coefficient(j);
            [c.re, c.im]
        })
        .collect()
}

/// The grid's size, resolution, origin and an FNV-1a hash of its cells (after speck removal).
fn stamp(grid: &OccupancyGrid) -> GridStamp {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for row in 0..grid.height() {
        for col in 0..grid.width() {
            hash ^= grid.cell(CellIndex::new(row, col)) as u64;
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    GridStamp {
        width: grid.width(),
        height: grid.height(),
        resolution: grid.resolution(),
        origin: [grid.origin().re, grid.origin().im],
        cells: format!("fnv1a64:{hash:016x}"),
    }
}

/// A number written as null because it was NaN.
fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The pieces, doors and an FNV-1a hash of every cell's piece label.
fn decomposition_stamp(d: &Decomposition) -> DecompositionStamp {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for label in &d.labels {
        let v = label.map_or(u64::MAX, u64::from);
        for byte in v.to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    }
    DecompositionStamp {
        pieces: d.pieces.len(),
        doors: d.doors.len(),
        labels: format!("fnv1a64:{hash:016x}"),
    }
}

fn describe_decomposition(s: &DecompositionStamp) -> String {
    format!(
        "{} pieces, {} doors, labels {}",
        s.pieces, s.doors, s.labels
    )
}

fn describe(s: &GridStamp) -> String {
    format!(
        "{}×{} cells of {} at ({}, {}), cells {}",
        s.width, s.height, s.resolution, s.origin[0], s.origin[1], s.cells
    )
}
