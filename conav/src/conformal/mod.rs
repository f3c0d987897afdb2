//! The conformal engine: workspace → sphere world.
//!
//! * [`spectral`] — FFT conjugation and differentiation of periodic samples.
//! * [`neumann`] — Neumann-kernel Nyström discretisation and the Riemann–Hilbert solve.
//! * [`barycentric`] — barycentric Cauchy formulas for values off the boundary.
//! * [`simply`] — interior and exterior maps of one Jordan curve.
//! * [`nodes`] — how many nodes each boundary gets.
//! * [`koebe`] — the Koebe-type iteration composing simply connected maps (sweep and driver).
//! * [`map`] — [`ConformalMap`]: the result on a validated region, behind `Transformation`.

pub mod barycentric;
pub mod koebe;
pub mod map;
pub mod neumann;
pub mod nodes;
pub mod simply;
pub mod spectral;

pub use koebe::{ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress, Termination};
pub use map::{ConformalMap, MapError};
pub use nodes::NodeCount;
