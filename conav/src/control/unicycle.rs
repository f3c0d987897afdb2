//! Differential-drive (unicycle) robots: ẋ = v e^{iθ}, θ̇ = ω, driven down a navigation
//! function φ̃ with the speed and turn-rate limits applied (NAVIGATION-NOTES §3).
//!
//! ```text
//! descent:   θ_d = arg(−∇φ̃),  e = wrap(θ − θ_d),  σ = d/√(d² + r²)  (d = |x − x_d|)
//!            v = v_max σ cos e   (forward-only: v_max σ max(cos e, 0); reversing robots steer
//!                                 nose or tail, whichever is nearer, e wrapped to (−π/2, π/2])
//!            ω = −k e + θ̇_d,    θ̇_d = v · Im(H[e^{iθ}] / ∇φ̃)   (H the Hessian of φ̃)
//! ```
//!
//! φ̇ = ∇φ̃ · ẋ = −v_max σ |∇φ̃| cos²e ≤ 0 whatever ω is: the robot can never climb φ̃, so it never
//! reaches a boundary (φ̃ = 1 there). The feed-forward θ̇_d (from T″ and the Hessian of φ on
//! the sphere world, [`super::steering`]) makes the heading error obey ė = −k e exactly.
//!
//! Limits by a common time scale. Where |ω| would exceed the turn-rate limit, v and ω are both
//! multiplied by s = ω_max/|ω| < 1 (|v| ≤ v_max already). Scaling both by one positive factor is
//! a change of time along the same path, so φ̇ ≤ 0 and ė = −s k e are kept — unlike clipping ω
//! alone, which would let the heading error grow while the robot keeps moving.
//!
//! Acceleration limit |v̇| ≤ a. v is then a state that lags the law, and φ̇ = −v|∇φ̃| cos e ≤ 0
//! needs v cos e ≥ 0 with the v the robot has. The law keeps that in three ways: the heading
//! feed-forward θ̇_d = v κ uses the measured v, so ė = −k e still holds while |ω| is within its
//! limit (|e| never grows, so cos e > 0 once the robot moves, starting from rest); the slow-down
//! radius is at least v_max²/a, so the target v_max σ cos e falls at most at the rate a near the
//! goal; and the target is at most √(2 a d) (d = |x − x_d|), a speed from which the robot can
//! still stop at the goal. What is proved: the limits, and φ̇ ≤ 0 whenever v cos e ≥ 0. What is
//! measured (`tests/control_unicycle.rs`): v cos e ≥ 0 held on every run tried — 36 runs, a from
//! 0.1 to 3 with v_max ω_max = 1, all headings, forward-only and reversing — φ̃ never rose. The
//! turn-rate limit clips ω alone here (v cannot be scaled at once); where the field turns
//! faster than ω_max allows, |e| could grow, and nothing bounds that in general.
//!
//! Final heading. Inside an obstacle-free ball of radius R around the goal (R ≤ half the goal's
//! clearance) the law hands over to the polar-coordinate pose controller of Aicardi, Casalino,
//! Bicchi and Balestrino (IEEE RAM 2(1), 1995): in the goal's frame (final heading along +x),
//! ρ = |x − x_d|, ϑ = the bearing of the goal from the robot, α = ϑ − θ,
//!
//! ```text
//! v = γ ρ cos α,   ω = k_α α + γ (cos α sin α / α)(α + h ϑ),
//! V = ½(ρ² + α² + h ϑ²),   V̇ = −γ ρ² cos²α − k_α α² ≤ 0
//! ```
//!
//! (forward-only robots use v = 0 and drop the second term of ω while cos α < 0, which keeps
//! V̇ ≤ 0). ρ never increases, so the robot stays in the free ball; the same time scale applies
//! the limits. Its Lyapunov function for the simulator's check is φ̃ outside the ball and
//! `level`·(ρ/R)² inside, `level` half the smallest φ̃ on the ball's rim (so V does not jump up
//! at the hand-over).

use super::model::ControlError;
use super::steering::SteeringField;
use crate::C64;
use crate::transform::EvalError;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Default heading gain k = this × max_turn_rate (1/s per rad of error).
pub const DEFAULT_HEADING_GAIN: f64 = 2.0;
/// Default heading tolerance (rad) for arrival with a final heading.
pub const DEFAULT_HEADING_TOLERANCE: f64 = 1e-3;
/// Within this fraction of the hand-over radius of the goal, the pose controller only turns:
/// the bearing of the goal is rounding noise there (a position is exact to ~1e-16 relative).
const AT_GOAL: f64 = 1e-9;
/// Points on the hand-over ball's rim sampled for its Lyapunov level.
const RIM_SAMPLES: usize = 64;

