//! Occupancy maps in the ROS map_server format: a YAML file of metadata naming an image.
//!
//! ```yaml
//! image: office.pgm          # required; relative to this file (or absolute)
//! resolution: 0.05           # required; metres per cell, > 0
//! origin: [-0.5, -0.5, 0.0]  # required; [x, y, yaw] of the lower-left corner of the image
//! negate: 0                  # 0 (default) or 1: dark pixels free
//! occupied_thresh: 0.65      # default 0.65, in [0, 1]
//! free_thresh: 0.196         # default 0.196, in [0, 1], below occupied_thresh
//! mode: trinary              # trinary (default) | scale | raw
//! ```
//!
//! Unknown keys are refused (a misspelt `free_tresh` would silently use the default). The
//! YAML is checked completely before the image is opened; the image is decoded and classified
//! by `occupancy_image`. Every error names the YAML file, the key and what is wrong.

use super::occupancy_image::{Classification, ImageProblem, MapMode, classify_pixels, read_pixels};
use crate::C64;
use crate::occupancy::OccupancyGrid;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// map_server's default `occupied_thresh`.
pub const DEFAULT_OCCUPIED_THRESH: f64 = 0.65;
/// map_server's default `free_thresh`.
pub const DEFAULT_FREE_THRESH: f64 = 0.196;

/// An occupancy map file that cannot be used: which YAML file and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}: {problem}", .file.display())]
pub struct OccupancyFileError {
    /// The YAML file.
    pub file: PathBuf,
    /// Boxed: errors should be cheap to return.
    pub problem: Box<OccupancyFileProblem>,
}

