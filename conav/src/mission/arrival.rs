//! Why a robot did not reach its goal, read from its run, and what to change in the scene.
//!
//! The classification looks at the end of the run (stop reason, position, final speed, distance
//! to the goal), at φ∘T there (|∇φ̃| and the Hessian of φ at T(x)) and at the critical-point
//! check of φ on the sphere world:
//!
//! ```text
//! stop = GoalReached                                              → Arrived
//! T(x_end) within CRITICAL_POINT_RADIUS of a spurious minimum or a saddle of the check,
//!   or stalled where the Hessian of φ is positive definite / indefinite → SpuriousMinimum / Saddle
//! stalled elsewhere (V constant to rounding: φ ≈ 1 and ∇φ̃ ≈ 0)     → FlatField
//! time limit, φ̃(x) > FLAT_FACTOR · |∇φ̃| · d (the slope would take φ̃ only a small part of
//!   the way down to 0 over the distance d to the goal)                        → FlatField
//! time limit otherwise                                             → TimeLimit
//! step limit, cancelled                                            → StepLimit, Cancelled
//! ```
//!
//! [`Verdict`] says how the run ended (`Display`) and [`Verdict::advice`] what to change; the
//! advice names scene keys (`t_max`, `speed`, `k`, `start`) and values that were tried on the
//! shipped failure scenes (see the CLI tests).

use super::outcome::RobotRun;
use crate::C64;
use crate::navigation::{CriticalPointReport, MAX_EXPONENT, PulledBack};
use crate::scene::{RobotModel, RobotSpec};
use crate::sim::{SimParams, StopReason};
use crate::transform::Transformation;

/// A run that ends this close (in the sphere world) to a critical point of the check ended there.
pub const CRITICAL_POINT_RADIUS: f64 = 1e-3;
/// A time-limited run ended in a flat field when φ̃ there exceeds this many |∇φ̃| · d (d the
/// distance to the goal): at that slope φ̃ would fall by less than 1/FLAT_FACTOR of the way to
/// its minimum 0 over the whole remaining distance.
pub const FLAT_FACTOR: f64 = 20.0;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ending {
    Arrived,
    /// t_max ran out while the robot was still making progress.
    TimeLimit,
    /// The field is too flat to move the robot in any reasonable time (the plain law's speed
    /// is K|∇φ̃|, tiny where φ is near 1).
    FlatField,
    /// Stopped at a saddle of φ∘T (the start was on its stable manifold).
    Saddle {
        /// The saddle in the sphere world.
        w: C64,
    },
    /// Stopped at a local minimum of φ∘T other than the goal: k is too small for this scene.
    SpuriousMinimum {
        /// The minimum in the sphere world.
        w: C64,
    },
    /// The step budget ran out.
    StepLimit,
    /// The caller stopped the run.
    Cancelled,
}

/// The classified end of one robot's run, with the numbers behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// The robot's position in the scene's `robots` list.
    pub robot: usize,
    pub ending: Ending,
    /// Where the run ended (workspace).
    pub position: C64,
    /// |x − x_d| at the end.
    pub distance: f64,
    /// |ẋ| at the end.
    pub speed: f64,
    /// |∇φ̃| at the end (NaN if φ∘T could not be evaluated there).
    pub grad: f64,
    /// φ̃ at the end.
    pub phi: f64,
    /// The time the plain law needs near the goal to close in from `distance` to the goal
    /// tolerance: ln(d / tol) / (K c), c the curvature of φ̃ at the goal (∇φ̃ ≈ c (x − x_d)).
    pub settle_time: f64,
    /// Simulated time at the end.
    pub time: f64,
    /// The time limit it ran with.
    pub t_max: f64,
}

