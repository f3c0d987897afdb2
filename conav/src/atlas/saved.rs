//! Saved atlases: every chart's region and map in one versioned JSON file, so a building's
//! charts are built once and reused (`conav map --save`, `--map`).
//!
//! ```text
//! {
//!   "format": "conav-atlas", "version": 4, "generator": "conav 0.1.0",
//!   "grid": { "width", "height", "resolution", "origin", "cells": "fnv1a64:…" },
//!   "robot_radius": 0.2,
//!   "splits": [3, …],                       (pieces cut because their charts failed, in order)
//!   "decomposition": { "labels": [label, count, …], "pieces": [ { "peak", "peak_clearance",
//!                      "cells", "aspect", "crowding_cost" }, … ], "doors": [ { "a", "b",
//!                      "midpoint", "clearance" }, … ], "single_chart_crowding",
//!                      "single_chart_boundary" }
//!                                           (after the cuts, version 4: see saved_decomposition;
//!                                            versions 2 and 3: a stamp { "pieces", "doors",
//!                                            "labels": "fnv1a64:…" })
//!   "charts": [ { "piece", "center", "aspect", "crowding_estimate", "crowding", "clearance",
//!                 "build_seconds", "outer": [[re, im], …], "holes": [[[re, im], …], …],
//!                 "map": "<the chart's saved map, conformal::saved's format, as text>" }, … ],
//!   "failed": [ { "piece", "stage": "workspace" | "map", "message" }, … ],
//!   "index": { "lists": [[], [[0, "whole"]], …], "cells": [list, count, …] }
//!                                           (the chart index, version ≥ 3: see saved_index)
//! }
//! ```
//!
//! A chart's region is stored as the Fourier coefficients c_{−K..=K} of its smooth
//! boundaries, so the loaded region is the same geometry bit for bit and each chart map's own
//! fingerprint check holds. Loading checks the grid (size, resolution, origin and a hash of
//! every cell, after speck removal) and the robot radius against the scene's — a changed map or
//! radius is refused, naming what differs — then reads the decomposition the charts were built
//! on (checked against the grid: `saved_decomposition`), computes the grid's distance
//! transform (a fraction of a second: the routes and the runs' clearance from the blocked
//! cells need it), loads every chart's map and reads the chart index, checked against the
//! charts and the grid (`saved_index`). Versions 1–3 are read too, by decomposing the grid
//! again, replaying the build's cuts and checking the result against the saved decomposition
//! stamp (versions 2 and 3; another conav may decompose differently); versions 1 (no cuts, no
//! stamp, no index) and 2 (no index) build their index again (3 s on a warehouse map of 1.7
//! million cells). A caller that has decomposed the grid already hands its decomposition over
//! ([`Atlas::from_json_decomposed`]), and it is checked against the saved one in every
//! version. NaN numbers (a cut piece's crowding estimate) are written as null.

use super::build::{Atlas, AtlasParams, Decomposed};
use super::chart::{Chart, ChartReport};
use super::decompose::Decomposition;
use super::error::AtlasError;
use super::index::ChartIndex;
use super::saved_decomposition::SavedDecomposition;
use super::saved_index::SavedIndex;
use crate::C64;
use crate::conformal::ConformalMap;
use crate::geometry::{Region, Shape, SmoothCurve};
use crate::occupancy::{CellIndex, DistanceField, OccupancyGrid, remove_specks};
use crate::transform::BoundaryRole;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `format` of a saved atlas.
pub const ATLAS_FORMAT: &str = "conav-atlas";
/// The version written and read.
pub const ATLAS_VERSION: u64 = 4;
/// Versions read: 1 (no `splits`, no `decomposition` stamp, no `index`), 2 (no `index`), 3
/// (the decomposition as a stamp) and 4.
const READ_VERSIONS: [u64; 4] = [1, 2, 3, 4];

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
    /// The decomposition the charts belong to: its stamp (versions 2 and 3), itself
    /// (version 4, `saved_decomposition`); read according to the version.
    #[serde(default)]
    decomposition: Option<serde_json::Value>,
    build_seconds: f64,
    charts: Vec<ChartFile>,
    failed: Vec<FailedFile>,
    /// The chart index (version 3).
    #[serde(default)]
    index: Option<SavedIndex>,
}