/// Wraps an angle to (−π, π].
#[inline]
pub fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}

/// A unicycle's pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub position: C64,
    /// θ, radians from the +x axis.
    pub heading: f64,
}

/// Which part of the law is active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Down the navigation function.
    Descent,
    /// Inside the hand-over ball, the polar pose controller.
    FinalPose,
}

/// The command of a unicycle law at one pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnicycleCommand {
    /// Forward speed v (negative: reversing), |v| ≤ max_speed.
    pub v: f64,
    /// Turn rate ω, |ω| ≤ max_turn_rate.
    pub omega: f64,
    /// φ̃ at the position.
    pub phi: f64,
    /// The law's Lyapunov function (see the module documentation).
    pub lyapunov: f64,
    pub phase: Phase,
}

/// A differential-drive robot's limits and gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unicycle {
    max_speed: f64,
    max_turn_rate: f64,
    max_acceleration: Option<f64>,
    reverse: bool,
    final_heading: Option<f64>,
    heading_gain: f64,
    slowdown_radius: f64,
    handover_radius: f64,
    heading_tolerance: f64,
}

fn positive(name: &'static str, value: f64) -> Result<f64, ControlError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(ControlError {
            name,
            value,
            requirement: "positive and finite",
        })
    }
}

impl Unicycle {
    /// Forward-only, speed ≤ `max_speed`, turn rate ≤ `max_turn_rate`; slow-down radius r =
    /// max_speed/max_turn_rate and hand-over radius 4r by default.
    pub fn new(max_speed: f64, max_turn_rate: f64) -> Result<Self, ControlError> {
        let max_speed = positive("max_speed", max_speed)?;
        let max_turn_rate = positive("max_turn_rate", max_turn_rate)?;
        let r = max_speed / max_turn_rate;
        Ok(Unicycle {
            max_speed,
            max_turn_rate,
            max_acceleration: None,
            reverse: false,
            final_heading: None,
            heading_gain: DEFAULT_HEADING_GAIN * max_turn_rate,
            slowdown_radius: r,
            handover_radius: 4.0 * r,
            heading_tolerance: DEFAULT_HEADING_TOLERANCE,
        })
    }

    /// |v̇| ≤ `a` (the simulator then carries v as a state and lets it follow the law).
    pub fn with_max_acceleration(mut self, a: f64) -> Result<Self, ControlError> {
        self.max_acceleration = Some(positive("max_acceleration", a)?);
        Ok(self)
    }

    /// Allows v < 0 (the robot steers nose or tail towards the descent direction).
    pub fn reversing(mut self, reverse: bool) -> Self {
        self.reverse = reverse;
        self
    }

    /// Arrive with heading `theta` (radians), by the pose controller near the goal.
    pub fn with_final_heading(mut self, theta: f64) -> Result<Self, ControlError> {
        if !theta.is_finite() {
            return Err(ControlError {
                name: "final_heading",
                value: theta,
                requirement: "finite",
            });
        }
        self.final_heading = Some(wrap(theta));
        Ok(self)
    }

    /// The slow-down radius r of σ = d/√(d² + r²).
    pub fn with_slowdown_radius(mut self, r: f64) -> Result<Self, ControlError> {
        self.slowdown_radius = positive("slowdown_radius", r)?;
        Ok(self)
    }

    /// The largest hand-over radius (it is also at most half the goal's clearance).
    pub fn with_handover_radius(mut self, r: f64) -> Result<Self, ControlError> {
        self.handover_radius = positive("handover_radius", r)?;
        Ok(self)
    }