impl Verdict {
    /// Classifies the end of `run` (see the module documentation); `critical` is the check of
    /// φ for the goal and exponent the run used, `sim` the settings it ran with.
    pub fn of<T: Transformation + ?Sized>(
        run: &RobotRun,
        nav: &PulledBack<'_, T>,
        critical: &CriticalPointReport,
        sim: &SimParams,
    ) -> Verdict {
        let s = &run.summary;
        let last = run.record.last();
        let value = nav.eval(last.x).ok();
        let rate = run.robot.gain * nav.goal_curvature();
        let settle_time = (s.final_distance / sim.goal_tolerance).ln().max(0.0) / rate;
        let mut verdict = Verdict {
            robot: run.index,
            ending: Ending::Arrived,
            position: last.x,
            distance: s.final_distance,
            speed: s.final_speed,
            grad: value.map_or(f64::NAN, |v| v.grad_z.norm()),
            phi: last.phi,
            settle_time,
            time: s.time,
            t_max: sim.t_max,
        };
        verdict.ending = match s.stop {
            StopReason::GoalReached => Ending::Arrived,
            StopReason::Cancelled => Ending::Cancelled,
            stop => {
                let at_critical = value.and_then(|v| near_critical(v.map.w, critical));
                let hessian = value.map(|v| nav.sphere_function().jet(v.map.w).hessian);
                match (at_critical, stop) {
                    (Some(ending), _) => ending,
                    (None, StopReason::Stalled) => {
                        let w = value.map_or(C64::new(f64::NAN, 0.0), |v| v.map.w);
                        match hessian.map(|h| h.eigenvalues()) {
                            Some([lo, _]) if lo > 0.0 && verdict.grad < 1e-8 => {
                                Ending::SpuriousMinimum { w }
                            }
                            Some([lo, hi]) if lo < 0.0 && hi > 0.0 && verdict.grad < 1e-8 => {
                                Ending::Saddle { w }
                            }
                            _ => Ending::FlatField,
                        }
                    }
                    (None, StopReason::StepLimit) => Ending::StepLimit,
                    (None, _) => {
                        if verdict.phi > FLAT_FACTOR * verdict.grad * verdict.distance {
                            Ending::FlatField
                        } else {
                            Ending::TimeLimit
                        }
                    }
                }
            }
        };
        verdict
    }

    pub fn arrived(&self) -> bool {
        self.ending == Ending::Arrived
    }

    /// The distance to the goal over the final speed (∞ at rest).
    pub fn time_to_go(&self) -> f64 {
        if self.speed > 0.0 {
            self.distance / self.speed
        } else {
            f64::INFINITY
        }
    }

    /// What to change in the scene so that `robot` (this run's scene entry) arrives; `k` is the
    /// exponent used and `passing_k` the smallest larger one whose critical-point check passes
    /// (see [`passing_exponent`]), if known.
    pub fn advice(&self, robot: &RobotSpec, k: u32, passing_k: Option<u32>) -> String {
        let entry = format!("robots[{}]", self.robot);
        match self.ending {
            Ending::Arrived => String::new(),
            Ending::TimeLimit => format!(
                "raise `t_max` in [simulation] (now {}) to about {}",
                self.t_max,
                round_up(self.suggested_t_max())
            ),
            Ending::FlatField => match (robot.model, robot.speed) {
                (RobotModel::Kinematic | RobotModel::Dynamic, None) => format!(
                    "drive {entry} with the speed-normalised law: remove its `law = \"gradient\"` \
                     (the default law moves at 0.5 however flat φ∘T is; `speed` sets another), \
                     or raise `t_max` in [simulation] (now {}) to about {}",
                    self.t_max,
                    round_up(self.suggested_t_max())
                ),
                _ => format!(
                    "raise `gain` of {entry} (now {}) to {}, or `t_max` in [simulation]",
                    robot.gain,
                    10.0 * robot.gain
                ),
            },
            Ending::Saddle { .. } => format!(
                "move `start` of {entry} slightly (by about 1e-3) off the line it ran along: it \
                 started on the stable manifold of a saddle, a set of measure zero (often a \
                 symmetry axis behind an obstacle)"
            ),
            Ending::SpuriousMinimum { .. } => match passing_k {
                Some(better) => format!(
                    "raise `k` in [navigation] (now {k}): the critical-point check passes for \
                     k = {better}"
                ),
                None => format!(
                    "raise `k` in [navigation] (now {k}); no k up to {MAX_EXPONENT} passed the \
                     critical-point check, so also consider moving the goal"
                ),
            },
            Ending::StepLimit => format!(
                "the step budget ran out: {entry} is probably held against a boundary where the \
                 field is stiff; move its `start` or the goal"
            ),
            Ending::Cancelled => String::new(),
        }
    }

    /// A time limit that leaves room to arrive: the time so far, the time to go at the final
    /// speed and the settling time near the goal, doubled for safety.
    fn suggested_t_max(&self) -> f64 {
        2.0 * (self.time + self.time_to_go() + self.settle_time)
    }
}

/// `v` to four decimals, without the sign of a value that rounds to zero ("-0.0000").
fn fixed4(v: f64) -> String {
    let text = format!("{v:.4}");
    match text.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => text,
    }
}

