//! Saved maps: a [`ConformalMap`] written to a versioned, self-describing JSON file and read
//! back for the same workspace, answering bit-identically.
//!
//! ```text
//! {
//!   "format": "conav-map",            what the file is
//!   "version": 1,                      the layout of "payload" (FORMAT_VERSION)
//!   "generator": "conav 0.1.0",        informational
//!   "checksum": "fnv1a64:…",           FNV-1a 64 of the payload's canonical JSON text
//!   "payload": {
//!     "fingerprint": { "hash": "fnv1a64:…", "samples": [[x, y, …] per boundary] },
//!     "report": { termination, sweeps, history, center, circles [[cx, cy, r]], circularity,
//!                 c_spread, resolution, refinements, factorizations, refined_solves,
//!                 build_seconds },
//!     "boundaries": [ { role, nodes n, stride, dropped_tail,
//!                       eta, tangent, image, deriv: [x0, y0, x1, y1, …] (2n numbers) } ],
//!     "agreement": { points, value, deriv }      the build's compact-vs-composed check
//!   }
//! }
//! ```
//!
//! The payload holds the final boundary data at the build's resolution (η, η′, T∘η, T′∘η) and
//! the resampling stride of each boundary, from which the compact evaluator is rebuilt by the
//! same code from the same numbers (decimal numbers round-trip exactly: serde_json's
//! `float_roundtrip`), so every answer after loading equals the answer before, bit for bit.
//! The composition of the iteration's maps is not saved: a loaded map has only the compact
//! evaluator ([`super::ComposedMap::has_composition`] is false) and reports the agreement
//! measured when it was built.
//!
//! The checksum is over the canonical text of the parsed payload (serde_json's own printing
//! of it), so it survives reformatting but not a changed value. Loading checks, in order:
//! JSON syntax (a truncated file is [`LoadError::Truncated`]), format, version, the payload's
//! structure (types, finite numbers, consistent lengths), the checksum, and the geometry
//! fingerprint against the region passed in. Saving writes a temporary file beside the target
//! and renames it, so a crash never leaves a half-written map under the target name.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::agreement::{CompactReport, SavedAgreement};
use super::compact::BoundaryCompaction;
use super::fingerprint::{Fingerprint, GeometryMismatch, fnv1a64, hash_samples};
use super::koebe::{ComposedMap, KoebeReport, Termination};
use super::map::ConformalMap;
use crate::C64;
use crate::geometry::Region;
use crate::transform::{BoundaryRole, Disk};

/// The `format` of a saved map.
pub const FORMAT: &str = "conav-map";
/// The payload layout this version of conav writes and reads.
pub const FORMAT_VERSION: u64 = 1;

/// Failure to save a map.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    #[error("cannot write the map file {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("the map holds a non-finite number in {field}; it cannot be saved")]
    NonFinite { field: String },
}

