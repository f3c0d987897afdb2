//! What a run returns: samples, stop reason, safety and work counts; and what can go wrong.

use crate::C64;
use crate::transform::{BoundaryRole, EvalError, Location};

/// Initial state of a run: position and velocity (the velocity must be zero for the kinematic
/// model; Proposition 5 assumes zero initial velocity for the dynamic one but any is accepted).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    pub position: C64,
    pub velocity: C64,
}

impl From<C64> for Start {
    /// At rest at the given position.
    fn from(position: C64) -> Self {
        Start {
            position,
            velocity: C64::new(0.0, 0.0),
        }
    }
}

/// The state at one accepted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// Position.
    pub x: C64,
    /// Velocity ẋ (for the kinematic model: the control input u(x)).
    pub v: C64,
    /// φ(T(x)).
    pub phi: f64,
    /// The Lyapunov function: φ(T(x)) (kinematic) or K φ(T(x)) + ½ m |ẋ|² (dynamic).
    pub lyapunov: f64,
}

/// A unicycle's heading and commands at one sample (beside [`Sample`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseSample {
    /// Heading θ (radians, not wrapped: the integrated angle).
    pub theta: f64,
    /// Forward speed v.
    pub v: f64,
    /// Turn rate ω.
    pub omega: f64,
}

/// Why a run ended (normally).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// |x − x_d| ≤ goal tolerance (and |ẋ| ≤ velocity tolerance for the dynamic model).
    GoalReached,
    /// t reached t_max first.
    TimeLimit,
    /// The Lyapunov function stopped decreasing away from the goal: the robot sits at a saddle
    /// (started on its stable manifold) or another equilibrium.
    Stalled,
    /// The step budget `max_steps` ran out.
    StepLimit,
    /// The observer asked to stop.
    Cancelled,
}

/// One run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    pub start: Start,
    pub goal: C64,
    pub stop: StopReason,
    /// |x − x_d| at the end.
    pub final_distance: f64,
    /// Smallest clearance from each workspace boundary over all accepted steps (outer first,
    /// then obstacles in order), from `Transformation::clearances`.
    pub min_clearance: Vec<f64>,
    pub final_time: f64,
    pub accepted_steps: usize,
    /// Steps rejected by the error test.
    pub rejected_steps: usize,
    /// Steps rejected by the safety test (a stage point outside, too far, or not evaluable).
    pub unsafe_steps: usize,
    /// Map evaluations (one per stage).
    pub evaluations: usize,
    /// The start and every accepted step.
    pub samples: Vec<Sample>,
    /// For a unicycle, θ, v, ω at each of `samples`; empty for point robots.
    pub poses: Vec<PoseSample>,
}

impl RunRecord {
    pub fn reached_goal(&self) -> bool {
        self.stop == StopReason::GoalReached
    }

    /// The last sample.
    pub fn last(&self) -> &Sample {
        self.samples
            .last()
            .expect("a run record has at least the start sample")
    }

    /// The smallest clearance over all boundaries.
    pub fn overall_min_clearance(&self) -> f64 {
        self.min_clearance
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }
}

/// A run that could not be carried out or lost its guarantee.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("simulation parameter `{name}` = {value} is invalid: it must be {requirement}")]
    InvalidParams {
        name: &'static str,
        value: f64,
        requirement: &'static str,
    },
    #[error(
        "start ({x}, {y}) is not inside the workspace ({location:?}): start in the open free space",
        x = .start.re, y = .start.im
    )]
    StartNotInside { start: C64, location: Location },
    #[error("the controller cannot be evaluated at the start: {0}")]
    StartEval(EvalError),
    #[error(
        "the kinematic model takes no initial velocity (got ({x}, {y})): its velocity is the control input",
        x = .velocity.re, y = .velocity.im
    )]
    VelocityForKinematic { velocity: C64 },
    #[error("a unicycle starts from a pose: use Simulator::run_pose (position and heading)")]
    NeedsPose,
    #[error("only a unicycle starts from a pose: use Simulator::run for point robots")]
    PoseForPointRobot,
    #[error(
        "step size underflow at t = {t}, x = ({x}, {y}): step {h:e} below min_step after {rejections} rejections in a row",
        x = .x.re, y = .x.im
    )]
    StepSizeUnderflow {
        t: f64,
        x: C64,
        h: f64,
        rejections: usize,
    },
    #[error(
        "an accepted step left the workspace at t = {t}, x = ({x}, {y}): clearance {clearance:e} from {boundary}; this is a bug (locate and clearances disagree?)",
        x = .x.re, y = .x.im
    )]
    LeftWorkspace {
        t: f64,
        x: C64,
        boundary: BoundaryRole,
        clearance: f64,
    },
    #[error(
        "non-finite state or field at t = {t}, x = ({x}, {y})",
        x = .x.re, y = .x.im
    )]
    NotFinite { t: f64, x: C64 },
}