    /// The heading gain k (1/s).
    pub fn with_heading_gain(mut self, k: f64) -> Result<Self, ControlError> {
        self.heading_gain = positive("heading_gain", k)?;
        Ok(self)
    }

    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }
    pub fn max_turn_rate(&self) -> f64 {
        self.max_turn_rate
    }
    pub fn max_acceleration(&self) -> Option<f64> {
        self.max_acceleration
    }
    pub fn reverses(&self) -> bool {
        self.reverse
    }
    pub fn final_heading(&self) -> Option<f64> {
        self.final_heading
    }
    pub fn heading_gain(&self) -> f64 {
        self.heading_gain
    }
    /// Arrival needs |wrap(θ − final heading)| ≤ this.
    pub fn heading_tolerance(&self) -> f64 {
        self.heading_tolerance
    }

    /// The law on `field`: measures the hand-over ball (a few dozen evaluations) when a final
    /// heading is asked for.
    pub fn bind<'f, F: SteeringField + ?Sized>(
        &self,
        field: &'f F,
    ) -> Result<UnicycleLaw<'f, F>, EvalError> {
        let goal = field.goal();
        let handover = match self.final_heading {
            None => None,
            Some(heading) => {
                let radius = self.handover_radius.min(0.5 * field.clearance(goal));
                let mut level = f64::INFINITY;
                for j in 0..RIM_SAMPLES {
                    let x = goal + C64::from_polar(radius, TAU * j as f64 / RIM_SAMPLES as f64);
                    level = level.min(field.steering(x)?.phi);
                }
                let gamma = (self.max_speed / radius).min(self.max_turn_rate);
                Some(Handover {
                    heading,
                    radius,
                    level: 0.5 * level,
                    gamma,
                    k_alpha: 2.0 * gamma,
                    h: 1.0,
                })
            }
        };
        Ok(UnicycleLaw {
            field,
            unicycle: *self,
            goal,
            handover,
        })
    }
}

/// The pose controller's ball and gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handover {
    pub heading: f64,
    pub radius: f64,
    pub level: f64,
    pub gamma: f64,
    pub k_alpha: f64,
    pub h: f64,
}

/// A [`Unicycle`] on a navigation function: the command at any pose.
#[derive(Debug)]
pub struct UnicycleLaw<'f, F: ?Sized> {
    field: &'f F,
    unicycle: Unicycle,
    goal: C64,
    handover: Option<Handover>,
}

impl<F: ?Sized> Clone for UnicycleLaw<'_, F> {
    fn clone(&self) -> Self {
        UnicycleLaw {
            field: self.field,
            unicycle: self.unicycle,
            goal: self.goal,
            handover: self.handover,
        }
    }
}

impl<'f, F: SteeringField + ?Sized> UnicycleLaw<'f, F> {
    pub fn unicycle(&self) -> &Unicycle {
        &self.unicycle
    }

    pub fn goal(&self) -> C64 {
        self.goal
    }

    /// The hand-over ball and the pose controller's gains (with a final heading).
    pub fn handover(&self) -> Option<&Handover> {
        self.handover.as_ref()
    }

    /// The law at `pose` with its limits applied (no acceleration limit: that needs the
    /// current speed, see [`UnicycleLaw::command`]). One evaluation of T, T′, T″.
    #[inline]
    pub fn law(&self, pose: Pose) -> Result<UnicycleCommand, EvalError> {
        self.law_moving(pose, None)
    }

    /// [`UnicycleLaw::law`] for a robot whose forward speed is `measured` (with an acceleration
    /// limit v is a state, not the law's): the heading feed-forward θ̇_d = v·κ then uses the
    /// speed the robot really has, so the heading error still obeys ė = −k e whenever |ω| is
    /// within its limit, whatever v lags behind.
    #[inline]
    pub fn law_moving(
        &self,
        pose: Pose,
        measured: Option<f64>,
    ) -> Result<UnicycleCommand, EvalError> {
        let u = &self.unicycle;
        let offset = pose.position - self.goal;
        let rho = offset.norm();
        let jet = self.field.steering(pose.position)?;
        if let Some(ho) = &self.handover
            && rho <= ho.radius
        {
            let (v, omega) = self.pose_law(ho, offset, pose.heading);
            let (v, omega) = self.scaled(v, omega);
            return Ok(UnicycleCommand {
                v,
                omega,
                phi: jet.phi,
                lyapunov: ho.level * (rho / ho.radius).powi(2),
                phase: Phase::FinalPose,
            });
        }
        let g = jet.grad;
        let (v, omega) = if g.norm_sqr() == 0.0 {
            (0.0, 0.0)
        } else {
            let theta_d = (-g).arg();
            let e = wrap(pose.heading - theta_d);
            let steer = if u.reverse {
                if e > FRAC_PI_2 {
                    e - PI
                } else if e <= -FRAC_PI_2 {
                    e + PI
                } else {
                    e
                }
            } else {
                e
            };
            // With an acceleration limit the slow-down starts far enough out that σ's target
            // falls at most at the rate a (dσ/dt ≤ v/r ≤ v_max/r): r ≥ v_max²/a.
            let r = match (measured, u.max_acceleration) {
                (Some(_), Some(a)) => u.slowdown_radius.max(u.max_speed * u.max_speed / a),
                _ => u.slowdown_radius,
            };
            let sigma = rho / (rho * rho + r * r).sqrt();
            let c = e.cos();
            let v = u.max_speed * sigma * if u.reverse { c } else { c.max(0.0) };
            let dir = C64::from_polar(1.0, pose.heading);
            let turning = (jet.hessian.apply(dir) / g).im;
            match measured {
                None => (v, -u.heading_gain * steer + v * turning),
                // v then only sets the target speed; the turn rate is clipped alone (scaling
                // it with v would also scale the feed-forward of a speed the robot keeps).
                Some(speed) => {
                    let s = self.scale(v, -u.heading_gain * steer + v * turning);
                    let omega = -u.heading_gain * steer + speed * turning;
                    let limit = u.max_turn_rate;
                    // Braking distance: a robot at √(2 a d) can still stop at the goal, and
                    // this cap falls at most at the rate a as d falls at most at the rate v.
                    let a = u.max_acceleration.unwrap_or(f64::INFINITY);
                    let cap = (2.0 * a * rho).sqrt();
                    let cmd = UnicycleCommand {
                        v: (v * s).clamp(-cap, cap),
                        omega: omega.clamp(-limit, limit),
                        phi: jet.phi,
                        lyapunov: jet.phi,
                        phase: Phase::Descent,
                    };
                    return Ok(cmd);
                }
            }
        };
        let (v, omega) = self.scaled(v, omega);
        Ok(UnicycleCommand {
            v,
            omega,
            phi: jet.phi,
            lyapunov: jet.phi,
            phase: Phase::Descent,
        })
    }