/// Failure to load a map.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("cannot read the map file {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("the map file is truncated (it ends after {bytes} bytes): save the map again")]
    Truncated { bytes: usize },
    #[error("the map file is not valid JSON or lacks a field: {message}")]
    Malformed { message: String },
    #[error(
        "not a conav map file: {}, expected \"format\": \"{FORMAT}\"",
        .found.as_ref().map_or("no \"format\" field".to_string(), |f| format!("\"format\": {f:?}"))
    )]
    NotAMapFile { found: Option<String> },
    #[error(
        "unsupported map file version {found} (this conav reads version {FORMAT_VERSION}): rebuild the map"
    )]
    UnsupportedVersion { found: String },
    #[error("the map file holds a non-finite number at {field}{}", .index.map(|i| format!("[{i}]")).unwrap_or_default())]
    NonFinite { field: String, index: Option<usize> },
    #[error("the map file is inconsistent: {field}: {message}")]
    Inconsistent { field: String, message: String },
    #[error(
        "the map file is corrupt: its checksum is {stored} but its contents hash to {computed}"
    )]
    Corrupt { stored: String, computed: String },
    #[error(transparent)]
    WrongGeometry(#[from] GeometryMismatch),
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Payload {
    fingerprint: FileFingerprint,
    report: FileReport,
    boundaries: Vec<FileBoundary>,
    agreement: Option<FileAgreement>,
}

/// Numbers are `Option<f64>` so that a `null` (how JSON writers spell NaN) is reported as a
/// non-finite number at its place rather than as a type error.
type Numbers = Vec<Option<f64>>;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFingerprint {
    hash: String,
    samples: Vec<Numbers>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileReport {
    termination: String,
    sweeps: usize,
    history: Numbers,
    center: Numbers,
    circles: Vec<Numbers>,
    circularity: Numbers,
    c_spread: Option<f64>,
    resolution: Numbers,
    refinements: usize,
    factorizations: usize,
    refined_solves: usize,
    build_seconds: Option<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileBoundary {
    role: String,
    nodes: usize,
    stride: usize,
    dropped_tail: Option<f64>,
    eta: Numbers,
    tangent: Numbers,
    image: Numbers,
    deriv: Numbers,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileAgreement {
    points: usize,
    value: Option<f64>,
    deriv: Option<f64>,
}

impl ConformalMap {
    /// Writes the map to `path` (atomically: a temporary file beside it, then a rename).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), SaveError> {
        let path = path.as_ref();
        let text = self.to_json()?;
        let io = |source| SaveError::Io {
            path: path.to_path_buf(),
            source,
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "map".to_string());
        let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let written = (|| {
            use std::io::Write;
            let mut file = std::fs::File::create(&tmp)?;
            file.write_all(text.as_bytes())?;
            file.sync_all()?;
            std::fs::rename(&tmp, path)
        })();
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            return Err(io(e));
        }
        Ok(())
    }

    /// Reads a map saved by [`ConformalMap::save`] for `region` (which must be the geometry
    /// it was built for). The loaded map has only the compact evaluator.
    pub fn load(path: impl AsRef<Path>, region: &Region) -> Result<ConformalMap, LoadError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        ConformalMap::from_json(&text, region)
    }

    /// The saved-map text (see the module documentation).
    pub fn to_json(&self) -> Result<String, SaveError> {
        let payload = payload_of(self)?;
        let value = serde_json::to_value(&payload).expect("the payload is plain data");
        let canonical = value.to_string();
        Ok(format!(
            "{{\n  \"format\": \"{FORMAT}\",\n  \"version\": {FORMAT_VERSION},\n  \"generator\": \"conav {}\",\n  \"checksum\": \"{}\",\n  \"payload\": {canonical}\n}}\n",
            env!("CARGO_PKG_VERSION"),
            checksum_text(&canonical),
        ))
    }

    /// A map from saved-map text, for `region`.
    pub fn from_json(text: &str, region: &Region) -> Result<ConformalMap, LoadError> {
        let doc: Value = serde_json::from_str(text).map_err(|e| parse_error(&e, text.len()))?;
        let Some(top) = doc.as_object() else {
            return Err(LoadError::NotAMapFile { found: None });
        };
        match top.get("format") {
            Some(Value::String(f)) if f == FORMAT => {}
            other => {
                return Err(LoadError::NotAMapFile {
                    found: other.map(|v| v.as_str().map_or_else(|| v.to_string(), str::to_string)),
                });
            }
        }
        match top.get("version") {
            Some(v) if v.as_u64() == Some(FORMAT_VERSION) => {}
            other => {
                return Err(LoadError::UnsupportedVersion {
                    found: other.map_or_else(|| "(none)".to_string(), Value::to_string),
                });
            }
        }
        let malformed = |message: &str| LoadError::Malformed {
            message: message.to_string(),
        };
        let stored = top
            .get("checksum")
            .and_then(Value::as_str)
            .ok_or_else(|| malformed("missing field `checksum`"))?;
        let payload_value = top
            .get("payload")
            .ok_or_else(|| malformed("missing field `payload`"))?;
        let payload: Payload =
            Payload::deserialize(payload_value).map_err(|e| LoadError::Malformed {
                message: format!("payload: {e}"),
            })?;
        let decoded = decode(&payload)?;
        let computed = checksum_text(&payload_value.to_string());
        if computed != stored {
            return Err(LoadError::Corrupt {
                stored: stored.to_string(),
                computed,
            });
        }
        decoded.fingerprint.check(region)?;
        let composed = ComposedMap::from_boundary_data(
            decoded.nodes,
            decoded.tangents,
            decoded.images,
            decoded.derivs,
            &decoded.strides,
            decoded.report,
        );
        let compact_report = CompactReport {
            boundaries: decoded.compaction,
            agreement: None,
            saved_agreement: decoded.agreement,
            fallback: None,
        };
        Ok(ConformalMap::from_parts(
            region.clone(),
            composed,
            compact_report,
        ))
    }
}

fn checksum_text(canonical: &str) -> String {
    format!("fnv1a64:{:016x}", fnv1a64(canonical.as_bytes()))
}

fn parse_error(e: &serde_json::Error, bytes: usize) -> LoadError {
    if e.is_eof() {
        LoadError::Truncated { bytes }
    } else if e.to_string().contains("number out of range") {
        // A literal like 1e999: JSON's only way to spell an infinity.
        LoadError::NonFinite {
            field: format!("line {}, column {}", e.line(), e.column()),
            index: None,
        }
    } else {
        LoadError::Malformed {
            message: e.to_string(),
        }
    }
}

fn role_name(b: usize) -> String {
    if b == 0 {
        "outer".to_string()
    } else {
        format!("obstacles[{}]", b - 1)
    }
}

/// Numbers for the file, refusing non-finite ones.
fn numbers(field: &str, values: impl IntoIterator<Item = f64>) -> Result<Numbers, SaveError> {
    values
        .into_iter()
        .map(|v| {
            v.is_finite()
                .then_some(Some(v))
                .ok_or_else(|| SaveError::NonFinite {
                    field: field.to_string(),
                })
        })
        .collect()
}

fn flat(v: &[C64]) -> impl Iterator<Item = f64> + '_ {
    v.iter().flat_map(|c| [c.re, c.im])
}

