//! SVG outlines: one closed curve drawn in a vector editor, given as SVG path data or as an
//! element of an SVG file, flattened into a closed polyline for a scene boundary.
//!
//! * `path_data` — path data (`M … Z`) as absolute lines, Béziers and arcs in centre form.
//! * `file` — an SVG file's element, read by usvg, as the same subpaths.
//!
//! Here the one closed subpath is checked and flattened. Béziers are flattened by kurbo's
//! `flatten` (R. Levien, "Flattening quadratic Béziers", 2019). Arcs are sampled on the
//! ellipse itself, `n` equal steps `h` of the ellipse angle, since for a curve p(θ) the chord
//! error is
//!
//! ```text
//! ‖p(θ) − chord‖ ≤ h²/8 · max‖p''‖ = h²/8 · max(rx, ry)   ⇒   h = √(8·tol / max(rx, ry))
//! ```
//!
//! (kurbo's and usvg's own arc conversion uses cubics of a fixed accuracy of 0.1 user units, far
//! coarser than a boundary needs).
//!
//! Coordinates are SVG user units taken as they are: no y flip, so an outline that looks
//! clockwise on screen (y down) is counter-clockwise in scene coordinates (y up), and the scene
//! shows the drawing upside down.

mod file;
mod path_data;

#[cfg(test)]
mod tests;

use kurbo::{PathEl, Point, Vec2};

use path_data::{Curve, Subpath, parse_path_data};

use crate::C64;

pub(crate) use file::file_outline;

/// A tolerance for scenes that give none, in scene units: scenes are drawn at unit scale (a
/// workspace about 1 across), where 1e-4 keeps the polyline within 0.01 % of the size.
pub(crate) const DEFAULT_TOLERANCE: f64 = 1e-4;

/// Largest coordinate accepted: beyond it the outline is surely a unit mistake, and an arc's
/// centre-and-angle form would lose the digits that place its points.
pub(crate) const MAX_COORDINATE: f64 = 1e9;

/// Smallest tolerance relative to the outline's size. It bounds the work of one segment before
/// flattening starts: about 10⁵ points for a quarter circle of radius `size`.
pub(crate) const MIN_RELATIVE_TOLERANCE: f64 = 1e-10;

/// Most points an outline may have (a boundary discretisation uses a few thousand).
pub(crate) const MAX_POINTS: usize = 1_000_000;

/// Points closer than this fraction of the outline's size are one point: the rounding noise of
/// relative coordinates, or a `Z` back onto the last point. Far below any flattening step.
const DUPLICATE_RELATIVE: f64 = 1e-9;

/// Enclosed area, relative to size², below which an outline is taken to enclose nothing.
const ZERO_AREA_RELATIVE: f64 = 1e-12;

/// Why SVG path data or an SVG element gives no boundary.
#[derive(Debug, thiserror::Error)]
pub(crate) enum SvgProblem {
    #[error("tolerance {0} must be a positive finite number")]
    BadTolerance(f64),
    #[error(
        "tolerance {tolerance:e} is too small for an outline of size {size:.3e}: it must be at \
         least {:.3e} ({MIN_RELATIVE_TOLERANCE:e} of the size)",
        MIN_RELATIVE_TOLERANCE * .size
    )]
    ToleranceTooSmall { tolerance: f64, size: f64 },
    #[error(
        "flattening at tolerance {tolerance:e} needs more than {MAX_POINTS} points; use a larger \
         tolerance"
    )]
    TooManyPoints { tolerance: f64 },
    /// Malformed path data; `message` is svgtypes' and says the character position.
    #[error("malformed path data: {message}{}", near_text(.near))]
    Syntax {
        message: String,
        near: Option<String>,
    },
    #[error("path data is empty: it draws no segment")]
    Empty,
    #[error("path data has {count} subpaths; a boundary must be one closed curve")]
    Subpaths { count: usize },
    #[error(
        "path is not closed: it starts at ({}, {}) and ends at ({}, {}); end it with Z or return \
         to the start",
        .start.re, .start.im, .end.re, .end.im
    )]
    NotClosed { start: C64, end: C64 },
    #[error("segment {segment} ({command}) of the path has a non-finite coordinate")]
    NonFinite { segment: usize, command: char },
    #[error(
        "segment {segment} ({command}) of the path reaches {value:e}, beyond ±{MAX_COORDINATE:e}; \
         scale the drawing down"
    )]
    TooLarge {
        segment: usize,
        command: char,
        value: f64,
    },
    #[error(
        "outline is degenerate: {points} distinct points, enclosed area {area:.3e}; a boundary \
         must go around a region"
    )]
    Degenerate { points: usize, area: f64 },
    #[error("cannot read SVG file {}: {source}", .path.display())]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not XML or not SVG; `message` is usvg's.
    #[error("{} is not a usable SVG file: {message}", .path.display())]
    Svg {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("{} has no element with id \"{id}\"; {}", .path.display(), id_list(.present, *.total))]
    IdNotFound {
        path: std::path::PathBuf,
        id: String,
        /// The first ids of the file, in document order.
        present: Vec<String>,
        total: usize,
    },
    #[error(
        "element \"{id}\" of {} is a <{tag}>, not a path or basic shape (path, rect, circle, \
         ellipse, polygon, polyline, line)",
        .path.display()
    )]
    NotAShape {
        path: std::path::PathBuf,
        id: String,
        tag: String,
    },
    #[error(
        "element \"{id}\" (<{tag}>) of {} has no drawable path: the SVG reader dropped it (zero \
         width, height or radius, too few points, display:none, or inside <defs>)",
        .path.display()
    )]
    NoDrawablePath {
        path: std::path::PathBuf,
        id: String,
        tag: String,
    },
    #[error("element \"{id}\" of {}: {problem}", .path.display())]
    Element {
        path: std::path::PathBuf,
        id: String,
        #[source]
        problem: Box<SvgProblem>,
    },
}

