//! Simulation settings with documented defaults.

use super::record::SimError;

/// Default final time.
pub const DEFAULT_T_MAX: f64 = 200.0;
/// Default goal tolerance |x − x_d| (workspace units).
pub const DEFAULT_GOAL_TOLERANCE: f64 = 1e-6;
/// Default velocity tolerance |ẋ| for the dynamic model to count as arrived.
pub const DEFAULT_VELOCITY_TOLERANCE: f64 = 1e-6;
/// Default relative tolerance of the local error.
pub const DEFAULT_RTOL: f64 = 1e-6;
/// Default absolute tolerance of the local error (below the goal tolerance, so the arrival is
/// resolved).
pub const DEFAULT_ATOL: f64 = 1e-9;

/// Settings of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SimParams {
    /// Final time. Default [`DEFAULT_T_MAX`] = 200.
    pub t_max: f64,
    /// Arrival when |x − x_d| ≤ this. Default [`DEFAULT_GOAL_TOLERANCE`] = 1e-6.
    pub goal_tolerance: f64,
    /// Dynamic model: arrival also needs |ẋ| ≤ this. Default [`DEFAULT_VELOCITY_TOLERANCE`] = 1e-6.
    pub velocity_tolerance: f64,
    /// Relative local-error tolerance. Default [`DEFAULT_RTOL`] = 1e-6.
    pub rtol: f64,
    /// Absolute local-error tolerance. Default [`DEFAULT_ATOL`] = 1e-9.
    pub atol: f64,
    /// First step; `None` chooses it from f and its change (Hairer's heuristic). Default `None`.
    pub initial_step: Option<f64>,
    /// Largest step. Default ∞.
    pub max_step: f64,
    /// A step smaller than this, or too small to advance t, is an error (`StepSizeUnderflow`).
    /// Default 1e-20: steps are legitimately tiny where the field is huge near a boundary and
    /// the safety test allows only a tiny displacement.
    pub min_step: f64,
    /// No stage point of a step may be farther from the step's start than this fraction of the
    /// start's smallest clearance, so the straight segments between samples stay in the free
    /// space (a ball of radius = clearance around a free point is free). Default 0.5; must be in
    /// (0, 1).
    pub clearance_fraction: f64,
    /// Stalled when, away from the goal (and, for the dynamic model, with |ẋ| ≤
    /// `velocity_tolerance`), the Lyapunov function has decreased by at most
    /// `stall_rtol` (relative) over the last `stall_window` time units. Default 10.
    pub stall_window: f64,
    /// … or over the last `stall_steps` accepted steps (a robot held at a saddle by tiny
    /// stability-limited steps of a stiff speed-normalised field). Default 1000.
    pub stall_steps: usize,
    /// See `stall_window`. Default 1e-12 (≈ 10⁴ rounding units of V).
    pub stall_rtol: f64,
    /// Accepted plus rejected steps before stopping with `StepLimit`. Default 1 000 000.
    pub max_steps: usize,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            t_max: DEFAULT_T_MAX,
            goal_tolerance: DEFAULT_GOAL_TOLERANCE,
            velocity_tolerance: DEFAULT_VELOCITY_TOLERANCE,
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            initial_step: None,
            max_step: f64::INFINITY,
            min_step: 1e-20,
            clearance_fraction: 0.5,
            stall_window: 10.0,
            stall_steps: 1000,
            stall_rtol: 1e-12,
            max_steps: 1_000_000,
        }
    }
}

impl SimParams {
    /// Checks every field; the error names the field.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name: &'static str, value: f64, requirement: &'static str| {
            Err(SimError::InvalidParams {
                name,
                value,
                requirement,
            })
        };
        let pos = |v: f64| v > 0.0 && v.is_finite();
        if !pos(self.t_max) {
            return bad("t_max", self.t_max, "positive and finite");
        }
        if !pos(self.goal_tolerance) {
            return bad("goal_tolerance", self.goal_tolerance, "positive and finite");
        }
        if !pos(self.velocity_tolerance) {
            return bad(
                "velocity_tolerance",
                self.velocity_tolerance,
                "positive and finite",
            );
        }
        if !(self.rtol >= 0.0 && self.rtol.is_finite()) {
            return bad("rtol", self.rtol, "non-negative and finite");
        }
        if !pos(self.atol) {
            return bad("atol", self.atol, "positive and finite");
        }
        if let Some(h) = self.initial_step
            && !pos(h)
        {
            return bad("initial_step", h, "positive and finite");
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step", self.max_step, "positive (∞ allowed)");
        }
        if !(pos(self.min_step) && self.min_step <= self.max_step) {
            return bad("min_step", self.min_step, "positive, finite and ≤ max_step");
        }
        if !(self.clearance_fraction > 0.0 && self.clearance_fraction < 1.0) {
            return bad("clearance_fraction", self.clearance_fraction, "in (0, 1)");
        }
        if !pos(self.stall_window) {
            return bad("stall_window", self.stall_window, "positive and finite");
        }
        if !(self.stall_rtol >= 0.0 && self.stall_rtol.is_finite()) {
            return bad("stall_rtol", self.stall_rtol, "non-negative and finite");
        }
        if self.stall_steps == 0 {
            return bad("stall_steps", 0.0, "at least 1");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "at least 1");
        }
        Ok(())
    }
}