impl std::fmt::Display for Verdict {
    /// How the run ended, with its numbers ("stopped at a spurious minimum of φ∘T at (…)").
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (x, y) = (fixed4(self.position.re), fixed4(self.position.im));
        let at = format!("at ({x}, {y}), {:.3e} from the goal", self.distance);
        match self.ending {
            Ending::Arrived => write!(f, "reached the goal at t = {}", self.time),
            Ending::TimeLimit => write!(
                f,
                "ran out of time (t_max = {}) {at}, still moving at speed {:.3e}",
                self.t_max, self.speed
            ),
            Ending::FlatField => write!(
                f,
                "got stuck in a flat field {at} at t = {:.4}: |∇φ̃| = {:.2e}, speed {:.2e}, about \
                 {:.1e} time units to go at that speed",
                self.time,
                self.grad,
                self.speed,
                self.time_to_go()
            ),
            Ending::Saddle { w } => write!(
                f,
                "stalled at a saddle of φ∘T {at} (T(x) = ({}, {})) at t = {:.4}",
                fixed4(w.re),
                fixed4(w.im),
                self.time
            ),
            Ending::SpuriousMinimum { w } => write!(
                f,
                "stalled at a spurious minimum of φ∘T {at} (T(x) = ({}, {})) at t = {:.4}",
                fixed4(w.re),
                fixed4(w.im),
                self.time
            ),
            Ending::StepLimit => write!(f, "ran out of steps {at} at t = {:.4}", self.time),
            Ending::Cancelled => write!(f, "was cancelled {at} at t = {:.4}", self.time),
        }
    }
}

/// The spurious minimum or saddle of `critical` within [`CRITICAL_POINT_RADIUS`] of `w`.
fn near_critical(w: C64, critical: &CriticalPointReport) -> Option<Ending> {
    let nearest = |points: &mut dyn Iterator<Item = C64>| {
        points
            .map(|p| (p, (p - w).norm()))
            .filter(|&(_, d)| d <= CRITICAL_POINT_RADIUS)
            .min_by(|a, b| a.1.total_cmp(&b.1))
    };
    let minimum = nearest(&mut critical.spurious_minima().map(|p| p.w));
    let saddle = nearest(&mut critical.saddles.iter().map(|p| p.w));
    match (minimum, saddle) {
        (Some((m, dm)), Some((_, ds))) if dm <= ds => Some(Ending::SpuriousMinimum { w: m }),
        (_, Some((s, _))) => Some(Ending::Saddle { w: s }),
        (Some((m, _)), None) => Some(Ending::SpuriousMinimum { w: m }),
        (None, None) => None,
    }
}

/// The smallest exponent above `k` (at most `k + 16` and [`MAX_EXPONENT`]) whose
/// critical-point check passes for the goal of `nav`, trying every candidate in turn; `None`
/// for the harmonic function, which has no exponent.
pub fn passing_exponent<T: Transformation + ?Sized>(
    nav: &PulledBack<'_, T>,
    params: &crate::navigation::CriticalPointParams,
) -> Option<u32> {
    let crate::navigation::SphereFunction::KoditschekRimon(sphere) = nav.sphere_function() else {
        return None;
    };
    let k = sphere.exponent();
    let candidates: Vec<u32> = (k + 1..=(k + 16).min(MAX_EXPONENT)).collect();
    crate::navigation::choose_exponent(&sphere.sphere_world(), sphere.goal(), &candidates, params)
        .ok()
        .and_then(|choice| choice.exponent)
}

/// A time rounded up to one or two significant digits (1, 1.5, 2, 3, 5, 7, 10 × 10ⁿ).
fn round_up(t: f64) -> f64 {
    if !t.is_finite() || t <= 0.0 {
        return t;
    }
    let scale = 10f64.powf(t.log10().floor());
    let steps = [1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0];
    let m = steps
        .iter()
        .copied()
        .find(|&s| s * scale >= t * (1.0 - 1e-12))
        .unwrap_or(10.0);
    m * scale
}

#[cfg(test)]
mod tests {
    use super::{fixed4, round_up};

    #[test]
    fn fixed4_drops_the_sign_of_zero_only() {
        assert_eq!(fixed4(-0.00001), "0.0000");
        assert_eq!(fixed4(-0.0), "0.0000");
        assert_eq!(fixed4(-0.00007), "-0.0001");
        assert_eq!(fixed4(-2.5), "-2.5000");
        assert_eq!(fixed4(3.0), "3.0000");
    }

    #[test]
    fn round_up_keeps_the_bound() {
        for (t, want) in [
            (0.7, 0.7),
            (4.2, 5.0),
            (23.0, 30.0),
            (101.0, 150.0),
            (1.0, 1.0),
        ] {
            let got = round_up(t);
            assert!(
                (got - want).abs() < 1e-9 * want && got >= t,
                "round_up({t}) = {got}, want {want}"
            );
        }
    }
}