fn near_text(near: &Option<String>) -> String {
    match near {
        Some(text) => format!(" (at \"{text}\")"),
        None => " (the data ends inside a command)".to_string(),
    }
}

fn id_list(present: &[String], total: usize) -> String {
    if present.is_empty() {
        return "it has no element with an id".to_string();
    }
    let quoted: Vec<String> = present.iter().map(|id| format!("\"{id}\"")).collect();
    let more = total - present.len();
    let rest = if more > 0 {
        format!(" and {more} more")
    } else {
        String::new()
    };
    format!("its ids are {}{rest}", quoted.join(", "))
}

/// Flattens the SVG path data `d` ("M … Z": lines, H/V, cubic/quadratic Béziers incl. S/T,
/// elliptical arcs A, relative and absolute) into a closed polyline whose chord error is at most
/// `tolerance` (scene units = SVG user units, coordinates taken as they are, no y flip).
///
/// The polyline does not repeat its first point, has no consecutive (near-)duplicates and at
/// least 3 points around a non-zero area. An unclosed path whose end is within `tolerance` of its
/// start counts as closed.
pub(crate) fn path_outline(d: &str, tolerance: f64) -> Result<Vec<C64>, SvgProblem> {
    check_tolerance(tolerance)?;
    outline(parse_path_data(d)?, tolerance)
}

fn check_tolerance(tolerance: f64) -> Result<(), SvgProblem> {
    if tolerance.is_finite() && tolerance > 0.0 {
        Ok(())
    } else {
        Err(SvgProblem::BadTolerance(tolerance))
    }
}

/// The checked, flattened polyline of the one closed subpath in `subpaths`.
fn outline(subpaths: Vec<Subpath>, tolerance: f64) -> Result<Vec<C64>, SvgProblem> {
    // A lone moveto draws nothing, so it is no subpath of the boundary.
    let mut drawn: Vec<Subpath> = subpaths
        .into_iter()
        .filter(|s| !s.pieces.is_empty())
        .collect();
    let subpath = match drawn.len() {
        0 => return Err(SvgProblem::Empty),
        1 => drawn.pop().expect("one subpath"),
        count => return Err(SvgProblem::Subpaths { count }),
    };
    check_values(&subpath)?;
    let end = subpath.pieces.last().expect("drawn").curve.end();
    if !subpath.closed && end.distance(subpath.start) > tolerance {
        return Err(SvgProblem::NotClosed {
            start: C64::new(subpath.start.x, subpath.start.y),
            end: C64::new(end.x, end.y),
        });
    }
    let hull = subpath.pieces.iter().flat_map(|p| p.curve.hull());
    let size = extent(std::iter::once(subpath.start).chain(hull));
    if tolerance < MIN_RELATIVE_TOLERANCE * size {
        return Err(SvgProblem::ToleranceTooSmall { tolerance, size });
    }
    let points = flatten(&subpath, tolerance)?;
    let size = extent(points.iter().copied());
    let points = without_duplicates(points, DUPLICATE_RELATIVE * size);
    let area = shoelace_area(&points);
    if points.len() < 3 || area.abs() <= ZERO_AREA_RELATIVE * size * size {
        return Err(SvgProblem::Degenerate {
            points: points.len(),
            area,
        });
    }
    Ok(points.iter().map(|p| C64::new(p.x, p.y)).collect())
}