#[derive(Deserialize, PartialEq)]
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
    #[error("the saved decomposition does not fit the map: {0}; save the atlas again")]
    Decomposition(String),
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
            decomposition: Some(
                serde_json::to_value(SavedDecomposition::of(&self.decomposition))
                    .expect("the decomposition is plain data"),
            ),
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
    /// with `params` as when it was built ([`Atlas::from_json`]).
    pub fn load(
        path: impl AsRef<Path>,
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Atlas, SavedAtlasError> {
        Atlas::from_json(&read(path.as_ref())?, grid, robot_radius, params)
    }

    /// Reads an atlas saved for the map `decomposed` was made from (see
    /// [`Atlas::from_json_decomposed`]).
    pub fn load_decomposed(
        path: impl AsRef<Path>,
        decomposed: Decomposed,
    ) -> Result<Atlas, SavedAtlasError> {
        Atlas::from_json_decomposed(&read(path.as_ref())?, decomposed)
    }

    /// An atlas from saved-atlas text for `grid` (as read, before speck removal) and
    /// `robot_radius`, with `params` as when it was built. A version-4 file carries its
    /// decomposition: the grid's specks are removed and its distance transform computed (the
    /// routes and the runs' clearance from the blocked cells need it), and the decomposition
    /// is read, not computed. Older versions decompose the grid again
    /// ([`Atlas::from_json_decomposed`]).
    pub fn from_json(
        text: &str,
        grid: &OccupancyGrid,
        robot_radius: f64,
        params: &AtlasParams,
    ) -> Result<Atlas, SavedAtlasError> {
        let mut file = parse(text)?;
        if file.version < 4 {
            let decomposed =
                Decomposed::new(grid, robot_radius, params).map_err(SavedAtlasError::Decompose)?;
            return from_file_decomposed(file, decomposed);
        }
        let mut cleaned = grid.clone();
        remove_specks(&mut cleaned, params.charts.grid.free_space.min_speck_cells);
        check_map(&file, &cleaned, robot_radius)?;
        let decomposition = saved_decomposition(&mut file)?
            .into_decomposition(&cleaned, robot_radius)
            .map_err(SavedAtlasError::Decomposition)?;
        if let Some(&piece) = file
            .splits
            .iter()
            .find(|&&p| p >= decomposition.pieces.len())
        {
            return Err(splits_error(piece));
        }
        let field = DistanceField::compute(&cleaned);
        let splits = std::mem::take(&mut file.splits);
        assemble(file, cleaned, field, decomposition, splits)
    }

    /// An atlas from saved-atlas text for the map `decomposed` was made from (with the
    /// parameters of the build): the saved cuts replayed on `decomposed`'s decomposition,
    /// which must then be the saved one (versions 2–4: its pieces, doors and a hash of its
    /// labels; another conav may decompose differently).
    pub fn from_json_decomposed(
        text: &str,
        decomposed: Decomposed,
    ) -> Result<Atlas, SavedAtlasError> {
        from_file_decomposed(parse(text)?, decomposed)
    }
}

/// Whether `text` is a saved atlas (its `format`; the rest is checked at load), rather than a
/// saved map of one chart.
pub fn is_atlas_text(text: &str) -> bool {
    #[derive(Deserialize)]
    struct Format {
        format: Option<String>,
    }
    serde_json::from_str::<Format>(text).is_ok_and(|f| f.format.as_deref() == Some(ATLAS_FORMAT))
}

