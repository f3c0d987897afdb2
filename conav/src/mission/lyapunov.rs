//! The Lyapunov check of a run: V (φ∘T for a kinematic robot, the energy K φ∘T + ½ m |ẋ|² for a
//! dynamic one) must not increase along the accepted samples, up to a tolerance relative to V(0)
//! (see [`super::DEFAULT_LYAPUNOV_RTOL`] for why a tolerance is needed at all).

use crate::sim::Sample;

/// The result of checking V along a run's samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LyapunovCheck {
    /// Number of samples checked (the start and every accepted step).
    pub samples: usize,
    /// V at the start.
    pub initial: f64,
    /// V at the end.
    pub last: f64,
    /// The largest increase V_{j+1} − V_j between consecutive samples (negative when V
    /// decreased at every step; 0 for fewer than two samples; NaN if a value is NaN).
    pub max_increase: f64,
    /// The sample index j + 1 of that increase (0 when there is none).
    pub max_increase_at: usize,
    /// The allowed increase: `lyapunov_rtol` · |V(0)|.
    pub tolerance: f64,
    /// `max_increase ≤ tolerance` and every value finite.
    pub non_increasing: bool,
}

impl LyapunovCheck {
    /// Checks `samples` with the tolerance `rtol` · |V(0)|.
    pub fn of(samples: &[Sample], rtol: f64) -> LyapunovCheck {
        let initial = samples.first().map_or(f64::NAN, |s| s.lyapunov);
        let last = samples.last().map_or(f64::NAN, |s| s.lyapunov);
        let mut max_increase = if samples.len() < 2 {
            0.0
        } else {
            f64::NEG_INFINITY
        };
        let mut max_increase_at = 0;
        let mut finite = samples.iter().all(|s| s.lyapunov.is_finite());
        for (j, w) in samples.windows(2).enumerate() {
            let increase = w[1].lyapunov - w[0].lyapunov;
            if increase.is_nan() {
                finite = false;
            } else if increase > max_increase {
                max_increase = increase;
                max_increase_at = j + 1;
            }
        }
        if !finite {
            max_increase = f64::NAN;
        }
        let tolerance = rtol * initial.abs();
        LyapunovCheck {
            samples: samples.len(),
            initial,
            last,
            max_increase,
            max_increase_at,
            tolerance,
            non_increasing: finite && max_increase <= tolerance,
        }
    }
}
