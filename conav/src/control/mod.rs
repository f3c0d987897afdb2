//! Feedback laws driving robots down the pulled-back navigation function.
//!
//! * [`model`] — kinematic and dynamic robot models with gains, mass, damping, speed profile.
//! * [`query`] — one evaluation of a law: T, T′, ∇φ and the control input (the hot path).

pub mod model;
pub mod query;

pub use model::{
    ControlError, DEFAULT_GAIN, DEFAULT_SPEED_FLOOR, Dynamic, Kinematic, RobotModel, SpeedProfile,
};
pub use query::ControlQuery;