/// What is wrong with an occupancy map file.
#[derive(Debug, thiserror::Error)]
pub enum OccupancyFileProblem {
    #[error("cannot read the file: {0}")]
    Io(#[source] std::io::Error),
    /// Malformed YAML, an unknown key or a value of the wrong type; the parser's message,
    /// with the line and column.
    #[error("{0}")]
    Syntax(String),
    #[error("missing key `{key}` ({meaning})")]
    MissingKey {
        key: &'static str,
        meaning: &'static str,
    },
    #[error("{key} = {value} is not a finite number")]
    NotFinite { key: &'static str, value: f64 },
    #[error("{key} = {value} {expected}")]
    OutOfRange {
        key: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error("origin must be [x, y, yaw], got {len} numbers")]
    OriginLength { len: usize },
    #[error("free_thresh = {free} must be below occupied_thresh = {occupied}")]
    ThresholdOrder { free: f64, occupied: f64 },
    #[error("mode = \"{value}\" must be trinary, scale or raw")]
    UnknownMode { value: String },
    #[error("image = \"{name}\" ({}) {problem}", .path.display())]
    Image {
        /// As written in the YAML file.
        name: String,
        /// Resolved against the YAML file's folder.
        path: PathBuf,
        problem: ImageProblem,
    },
}

/// The YAML keys; everything optional here so that missing keys get our message.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    image: Option<String>,
    resolution: Option<f64>,
    origin: Option<Vec<f64>>,
    negate: Option<i64>,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    mode: Option<String>,
}

/// The validated YAML contents.
struct Metadata {
    image: String,
    resolution: f64,
    origin: C64,
    yaw: f64,
    classification: Classification,
}

/// Reads a map_server YAML file and its image into an [`OccupancyGrid`] (row 0 = the image's
/// last row; cells classified as map_server does, see `occupancy_image`).
pub fn load_occupancy_map(yaml_path: &Path) -> Result<OccupancyGrid, OccupancyFileError> {
    let fail = |problem| OccupancyFileError {
        file: yaml_path.to_path_buf(),
        problem: Box::new(problem),
    };
    let text = std::fs::read_to_string(yaml_path).map_err(|e| fail(OccupancyFileProblem::Io(e)))?;
    let meta = parse_metadata(&text).map_err(fail)?;
    let path = yaml_path
        .parent()
        .unwrap_or_else(|| Path::new(""))
        .join(&meta.image);
    let image_fail = |problem| {
        fail(OccupancyFileProblem::Image {
            name: meta.image.clone(),
            path: path.clone(),
            problem,
        })
    };
    let pixels = read_pixels(&path).map_err(image_fail)?;
    let cells = classify_pixels(&pixels, &meta.classification);
    Ok(OccupancyGrid::new(
        pixels.width,
        pixels.height,
        meta.resolution,
        meta.origin,
        meta.yaw,
        cells,
    ))
}

fn parse_metadata(text: &str) -> Result<Metadata, OccupancyFileProblem> {
    use OccupancyFileProblem as P;
    let spec: Spec =
        serde_saphyr::from_str(text).map_err(|e| P::Syntax(syntax_message(&e, text)))?;
    let image = spec.image.ok_or(P::MissingKey {
        key: "image",
        meaning: "the map image, a PGM or PNG file relative to this file",
    })?;
    if image.trim().is_empty() {
        return Err(P::OutOfRange {
            key: "image",
            value: format!("\"{image}\""),
            expected: "must name the map image file",
        });
    }
    let resolution = spec.resolution.ok_or(P::MissingKey {
        key: "resolution",
        meaning: "metres per cell",
    })?;
    let resolution = finite("resolution", resolution)?;
    if resolution <= 0.0 {
        return Err(P::OutOfRange {
            key: "resolution",
            value: resolution.to_string(),
            expected: "must be positive",
        });
    }
    let origin = spec.origin.ok_or(P::MissingKey {
        key: "origin",
        meaning: "[x, y, yaw] of the lower-left corner of the image",
    })?;
    let &[x, y, yaw] = origin.as_slice() else {
        return Err(P::OriginLength { len: origin.len() });
    };
    let (x, y) = (finite("origin[0] (x)", x)?, finite("origin[1] (y)", y)?);
    let yaw = finite("origin[2] (yaw)", yaw)?;
    let negate = match spec.negate.unwrap_or(0) {
        0 => false,
        1 => true,
        other => {
            return Err(P::OutOfRange {
                key: "negate",
                value: other.to_string(),
                expected: "must be 0 or 1",
            });
        }
    };
    let occupied_thresh = threshold(
        "occupied_thresh",
        spec.occupied_thresh,
        DEFAULT_OCCUPIED_THRESH,
    )?;
    let free_thresh = threshold("free_thresh", spec.free_thresh, DEFAULT_FREE_THRESH)?;
    if free_thresh >= occupied_thresh {
        return Err(P::ThresholdOrder {
            free: free_thresh,
            occupied: occupied_thresh,
        });
    }
    let mode = match spec.mode.as_deref() {
        None | Some("trinary") => MapMode::Trinary,
        Some("scale") => MapMode::Scale,
        Some("raw") => MapMode::Raw,
        Some(other) => {
            return Err(P::UnknownMode {
                value: other.to_string(),
            });
        }
    };
    Ok(Metadata {
        image,
        resolution,
        origin: C64::new(x, y),
        yaw,
        classification: Classification {
            mode,
            negate,
            occupied_thresh,
            free_thresh,
        },
    })
}

fn finite(key: &'static str, value: f64) -> Result<f64, OccupancyFileProblem> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(OccupancyFileProblem::NotFinite { key, value })
    }
}

fn threshold(
    key: &'static str,
    value: Option<f64>,
    default: f64,
) -> Result<f64, OccupancyFileProblem> {
    let v = finite(key, value.unwrap_or(default))?;
    if !(0.0..=1.0).contains(&v) {
        return Err(OccupancyFileProblem::OutOfRange {
            key,
            value: v.to_string(),
            expected: "must be between 0 and 1",
        });
    }
    Ok(v)
}

/// The parser's message on one line, without the source snippet (the error already names the
/// file), led by the key on the offending line when the message does not name it:
/// "resolution: invalid floating point at line 2, column 13".
fn syntax_message(e: &serde_saphyr::Error, text: &str) -> String {
    let rendered = e.without_snippet().to_string();
    let message = rendered
        .strip_prefix("error: ")
        .unwrap_or(&rendered)
        .trim_end();
    let key = e
        .location()
        .and_then(|at| text.lines().nth((at.line() as usize).checked_sub(1)?))
        .and_then(|line| line.split_once(':'))
        .map(|(key, _)| key.trim())
        .filter(|key| {
            !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        });
    match key {
        Some(key) if !message.contains(&format!("`{key}`")) => format!("{key}: {message}"),
        _ => message.to_string(),
    }
}
