//! The conformal engine: workspace → sphere world.
//!
//! * [`spectral`] — FFT conjugation and differentiation of periodic samples.
//! * [`neumann`] — Neumann-kernel Nyström discretisation and the Riemann–Hilbert solve.
//! * [`simply`] — interior and exterior maps of one Jordan curve.
//! * [`nodes`] — how many nodes each boundary gets.
//! * [`grading`] — graded node placement: a reparametrisation t = τ(u) following curvature and gaps.
//! * [`cauchy`] — the barycentric formula laid out for SIMD (the hot loop of every evaluation).
//! * [`cells`] — a quadtree over a Cauchy sum's nodes: near panels directly, the rest by a series.
//! * [`local`] — the far nodes' part of a Cauchy sum as a series about a cell's centre.
//! * [`compact`] — T, T′ and a guess of T⁻¹ from the final boundary data (resampled).
//! * [`second`] — T″ from the same boundary data: one more Cauchy sum (of T′ and T″).
//! * [`koebe`] — the Koebe-type iteration: parameters, report, errors, the driver and `ComposedMap`.
//! * `sweep` (private) — one build at fixed node counts: carried state, sweeps, probe, circle fits.
//! * [`agreement`] — the build's check of its compact evaluator against the composition.
//! * [`inverse`] — T⁻¹ by Newton's method from a w-plane Cauchy guess.
//! * [`map`] — [`ConformalMap`]: the result on a validated region, behind `Transformation`.
//! * [`fingerprint`] — a hash and samples of a region's geometry, for saved maps.
//! * [`saved`] — saving and loading maps (versioned JSON with fingerprint and checksum).

pub mod agreement;
pub mod cauchy;
pub mod cells;
pub mod compact;
pub mod fingerprint;
pub mod grading;
pub mod inverse;
pub mod koebe;
pub mod local;
pub mod map;
pub mod neumann;
pub mod nodes;
pub mod saved;
pub mod second;
pub mod simply;
pub mod spectral;
mod sweep;

pub use agreement::{Agreement, AgreementParams, CompactReport};
pub use compact::{BoundaryCompaction, CompactMap, Resampling};
pub use inverse::{InverseError, InverseParams, InverseValue};
pub use koebe::{ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress, Termination};
pub use map::{ConformalMap, MapError};
pub use nodes::NodeCount;
pub use saved::{LoadError, SaveError};