/// The text of the file at `path`.
fn read(path: &Path) -> Result<String, SavedAtlasError> {
    std::fs::read_to_string(path).map_err(|source| SavedAtlasError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The saved-atlas file in `text`, its format and version checked.
fn parse(text: &str) -> Result<AtlasFile, SavedAtlasError> {
    // The format first, so a saved map of one chart is named as such.
    #[derive(Deserialize)]
    struct Format {
        format: Option<String>,
    }
    let format: Format =
        serde_json::from_str(text).map_err(|e| SavedAtlasError::Format(format!("JSON: {e}")))?;
    match format.format.as_deref() {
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
        serde_json::from_str(text).map_err(|e| SavedAtlasError::Format(e.to_string()))?;
    if !READ_VERSIONS.contains(&file.version) {
        return Err(SavedAtlasError::Format(format!(
            "version {}, this conav reads versions {READ_VERSIONS:?}",
            file.version
        )));
    }
    let without_or_with = |needed: bool| if needed { "without" } else { "with" };
    if file.index.is_some() != (file.version >= 3) {
        return Err(SavedAtlasError::Format(format!(
            "version {} {} an \"index\"",
            file.version,
            without_or_with(file.version >= 3)
        )));
    }
    if file.decomposition.is_some() != (file.version >= 2) {
        return Err(SavedAtlasError::Format(format!(
            "version {} {} a \"decomposition\"",
            file.version,
            without_or_with(file.version >= 2)
        )));
    }
    Ok(file)
}

/// Whether `file` was saved for the map `cleaned` (after speck removal) and `robot_radius`.
fn check_map(
    file: &AtlasFile,
    cleaned: &OccupancyGrid,
    robot_radius: f64,
) -> Result<(), SavedAtlasError> {
    let here = stamp(cleaned);
    if file.grid != here {
        return Err(SavedAtlasError::OtherGrid {
            saved: describe(&file.grid),
            here: describe(&here),
        });
    }
    if file.robot_radius != robot_radius {
        return Err(SavedAtlasError::OtherRadius {
            saved: file.robot_radius,
            here: robot_radius,
        });
    }
    Ok(())
}

/// The decomposition of a version-4 file (taken out of it).
fn saved_decomposition(file: &mut AtlasFile) -> Result<SavedDecomposition, SavedAtlasError> {
    let value = file.decomposition.take().unwrap_or_default();
    serde_json::from_value(value)
        .map_err(|e| SavedAtlasError::Decomposition(format!("\"decomposition\": {e}")))
}

fn splits_error(piece: usize) -> SavedAtlasError {
    SavedAtlasError::Format(format!(
        "\"splits\" names piece {piece}, which is not there"
    ))
}

/// The atlas of `file` on `decomposed`, the saved cuts replayed and the decomposition checked
/// against the saved one.
fn from_file_decomposed(
    mut file: AtlasFile,
    mut decomposed: Decomposed,
) -> Result<Atlas, SavedAtlasError> {
    let robot_radius = decomposed.decomposition.robot_radius;
    check_map(&file, &decomposed.grid, robot_radius)?;
    decomposed.replay(&file.splits).map_err(splits_error)?;
    let saved = match file.version {
        1 => None,
        2 | 3 => {
            let value = file.decomposition.take().unwrap_or_default();
            Some(
                serde_json::from_value::<DecompositionStamp>(value)
                    .map_err(|e| SavedAtlasError::Format(format!("\"decomposition\": {e}")))?,
            )
        }
        _ => Some(decomposition_stamp(
            &saved_decomposition(&mut file)?
                .into_decomposition(&decomposed.grid, robot_radius)
                .map_err(SavedAtlasError::Decomposition)?,
        )),
    };
    let here = decomposition_stamp(&decomposed.decomposition);
    if let Some(saved) = saved
        && saved != here
    {
        return Err(SavedAtlasError::OtherDecomposition {
            saved: describe_decomposition(&saved),
            here: describe_decomposition(&here),
        });
    }
    let Decomposed {
        grid: cleaned,
        field,
        decomposition,
        splits,
        ..
    } = decomposed;
    assemble(file, cleaned, field, decomposition, splits)
}

/// The atlas of `file`'s charts, failures and index on the map `cleaned` (checked), its
/// distance transform `field` and `decomposition` (after the cuts `splits`).
fn assemble(
    file: AtlasFile,
    cleaned: OccupancyGrid,
    field: DistanceField,
    decomposition: Decomposition,
    splits: Vec<usize>,
) -> Result<Atlas, SavedAtlasError> {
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
            let map = ConformalMap::from_json(&c.map, &region).map_err(|e| fail(e.to_string()))?;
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
