//! The error type of the plot module.

use std::path::PathBuf;

/// Why a figure could not be built, drawn, rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The requested world bounds are empty, inverted or not finite.
    #[error(
        "invalid plot bounds x ∈ [{x_min}, {x_max}], y ∈ [{y_min}, {y_max}]: \
         each range must be finite with min < max"
    )]
    InvalidBounds {
        x_min: f64,
        x_max: f64,
        y_min: f64,
        y_max: f64,
    },
    /// A point that must be drawn exactly (a vertex of a closed curve, a marker, a label anchor)
    /// is NaN or infinite.
    #[error(
        "{item} has a non-finite point at index {index}; closed curves, markers and labels \
         need finite coordinates (only polylines may contain NaN, which breaks the line)"
    )]
    NonFinitePoint { item: String, index: usize },
    /// A closed curve has too few points to enclose anything.
    #[error("{item} has {points} point(s); a closed curve needs at least 3")]
    DegenerateCurve { item: String, points: usize },
    /// The file stem for [`crate::plot::Figure::save`] is empty or contains a path separator.
    #[error(
        "invalid file stem {stem:?}: it must be a plain, non-empty file name without '/' or '\\'"
    )]
    InvalidStem { stem: String },
    /// plotters failed while drawing the SVG document.
    #[error("drawing the figure failed: {0}")]
    Draw(String),
    /// The SVG document could not be parsed for rasterisation (a bug in this module).
    #[error("the figure's SVG could not be parsed for PNG rendering: {0}")]
    Svg(String),
    /// The PNG image could not be allocated or encoded.
    #[error("PNG rendering failed: {0}")]
    Png(String),
    /// Writing an output file failed. A file already at `path` is untouched and no partial file
    /// is left behind.
    #[error("cannot write {path}: {source}", path = .path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}