fn payload_of(map: &ConformalMap) -> Result<Payload, SaveError> {
    let composed = map.composed();
    let r = map.report();
    let fingerprint = Fingerprint::of(map.region());
    let plan = &map.compact_report().boundaries;
    let strides = composed.compact().strides();
    let data = composed.boundary_data();
    let boundaries = (0..data.nodes.len())
        .map(|b| {
            let field = |name: &str| format!("boundaries[{b}].{name}");
            Ok(FileBoundary {
                role: role_name(b),
                nodes: data.nodes[b].len(),
                stride: strides[b],
                dropped_tail: numbers(&field("dropped_tail"), [plan[b].dropped_tail])?[0],
                eta: numbers(&field("eta"), flat(&data.nodes[b]))?,
                tangent: numbers(&field("tangent"), flat(&data.tangents[b]))?,
                image: numbers(&field("image"), flat(&data.images[b]))?,
                deriv: numbers(&field("deriv"), flat(&data.derivs[b]))?,
            })
        })
        .collect::<Result<Vec<_>, SaveError>>()?;
    let agreement = match map.compact_report().saved_agreement {
        Some(a) => Some(FileAgreement {
            points: a.points,
            value: numbers("agreement.value", [a.value])?[0],
            deriv: numbers("agreement.deriv", [a.deriv])?[0],
        }),
        None => None,
    };
    Ok(Payload {
        fingerprint: FileFingerprint {
            hash: fingerprint.hash_text(),
            samples: fingerprint
                .samples
                .iter()
                .map(|s| numbers("fingerprint.samples", flat(s)))
                .collect::<Result<_, _>>()?,
        },
        report: FileReport {
            termination: format!("{:?}", r.termination),
            sweeps: r.sweeps,
            history: numbers("report.history", r.history.iter().copied())?,
            center: numbers("report.center", [r.center.re, r.center.im])?,
            circles: r
                .circles
                .iter()
                .map(|d| numbers("report.circles", [d.center.re, d.center.im, d.radius]))
                .collect::<Result<_, _>>()?,
            circularity: numbers("report.circularity", r.circularity.iter().copied())?,
            c_spread: numbers("report.c_spread", [r.c_spread])?[0],
            resolution: numbers("report.resolution", r.resolution.iter().copied())?,
            refinements: r.refinements,
            factorizations: r.factorizations,
            refined_solves: r.refined_solves,
            build_seconds: numbers("report.build_seconds", [r.build_seconds])?[0],
        },
        boundaries,
        agreement,
    })
}

/// The payload checked and turned into library values.
struct Decoded {
    fingerprint: Fingerprint,
    report: KoebeReport,
    nodes: Vec<Vec<C64>>,
    tangents: Vec<Vec<C64>>,
    images: Vec<Vec<C64>>,
    derivs: Vec<Vec<C64>>,
    strides: Vec<usize>,
    compaction: Vec<BoundaryCompaction>,
    agreement: Option<SavedAgreement>,
}

fn finite(field: &str, v: &[Option<f64>]) -> Result<Vec<f64>, LoadError> {
    v.iter()
        .enumerate()
        .map(|(i, x)| match x {
            Some(x) if x.is_finite() => Ok(*x),
            _ => Err(LoadError::NonFinite {
                field: field.to_string(),
                index: Some(i),
            }),
        })
        .collect()
}

fn scalar(field: &str, v: Option<f64>) -> Result<f64, LoadError> {
    Ok(finite(field, &[v]).map_err(|_| LoadError::NonFinite {
        field: field.to_string(),
        index: None,
    })?[0])
}

fn inconsistent(field: impl Into<String>, message: impl Into<String>) -> LoadError {
    LoadError::Inconsistent {
        field: field.into(),
        message: message.into(),
    }
}

/// Pairs (x, y) → complex numbers, expecting exactly `n` of them.
fn points(field: &str, v: &[Option<f64>], n: usize) -> Result<Vec<C64>, LoadError> {
    let x = finite(field, v)?;
    if x.len() != 2 * n {
        return Err(inconsistent(
            field,
            format!("{} numbers, expected 2 × {n}", x.len()),
        ));
    }
    Ok(x.chunks_exact(2).map(|p| C64::new(p[0], p[1])).collect())
}

