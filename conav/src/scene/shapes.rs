//! Shape tables of a scene file → [`Shape`]s. Parameter checks are the shape constructors'
//! own; their errors are tagged with the table (`obstacles[2]`).

use super::error::SceneProblem;
use super::spec::ShapeTable;
use super::svg;
use crate::C64;
use crate::geometry::SmoothCurve;
use crate::geometry::polygon::sigma_for_corner_radius;
use crate::geometry::{
    Circle, Ellipse, Fourier, FourierTerm, InvertedEllipse, LetterC, Polar, RadiusTerm, Shape,
    ShapeError, rounded_polygon,
};
use std::path::Path;

/// Largest |k| accepted for a Fourier or polar term (far beyond anything resolvable).
const MAX_FREQUENCY: f64 = 4096.0;

/// Default rounding of an SVG outline, as a fraction of its bounding-box diagonal.
pub const SVG_CORNER_RADIUS_RELATIVE: f64 = 0.01;

/// The shape described by `table`, named `field` in errors; files are relative to `base`.
pub(crate) fn to_shape(
    table: &ShapeTable,
    field: &str,
    base: &Path,
) -> Result<Shape, SceneProblem> {
    let tag = |error: ShapeError| SceneProblem::Shape {
        field: field.to_string(),
        error,
    };
    let point = |[x, y]: [f64; 2]| C64::new(x, y);
    Ok(match table {
        ShapeTable::Circle { center, radius } => {
            Circle::new(point(*center), *radius).map_err(tag)?.into()
        }
        ShapeTable::Ellipse {
            center,
            semi_axes,
            angle,
        } => Ellipse::new(point(*center), *semi_axes, *angle)
            .map_err(tag)?
            .into(),
        ShapeTable::Polar { center, radius } => {
            let mut terms = Vec::with_capacity(radius.len());
            for (i, &[k, a, b]) in radius.iter().enumerate() {
                let k = frequency(k, &format!("{field}.radius[{i}] (k)"))?;
                if k < 0 {
                    return Err(SceneProblem::OutOfRange {
                        field: format!("{field}.radius[{i}] (k)"),
                        value: f64::from(k),
                        expected: "must be ≥ 0 (r(t) is a real Fourier series in cos kt, sin kt)",
                    });
                }
                terms.push(RadiusTerm {
                    k: k.unsigned_abs(),
                    a,
                    b,
                });
            }
            Polar::new(point(*center), &terms).map_err(tag)?.into()
        }
        ShapeTable::Fourier { coefficients } => {
            let mut terms = Vec::with_capacity(coefficients.len());
            for (i, &[k, re, im]) in coefficients.iter().enumerate() {
                let k = frequency(k, &format!("{field}.coefficients[{i}] (k)"))?;
                terms.push(FourierTerm {
                    k,
                    c: C64::new(re, im),
                });
            }
            Fourier::new(&terms).map_err(tag)?.into()
        }
        ShapeTable::InvertedEllipse {
            center,
            semi_axes,
            angle,
        } => InvertedEllipse::new(point(*center), *semi_axes, *angle)
            .map_err(tag)?
            .into(),
        ShapeTable::Polygon {
            vertices,
            corner_radius,
        } => {
            let vertices: Vec<C64> = vertices.iter().map(|&v| point(v)).collect();
            rounded_polygon(&vertices, *corner_radius)
                .map_err(tag)?
                .into()
        }
        ShapeTable::Svg {
            path,
            file,
            id,
            corner_radius,
            tolerance,
        } => svg_shape(
            field,
            base,
            path.as_deref(),
            file.as_deref(),
            id.as_deref(),
            *corner_radius,
            *tolerance,
        )?,
        ShapeTable::LetterC {
            center,
            radius,
            half_width,
            opening,
            angle,
        } => LetterC::new(point(*center), *radius, *half_width, *opening, *angle)
            .map_err(tag)?
            .into(),
    })
}

/// An SVG outline, flattened and rounded.
fn svg_shape(
    field: &str,
    base: &Path,
    path: Option<&str>,
    file: Option<&str>,
    id: Option<&str>,
    corner_radius: Option<f64>,
    tolerance: Option<f64>,
) -> Result<Shape, SceneProblem> {
    let tolerance = tolerance.unwrap_or(svg::DEFAULT_TOLERANCE);
    let problem = |error: svg::SvgProblem| SceneProblem::Svg {
        field: field.to_string(),
        message: error.to_string(),
    };
    let outline = match (path, file, id) {
        (Some(d), None, None) => svg::path_outline(d, tolerance).map_err(problem)?,
        (None, Some(file), Some(id)) => {
            svg::file_outline(&base.join(file), id, tolerance).map_err(problem)?
        }
        _ => {
            return Err(SceneProblem::Svg {
                field: field.to_string(),
                message: "give either `path` (SVG path data) or both `file` and `id`".to_string(),
            });
        }
    };
    let size = crate::geometry::BoundingBox::of_points(&outline).diagonal();
    let corner_radius = match corner_radius {
        Some(r) => r,
        None => SVG_CORNER_RADIUS_RELATIVE * size,
    };
    let tag = |error: ShapeError| SceneProblem::Shape {
        field: field.to_string(),
        error,
    };
    if !(corner_radius.is_finite() && corner_radius > 0.0) {
        return Err(tag(ShapeError::NotPositive {
            shape: "svg",
            parameter: "corner_radius".to_string(),
            value: corner_radius,
        }));
    }
    SmoothCurve::smoothed_polyline("svg", &outline, sigma_for_corner_radius(corner_radius))
        .map(Shape::from)
        .map_err(tag)
}

/// An integer frequency k given as a TOML number.
fn frequency(k: f64, field: &str) -> Result<i32, SceneProblem> {
    if !k.is_finite() {
        return Err(SceneProblem::NotFinite {
            field: field.to_string(),
            value: k,
        });
    }
    if k.fract() != 0.0 || k.abs() > MAX_FREQUENCY {
        return Err(SceneProblem::NotInteger {
            field: field.to_string(),
            value: k,
        });
    }
    Ok(k as i32)
}