fn check_values(subpath: &Subpath) -> Result<(), SvgProblem> {
    let start = (subpath.start_segment, 'M', vec![subpath.start]);
    let pieces = subpath
        .pieces
        .iter()
        .map(|p| (p.segment, p.command, p.curve.points()));
    for (segment, command, points) in std::iter::once(start).chain(pieces) {
        for value in points.iter().flat_map(|p| [p.x, p.y]) {
            if !value.is_finite() {
                return Err(SvgProblem::NonFinite { segment, command });
            }
            if value.abs() > MAX_COORDINATE {
                return Err(SvgProblem::TooLarge {
                    segment,
                    command,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// The diagonal of the bounding box.
fn extent(points: impl Iterator<Item = Point>) -> f64 {
    let mut rect: Option<kurbo::Rect> = None;
    for p in points {
        rect = Some(rect.map_or(kurbo::Rect::from_points(p, p), |r| r.union_pt(p)));
    }
    rect.map_or(0.0, |r| r.width().hypot(r.height()))
}

/// The subpath's vertices, from its start; the closing chord back to the start is implied.
fn flatten(subpath: &Subpath, tolerance: f64) -> Result<Vec<Point>, SvgProblem> {
    let too_many = SvgProblem::TooManyPoints { tolerance };
    let mut points = vec![subpath.start];
    let mut from = subpath.start;
    for piece in &subpath.pieces {
        match piece.curve {
            Curve::Line(p) => points.push(p),
            Curve::Quad(p1, p) => {
                flatten_bezier(from, PathEl::QuadTo(p1, p), tolerance, &mut points)
            }
            Curve::Cubic(p1, p2, p) => {
                flatten_bezier(from, PathEl::CurveTo(p1, p2, p), tolerance, &mut points);
            }
            Curve::Arc(arc, p) => {
                let r = arc.radii.x.max(arc.radii.y);
                let step = (8.0 * tolerance / r).sqrt();
                let n = (arc.sweep_angle.abs() / step).ceil().max(1.0);
                if points.len() as f64 + n > MAX_POINTS as f64 {
                    return Err(too_many);
                }
                let n = n as usize;
                let angles =
                    (1..n).map(|k| arc.start_angle + arc.sweep_angle * k as f64 / n as f64);
                points.extend(angles.map(|theta| ellipse_point(&arc, theta)));
                // The exact end, not its rounded centre-form image, so pieces join exactly.
                points.push(p);
            }
        }
        if points.len() > MAX_POINTS {
            return Err(too_many);
        }
        from = piece.curve.end();
    }
    Ok(points)
}

/// Appends the flattening of the Bézier `el` from `from`, without `from` itself.
fn flatten_bezier(from: Point, el: PathEl, tolerance: f64, points: &mut Vec<Point>) {
    kurbo::flatten([PathEl::MoveTo(from), el], tolerance, |el| {
        if let PathEl::LineTo(p) = el {
            points.push(p);
        }
    });
}

fn ellipse_point(arc: &kurbo::Arc, theta: f64) -> Point {
    let (u, v) = (arc.radii.x * theta.cos(), arc.radii.y * theta.sin());
    let (sin, cos) = arc.x_rotation.sin_cos();
    arc.center + Vec2::new(cos * u - sin * v, sin * u + cos * v)
}

/// Drops consecutive points within `eps` of each other, and final points back on the first.
fn without_duplicates(points: Vec<Point>, eps: f64) -> Vec<Point> {
    let mut kept: Vec<Point> = Vec::with_capacity(points.len());
    for p in points {
        if kept.last().is_none_or(|q| q.distance(p) > eps) {
            kept.push(p);
        }
    }
    while kept.len() > 1 && kept[kept.len() - 1].distance(kept[0]) <= eps {
        kept.pop();
    }
    kept
}

/// Signed area of the closed polygon (positive counter-clockwise in x-right, y-up axes).
fn shoelace_area(points: &[Point]) -> f64 {
    let Some(&origin) = points.first() else {
        return 0.0;
    };
    // Relative to the first point, so far-off coordinates do not cancel digits away.
    let twice: f64 = points
        .iter()
        .zip(points.iter().cycle().skip(1))
        .map(|(a, b)| (*a - origin).cross(*b - origin))
        .sum();
    0.5 * twice
}
