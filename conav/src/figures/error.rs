//! Errors of figure building.

use crate::conformal::MapError;
use crate::plot::PlotError;

/// Why a figure could not be built.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The plot rejected the data (bounds, a non-finite curve point, …).
    #[error("figure: {0}")]
    Plot(#[from] PlotError),
    /// The conformal map for a figure could not be built.
    #[error("conformal map: {0}")]
    Map(#[from] MapError),
    /// The map iteration reported no step of the first sweep.
    #[error("the map iteration reported no step of sweep 1 (was the observer connected?)")]
    NoSweep,
}
