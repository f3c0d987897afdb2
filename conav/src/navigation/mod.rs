//! Navigation functions on the sphere world (Koditschek–Rimon or harmonic), pulled back through
//! the map.
//!
//! * [`function`] — φ = γ/(γᵏ + β)^{1/k} on a sphere world, with gradient and Hessian.
//! * [`harmonic`] — φ_H = e^{−2g}, g the Green's function with pole at the goal (no parameter).
//! * [`green`] — g of a sphere world: Laurent series per circle, collocation, one LU per world.
//! * [`choice`] — [`SphereFunction`]: the function in use, chosen by [`FunctionKind`].
//! * [`pullback`] — φ ∘ T on the workspace for a workspace goal (T(goal) computed once).
//! * [`critical`] — the check that an exponent k leaves no spurious minimum, and the choice of k.
//! * [`error`] — construction errors.
//! * `testing` — exact maps for tests and benchmarks (hidden, not a supported API).

pub mod choice;
pub mod critical;
pub mod error;
pub mod function;
pub mod green;
pub mod harmonic;
pub mod pullback;
#[doc(hidden)]
pub mod testing;

pub use choice::{FunctionKind, SphereField, SphereFunction};
pub use critical::{
    CriticalKind, CriticalPoint, CriticalPointParams, CriticalPointReport, DescentSummary,
    ExponentChoice, check_critical_points, choose_exponent,
};
pub use error::{NavigationError, ObstacleDefect};
pub use function::{DEFAULT_EXPONENT, MAX_EXPONENT, NavJet, NavValue, NavigationFunction, Sym2};
pub use harmonic::HarmonicFunction;
pub use pullback::{PulledBack, PulledValue};
