//! Self-measurement on the running machine: how long one evaluation of a built map takes.
//!
//! Over a deterministic set of workspace points (Halton 2, 3 in the bounding box, kept where
//! the region locates them inside; their images for the inverse), each operation runs one
//! untimed warm-up pass and then `passes` timed passes; the reported time is the median of the
//! per-pass averages (robust against a pass disturbed by other work on the machine).
//!
//! * `eval_ns` — (T, T′) by the compact evaluator, no location check ([`ConformalMap::eval_unchecked`]).
//! * `checked_eval_ns` — [`Transformation::eval`]: the same plus the workspace check.
//! * `query_ns` — one kinematic control query ([`Kinematic::query`] on a [`PulledBack`]
//!   navigation function): checked T, T′, ∇φ and the control input u.
//! * `inverse_ns` — T⁻¹ and its derivative ([`ConformalMap::eval_inverse`]).
//!
//! Cost: about (passes + 1) × points × the sum of the four times, plus locating the points
//! (~0.05 s for the defaults on a map with a few obstacles).
//!
//! Layering note: this module uses `navigation` and `control`, which sit above `conformal`;
//! it lives here because it measures a [`ConformalMap`].

use std::hint::black_box;
use std::time::Instant;

use crate::C64;
use crate::conformal::ConformalMap;
use crate::control::{ControlError, DEFAULT_GAIN, Kinematic};
use crate::navigation::{NavigationError, PulledBack};
use crate::transform::{Location, Transformation};

/// Default number of workspace points.
pub const DEFAULT_TIMING_POINTS: usize = 1000;
/// Default number of timed passes.
pub const DEFAULT_TIMING_PASSES: usize = 5;

/// How much to measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TimingParams {
    pub points: usize,
    pub passes: usize,
}

impl Default for TimingParams {
    fn default() -> Self {
        TimingParams {
            points: DEFAULT_TIMING_POINTS,
            passes: DEFAULT_TIMING_PASSES,
        }
    }
}

/// Median times per operation, in nanoseconds (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    pub eval_ns: f64,
    pub checked_eval_ns: f64,
    pub query_ns: f64,
    pub inverse_ns: f64,
    /// Points per pass.
    pub points: usize,
    /// Timed passes per operation.
    pub passes: usize,
}

/// Failure to set up the measurement.
#[derive(Debug, thiserror::Error)]
pub enum TimingError {
    #[error(transparent)]
    Navigation(#[from] NavigationError),
    #[error(transparent)]
    Control(#[from] ControlError),
    #[error("found only {found} of {wanted} workspace points in the bounding box")]
    TooFewPoints { found: usize, wanted: usize },
    #[error("the {operation} failed at ({x}, {y}) during timing: {message}", x = .point.re, y = .point.im)]
    Failed {
        operation: &'static str,
        point: C64,
        message: String,
    },
}

/// Times `map` with the default parameters, for a navigation function with goal `goal` and
/// exponent `k`.
pub fn measure(map: &ConformalMap, goal: C64, k: u32) -> Result<Timing, TimingError> {
    measure_with(map, goal, k, &TimingParams::default())
}

/// Times `map` (see the module documentation).
pub fn measure_with(
    map: &ConformalMap,
    goal: C64,
    k: u32,
    params: &TimingParams,
) -> Result<Timing, TimingError> {
    let nav = PulledBack::new(map, goal, k)?;
    let robot = Kinematic::new(DEFAULT_GAIN)?;
    let zs = workspace_points(map, params.points)?;
    let ws: Vec<C64> = zs.iter().map(|&z| map.eval_unchecked(z).w).collect();
    // Every operation must succeed on these points: a failure is a bug worth reporting, not
    // a fast time.
    for (&z, &w) in zs.iter().zip(&ws) {
        let failed = |operation, message: String| TimingError::Failed {
            operation,
            point: z,
            message,
        };
        robot
            .query(&nav, z)
            .map_err(|e| failed("control query", e.to_string()))?;
        map.eval_inverse(w)
            .map_err(|e| failed("inverse", e.to_string()))?;
    }
    let eval_ns = median_pass_ns(params.passes, &zs, |z| map.eval_unchecked(z).w.re);
    let checked_eval_ns =
        median_pass_ns(params.passes, &zs, |z| map.eval(z).map_or(0.0, |v| v.w.re));
    let query_ns = median_pass_ns(params.passes, &zs, |z| {
        robot.query(&nav, z).map_or(0.0, |q| q.u.re)
    });
    let inverse_ns = median_pass_ns(params.passes, &ws, |w| {
        map.eval_inverse(w).map_or(0.0, |v| v.z.re)
    });
    Ok(Timing {
        eval_ns,
        checked_eval_ns,
        query_ns,
        inverse_ns,
        points: zs.len(),
        passes: params.passes,
    })
}

/// `count` deterministic points of the open workspace.
fn workspace_points(map: &ConformalMap, count: usize) -> Result<Vec<C64>, TimingError> {
    let region = map.region();
    let bbox = region.bounding_box();
    let mut out = Vec::with_capacity(count);
    // Golden-ratio (Kronecker) sequence: deterministic and evenly spread.
    let (a, b) = (0.618_033_988_749_894_9, 0.754_877_666_246_692_7);
    let mut k = 0u32;
    while out.len() < count && k < 100 * count.max(1) as u32 {
        k += 1;
        let (u, v) = ((f64::from(k) * a).fract(), (f64::from(k) * b).fract());
        let z = C64::new(
            bbox.min.re + u * (bbox.max.re - bbox.min.re),
            bbox.min.im + v * (bbox.max.im - bbox.min.im),
        );
        if region.locate(z) == Location::Inside {
            out.push(z);
        }
    }
    if out.len() < count {
        return Err(TimingError::TooFewPoints {
            found: out.len(),
            wanted: count,
        });
    }
    Ok(out)
}

/// Median over `passes` timed passes (after one warm-up pass) of the mean time per point.
fn median_pass_ns(passes: usize, points: &[C64], f: impl Fn(C64) -> f64) -> f64 {
    let run = || {
        let start = Instant::now();
        let mut acc = 0.0;
        for &p in points {
            acc += f(black_box(p));
        }
        black_box(acc);
        start.elapsed().as_secs_f64() * 1e9 / points.len().max(1) as f64
    };
    run();
    let mut times: Vec<f64> = (0..passes.max(1)).map(|_| run()).collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}
