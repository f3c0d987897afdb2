//! The conformal engine: workspace → sphere world.
//!
//! * [`spectral`] — FFT conjugation and differentiation of periodic samples.
//! * [`neumann`] — Neumann-kernel Nyström discretisation and the Riemann–Hilbert solve.
//! * [`barycentric`] — barycentric Cauchy formulas for values off the boundary.
//! * [`simply`] — interior and exterior maps of one Jordan curve.
//! * [`nodes`] — how many nodes each boundary gets.
//! * [`koebe`] — the Koebe-type iteration composing simply connected maps (sweep and driver).

pub mod barycentric;
pub mod koebe;
pub mod neumann;
pub mod nodes;
pub mod simply;
pub mod spectral;

pub use koebe::{ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress, Termination};
pub use nodes::NodeCount;