    /// [`UnicycleLaw::law`] for a robot now moving at `speed`, with the acceleration limit
    /// applied over the control period `dt` (v within speed ± a·dt): the call for a real
    /// robot's loop. Allocation-free.
    #[inline]
    pub fn command(&self, pose: Pose, speed: f64, dt: f64) -> Result<UnicycleCommand, EvalError> {
        let limited = self.unicycle.max_acceleration.is_some() && dt.is_finite() && dt > 0.0;
        let mut c = self.law_moving(pose, limited.then_some(speed))?;
        if let Some(a) = self.unicycle.max_acceleration
            && limited
        {
            c.v = c.v.clamp(speed - a * dt, speed + a * dt);
            c.v = c.v.clamp(-self.unicycle.max_speed, self.unicycle.max_speed);
        }
        Ok(c)
    }

    /// Whether `pose` has arrived: within `tolerance` of the goal and, with a final heading,
    /// within the heading tolerance of it.
    pub fn arrived(&self, pose: Pose, tolerance: f64) -> bool {
        (pose.position - self.goal).norm() <= tolerance
            && self
                .unicycle
                .final_heading
                .is_none_or(|h| wrap(pose.heading - h).abs() <= self.unicycle.heading_tolerance)
    }

    /// (v, ω) of the polar pose controller (module documentation).
    #[inline]
    fn pose_law(&self, ho: &Handover, offset: C64, heading: f64) -> (f64, f64) {
        let rho = offset.norm();
        if rho <= AT_GOAL * ho.radius {
            // At the goal, where the bearing is rounding noise: turn on the spot to the final
            // heading (α and ϑ have converged with ρ, so this is a small correction).
            return (0.0, -ho.k_alpha * wrap(heading - ho.heading));
        }
        let frame = C64::from_polar(1.0, -ho.heading);
        let p = offset * frame;
        let bearing = (-p).arg();
        let alpha = wrap(bearing - wrap(heading - ho.heading));
        let (s, c) = alpha.sin_cos();
        let forward = self.unicycle.reverse || c > 0.0;
        let sinc = if alpha == 0.0 { 1.0 } else { s / alpha };
        if forward {
            (
                ho.gamma * rho * c,
                ho.k_alpha * alpha + ho.gamma * c * sinc * (alpha + ho.h * bearing),
            )
        } else {
            (0.0, ho.k_alpha * alpha)
        }
    }

    /// v and ω scaled by one factor so that |v| ≤ max_speed and |ω| ≤ max_turn_rate.
    #[inline]
    fn scaled(&self, v: f64, omega: f64) -> (f64, f64) {
        let s = self.scale(v, omega);
        (v * s, omega * s)
    }

    /// The common factor s ≤ 1 of [`Self::scaled`].
    #[inline]
    fn scale(&self, v: f64, omega: f64) -> f64 {
        let u = &self.unicycle;
        1.0f64
            .min(u.max_speed / v.abs())
            .min(u.max_turn_rate / omega.abs())
    }
}
