//! Feedback laws driving robots down the pulled-back navigation function.
//!
//! * [`model`] — kinematic and dynamic robot models with gains, mass, damping, speed profile
//!   (the dynamic one speed-normalised by a barrier potential and a cruise damping).
//! * [`query`] — one evaluation of a law: T, T′, ∇φ and the control input (the hot path).
//! * [`steering`] — [`SteeringField`]: φ̃, ∇φ̃ and its Hessian (from T″), for unicycle laws.
//! * [`unicycle`] — differential-drive robots: descent with limits, final-pose hand-over.
//! * [`realtime`] — [`Controller`]: one allocation-free call from a robot's state to its command.

pub mod model;
pub mod query;
pub mod realtime;
pub mod steering;
pub mod unicycle;

pub use model::{
    ControlError, DEFAULT_BARRIER_OFFSET, DEFAULT_GAIN, DEFAULT_SPEED_FLOOR, Dynamic, Kinematic,
    RobotModel, SpeedProfile,
};
pub use query::ControlQuery;
pub use realtime::{Command, Controller, ControllerError, RobotState};
pub use steering::{FieldJet, SteeringField};
pub use unicycle::{Phase, Pose, Unicycle, UnicycleCommand, UnicycleLaw};
