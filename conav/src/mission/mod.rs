//! Missions: a scene's robots driven to its goal on one conformal map, with the checks that
//! make the result trustworthy.
//!
//! * [`params`] — [`MissionParams`]: integration and verification settings with defaults.
//! * [`error`] — [`MissionError`], naming the robot (`robots[2]`).
//! * [`lyapunov`] — [`LyapunovCheck`]: is V non-increasing along the samples, up to a tolerance.
//! * [`outcome`] — [`RobotRun`] and [`RunSummary`]: one robot's record and its summary.
//! * [`plan`] — [`Mission`]: the navigation function built once, robots run in parallel,
//!   the critical-point check of the exponent.

pub mod error;
pub mod lyapunov;
pub mod outcome;
pub mod params;
pub mod plan;

pub use error::{MissionError, RobotError};
pub use lyapunov::LyapunovCheck;
pub use outcome::{BoundaryClearance, RobotRun, RunSummary};
pub use params::{
    DEFAULT_LYAPUNOV_RTOL, DEFAULT_SLOWDOWN_FRACTION, MissionParams, exponent_from_spec,
};
pub use plan::Mission;