fn decode(p: &Payload) -> Result<Decoded, LoadError> {
    let boundaries = p.boundaries.len();
    if boundaries == 0 {
        return Err(inconsistent("boundaries", "no boundaries"));
    }
    let r = &p.report;
    let termination = match r.termination.as_str() {
        "Converged" => Termination::Converged,
        other => {
            return Err(inconsistent(
                "report.termination",
                format!("{other:?}: only converged maps are saved"),
            ));
        }
    };
    let counted = |field: &str, len: usize, want: usize| {
        if len == want {
            Ok(())
        } else {
            Err(inconsistent(
                field,
                format!("{len} entries for {want} boundaries"),
            ))
        }
    };
    counted("report.circles", r.circles.len() + 1, boundaries)?;
    counted("report.circularity", r.circularity.len(), boundaries)?;
    counted("report.resolution", r.resolution.len(), boundaries)?;
    counted(
        "fingerprint.samples",
        p.fingerprint.samples.len(),
        boundaries,
    )?;
    let center = points("report.center", &r.center, 1)?[0];
    let circles = r
        .circles
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let field = format!("report.circles[{k}]");
            let c = finite(&field, c)?;
            match c[..] {
                [x, y, radius] if radius > 0.0 => Ok(Disk {
                    center: C64::new(x, y),
                    radius,
                }),
                _ => Err(inconsistent(field, "expected [x, y, radius > 0]")),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let history = finite("report.history", &r.history)?;
    if history.len() != r.sweeps {
        return Err(inconsistent(
            "report.history",
            format!("{} entries for {} sweeps", history.len(), r.sweeps),
        ));
    }
    let mut d = Decoded {
        fingerprint: Fingerprint {
            hash: 0,
            samples: Vec::with_capacity(boundaries),
        },
        report: KoebeReport {
            termination,
            sweeps: r.sweeps,
            history,
            nodes: p.boundaries.iter().map(|b| b.nodes).collect(),
            center,
            circles,
            circularity: finite("report.circularity", &r.circularity)?,
            c_spread: scalar("report.c_spread", r.c_spread)?,
            resolution: finite("report.resolution", &r.resolution)?,
            refinements: r.refinements,
            factorizations: r.factorizations,
            refined_solves: r.refined_solves,
            build_seconds: scalar("report.build_seconds", r.build_seconds)?,
        },
        nodes: Vec::new(),
        tangents: Vec::new(),
        images: Vec::new(),
        derivs: Vec::new(),
        strides: Vec::new(),
        compaction: Vec::new(),
        agreement: None,
    };
    for (b, fb) in p.boundaries.iter().enumerate() {
        let field = |name: &str| format!("boundaries[{b}].{name}");
        if fb.role != role_name(b) {
            return Err(inconsistent(
                field("role"),
                format!("{:?}, expected {:?}", fb.role, role_name(b)),
            ));
        }
        let n = fb.nodes;
        if n < 8 || n % 2 != 0 {
            return Err(inconsistent(
                field("nodes"),
                format!("{n}: need an even count ≥ 8"),
            ));
        }
        if fb.stride == 0 || n % fb.stride != 0 {
            return Err(inconsistent(
                field("stride"),
                format!("{} does not divide the {n} nodes", fb.stride),
            ));
        }
        d.nodes.push(points(&field("eta"), &fb.eta, n)?);
        d.tangents.push(points(&field("tangent"), &fb.tangent, n)?);
        d.images.push(points(&field("image"), &fb.image, n)?);
        d.derivs.push(points(&field("deriv"), &fb.deriv, n)?);
        d.strides.push(fb.stride);
        d.compaction.push(BoundaryCompaction {
            role: if b == 0 {
                BoundaryRole::Outer
            } else {
                BoundaryRole::Obstacle(b - 1)
            },
            built: n,
            kept: n / fb.stride,
            dropped_tail: scalar(&field("dropped_tail"), fb.dropped_tail)?,
        });
        let samples = &p.fingerprint.samples[b];
        let field = format!("fingerprint.samples[{b}]");
        let len = samples.len() / 2;
        d.fingerprint.samples.push(points(&field, samples, len)?);
    }
    d.fingerprint.hash = hash_samples(&d.fingerprint.samples);
    if p.fingerprint.hash != d.fingerprint.hash_text() {
        return Err(inconsistent(
            "fingerprint.hash",
            format!(
                "{} does not match its samples ({})",
                p.fingerprint.hash,
                d.fingerprint.hash_text()
            ),
        ));
    }
    d.agreement = match &p.agreement {
        Some(a) => Some(SavedAgreement {
            points: a.points,
            value: scalar("agreement.value", a.value)?,
            deriv: scalar("agreement.deriv", a.deriv)?,
        }),
        None => None,
    };
    Ok(d)
}
