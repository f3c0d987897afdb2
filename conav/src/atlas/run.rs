//! A kinematic robot driven through an atlas: per stage, the speed-normalised law on the
//! stage's chart (ẋ = −s·∇φ̃, [`SpeedProfile`]) towards the stage's goal, handed over to the
//! next stage on entering the switching ball.
//!
//! Navigation function per stage: by default the harmonic one (φ_H = e^{−2g}, g the chart's
//! Green's function with its pole at the stage goal: no parameter, no spurious minimum, one
//! saddle per obstacle of the chart); Koditschek–Rimon on request, with its exponent chosen
//! per stage from [`EXPONENT_CANDIDATES`] by the critical-point check.
//!
//! Law: the speed profile towards the final goal; at full speed along −∇φ̃/|∇φ̃| towards a
//! hand-over (no slow-down needed there).
//!
//! Integration: midpoint (RK2) steps of time h with the displacement bounded by 0.4 × the
//! robot's clearance in the current chart (so no step can leave the chart: the trial point and
//! the end point both lie within that distance), and, before a hand-over, by half the ball
//! radius once the robot is near the ball (so it cannot step over it). The stage index only
//! increases: no chattering, no switching back.

use super::AtlasError;
use super::build::Atlas;
use super::route::Route;
use crate::C64;
use crate::control::SpeedProfile;
use crate::navigation::{CriticalPointParams, FunctionKind, PulledBack, choose_exponent};
use crate::transform::Transformation;

/// Exponents tried per stage, smallest first.
pub const EXPONENT_CANDIDATES: [u32; 8] = [2, 3, 4, 6, 8, 12, 16, 24];

/// Options of [`Atlas::run_kinematic`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtlasRunParams {
    /// Cruise speed (world units per time unit).
    pub speed: f64,
    /// Slow-down radius about the final goal.
    pub slowdown_radius: f64,
    /// Arrival: within this distance of the goal.
    pub goal_tolerance: f64,
    /// Longest step, in world units.
    pub max_step: f64,
    /// Give up after this much time.
    pub max_time: f64,
    /// The navigation function of every stage (default harmonic).
    pub function: FunctionKind,
}

impl Default for AtlasRunParams {
    fn default() -> Self {
        AtlasRunParams {
            speed: 0.5,
            slowdown_radius: 0.5,
            goal_tolerance: 1e-3,
            max_step: 0.05,
            max_time: 600.0,
            function: FunctionKind::Harmonic,
        }
    }
}

/// One recorded state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtlasSample {
    pub t: f64,
    pub z: C64,
    pub chart: usize,
}

/// A hand-over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch {
    pub t: f64,
    pub from: usize,
    pub to: usize,
    pub at: C64,
    /// The stage's local goal and ball radius.
    pub local_goal: C64,
    pub ball: f64,
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct AtlasRun {
    pub samples: Vec<AtlasSample>,
    pub switches: Vec<Switch>,
    pub reached_goal: bool,
    pub final_distance: f64,
    /// Koditschek–Rimon only: the exponent used per stage, and whether its critical-point
    /// check passed (empty with the harmonic function, which has no exponent).
    pub exponents: Vec<(u32, bool)>,
}

impl Atlas {
    /// Drives a kinematic robot along `route` (see the module doc).
    pub fn run_kinematic(
        &self,
        route: &Route,
        params: &AtlasRunParams,
    ) -> Result<AtlasRun, AtlasError> {
        let profile = SpeedProfile::new(params.speed, params.slowdown_radius).map_err(|e| {
            AtlasError::Navigation {
                chart: route.stages[0].chart,
                message: e.to_string(),
            }
        })?;
        let mut z = route.start;
        let mut t = 0.0;
        let mut run = AtlasRun {
            samples: vec![],
            switches: vec![],
            reached_goal: false,
            final_distance: f64::NAN,
            exponents: vec![],
        };
        for (si, stage) in route.stages.iter().enumerate() {
            let chart = &self.charts[stage.chart];
            let fail = |message: String| AtlasError::Navigation {
                chart: stage.chart,
                message,
            };
            let nav = match params.function {
                FunctionKind::Harmonic => {
                    PulledBack::with_function(&chart.map, stage.goal, FunctionKind::Harmonic, 0)
                }
                FunctionKind::KoditschekRimon => {
                    let goal_w = chart
                        .map
                        .eval(stage.goal)
                        .map_err(|e| fail(e.to_string()))?
                        .w;
                    let choice = choose_exponent(
                        chart.map.sphere_world(),
                        goal_w,
                        &EXPONENT_CANDIDATES,
                        &CriticalPointParams::default(),
                    )
                    .map_err(|e| fail(e.to_string()))?;
                    let k = choice.exponent.unwrap_or(EXPONENT_CANDIDATES[7]);
                    run.exponents.push((k, choice.exponent.is_some()));
                    PulledBack::new(&chart.map, stage.goal, k)
                }
            }
            .map_err(|e| fail(e.to_string()))?;
            let rate = nav.goal_curvature();
            let last = si + 1 == route.stages.len();
            // A hand-over needs no slow-down: the direction of −∇φ̃ at full speed (the step
            // bound keeps the robot from stepping over the ball). The speed profile's floor
            // would otherwise stall a stage whose local goal lies in a narrow door: there the
            // goal's curvature is large and |∇φ̃| far from it small.
            let velocity = |p: C64| -> Result<C64, AtlasError> {
                let v = nav.eval(p).map_err(|e| fail(e.to_string()))?;
                let dist = (p - stage.goal).norm();
                let g = v.grad_z.norm();
                let factor = if last || g.is_nan() || g <= 0.0 {
                    profile.factor(v.grad_z.norm_sqr(), dist, rate)
                } else {
                    params.speed / g
                };
                Ok(-v.grad_z * factor)
            };
            run.samples.push(AtlasSample {
                t,
                z,
                chart: stage.chart,
            });
            loop {
                let dist = (z - stage.goal).norm();
                if last && dist < params.goal_tolerance {
                    run.reached_goal = true;
                    break;
                }
                if !last && dist < stage.ball {
                    let next = &route.stages[si + 1];
                    run.switches.push(Switch {
                        t,
                        from: stage.chart,
                        to: next.chart,
                        at: z,
                        local_goal: stage.goal,
                        ball: stage.ball,
                    });
                    break;
                }
                if t > params.max_time {
                    run.final_distance = (z - route.goal).norm();
                    return Ok(run);
                }
                let clear = chart.clearance(z);
                let mut reach = params.max_step.min(0.4 * clear);
                reach = if last {
                    reach.min(0.5 * dist)
                } else {
                    reach.min((dist - stage.ball).max(0.5 * stage.ball))
                };
                let v1 = velocity(z)?;
                let speed = v1.norm().max(1e-300);
                let h = reach / speed;
                let mid = z + 0.5 * h * v1;
                let v2 = velocity(mid)?;
                let step = h * v2;
                // The midpoint velocity may be larger than the first: keep the bound.
                let step = if step.norm() > reach {
                    step * (reach / step.norm())
                } else {
                    step
                };
                z += step;
                t += h;
                run.samples.push(AtlasSample {
                    t,
                    z,
                    chart: stage.chart,
                });
            }
        }
        run.final_distance = (z - route.goal).norm();
        Ok(run)
    }
}
