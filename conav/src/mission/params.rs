//! Settings of a mission beyond the scene file: integration accuracy, the slow-down radius of
//! speed-normalised robots and the tolerance of the Lyapunov check, with documented defaults.

use super::error::MissionError;
use crate::navigation::MAX_EXPONENT;
use crate::scene::SimulationSpec;
use crate::sim::SimParams;
use crate::sim::params::{DEFAULT_ATOL, DEFAULT_RTOL, DEFAULT_VELOCITY_TOLERANCE};

/// Default slow-down radius of speed-normalised robots, as a fraction of the workspace
/// diameter ([`crate::geometry::Region::diameter`]): 2 % (≈ 0.04 on the paper scenes), so a
/// robot cruises at its speed until it is close to the goal and then converges exponentially
/// at rate ≈ speed / radius.
pub const DEFAULT_SLOWDOWN_FRACTION: f64 = 0.02;

/// Default tolerance of the Lyapunov check, relative to the initial value V(0): the largest
/// increase of V between consecutive samples may be at most 1e-10 · V(0). The samples are exact
/// values of V at the integrated positions, but the integrated path differs from the true one
/// by the local error (rtol 1e-6), so where V is flat (a dynamic robot turning, a robot near a
/// saddle) V can rise by a few rounding-sized amounts; 1e-10 is far above that and far below
/// any real increase.
pub const DEFAULT_LYAPUNOV_RTOL: f64 = 1e-10;

/// Settings of [`super::Mission`]. The time limit and the goal tolerance come from the scene's
/// [`SimulationSpec`].
#[derive(Clone, Debug, PartialEq)]
pub struct MissionParams {
    /// Relative local-error tolerance of the integrator. Default [`DEFAULT_RTOL`] = 1e-6.
    pub rtol: f64,
    /// Absolute local-error tolerance. Default [`DEFAULT_ATOL`] = 1e-9.
    pub atol: f64,
    /// Dynamic robots have arrived when also |ẋ| ≤ this. Default
    /// [`DEFAULT_VELOCITY_TOLERANCE`] = 1e-6.
    pub velocity_tolerance: f64,
    /// Step budget (accepted + rejected) per robot. Default 1 000 000.
    pub max_steps: usize,
    /// Slow-down radius of speed-normalised robots as a fraction of the workspace diameter.
    /// Default [`DEFAULT_SLOWDOWN_FRACTION`].
    pub slowdown_fraction: f64,
    /// Tolerance of the Lyapunov check relative to V(0). Default [`DEFAULT_LYAPUNOV_RTOL`].
    pub lyapunov_rtol: f64,
}

impl Default for MissionParams {
    fn default() -> Self {
        MissionParams {
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            velocity_tolerance: DEFAULT_VELOCITY_TOLERANCE,
            max_steps: SimParams::default().max_steps,
            slowdown_fraction: DEFAULT_SLOWDOWN_FRACTION,
            lyapunov_rtol: DEFAULT_LYAPUNOV_RTOL,
        }
    }
}

impl MissionParams {
    /// The simulator settings for the scene's limits `spec` (validated by the simulator).
    pub fn sim_params(&self, spec: &SimulationSpec) -> SimParams {
        SimParams {
            t_max: spec.t_max,
            goal_tolerance: spec.goal_tolerance,
            velocity_tolerance: self.velocity_tolerance,
            rtol: self.rtol,
            atol: self.atol,
            max_steps: self.max_steps,
            ..SimParams::default()
        }
    }

    /// Checks the fields the simulator does not see.
    pub(crate) fn validate(&self) -> Result<(), MissionError> {
        let bad = |name: &'static str, value: f64| MissionError::InvalidParams {
            name,
            value,
            requirement: "positive and finite",
        };
        if !(self.slowdown_fraction > 0.0 && self.slowdown_fraction.is_finite()) {
            return Err(bad("slowdown_fraction", self.slowdown_fraction));
        }
        if !(self.lyapunov_rtol >= 0.0 && self.lyapunov_rtol.is_finite()) {
            return Err(MissionError::InvalidParams {
                name: "lyapunov_rtol",
                value: self.lyapunov_rtol,
                requirement: "non-negative and finite",
            });
        }
        Ok(())
    }
}

/// The navigation exponent of a scene (`navigation.k`, a number ≥ 1) as the integer the
/// navigation function takes: an error unless it is a whole number in 1..=[`MAX_EXPONENT`].
pub fn exponent_from_spec(k: f64) -> Result<u32, MissionError> {
    if k.fract() == 0.0 && (1.0..=MAX_EXPONENT as f64).contains(&k) {
        Ok(k as u32)
    } else {
        Err(MissionError::InvalidExponent { k })
    }
}
