//! Robot models and their feedback laws (Propositions 4 and 5 of the reference paper).
//!
//! ```text
//! kinematic:  ẋ = u = −K conj(T′(x)) ∇φ(T(x)) = −K ∇φ̃(x)          (optionally × s(x) > 0)
//! dynamic:    m ẍ = u = −K conj(T′(x)) ∇φ(T(x)) − λ ẋ
//! ```
//!
//! Lyapunov functions: V = φ̃(x) (kinematic, V̇ = −K s |∇φ̃|² ≤ 0) and the energy
//! V = K φ̃(x) + ½ m |ẋ|² (dynamic, V̇ = −λ |ẋ|² ≤ 0).
//!
//! Speed normalisation (kinematic only). The raw field is very slow where |T′| is small (a
//! conformal map crushes the cavity of a C-shaped obstacle) and where ∇φ is small (near the
//! boundaries). [`SpeedProfile`] multiplies it by
//!
//! ```text
//! s(x) = v / √(|u|² + ε(x)²),   ε(x)² = (c r)² (exp(−d²/r²) + η²),
//! d = |x − x_d|,  c = K · goal_curvature  (so |u| ≈ c d near the goal),
//! ```
//!
//! with speed v, slow-down radius r and floor η (default [`DEFAULT_SPEED_FLOOR`]). Why this is
//! safe: s is smooth and bounded between two positive constants on the compact free space
//! (ε ≥ c r η > 0), so ẋ = s u is a time change of ẋ = u (dτ/dt = s > 0) with the same paths,
//! the same equilibria, the same Lyapunov function (V̇ = s·(−K|∇φ̃|²)), and — since s is bounded
//! below — the time change maps [0, ∞) onto [0, ∞), so convergence is kept. Near the goal the
//! speed is v d/√(d² + r² e^{−d²/r²} + r²η²): the robot slows smoothly within about r of the
//! goal and the linearisation there is ẋ ≈ −(v/r)/√(1 + η²) · (x − x_d), exponentially stable.
//! Away from the goal the speed is ≈ v wherever |u| ≫ c r η, i.e. everywhere but a tiny
//! neighbourhood of the saddles (where it must vanish).
//!
//! Speed normalisation of the dynamic law (its default in scene files). A force that is not a
//! gradient would break the energy argument, so the normalised law keeps m ẍ = −∇(potential)
//! − (damping) ẋ and chooses the potential and the damping:
//!
//! ```text
//! m ẍ = −K Ψ′(φ̃) ∇φ̃ − λ(x) ẋ,      Ψ(φ) = ln((1 + δ)/(1 − φ + δ)),  Ψ′ = 1/(1 − φ + δ),
//! K = gain · m (v/r)² / c,           (c = goal_curvature: the well K c |x − x_d|²/2 rings at v/r)
//! λ(x) = λ₀ + K Ψ′ |∇φ̃| / v + 2√(K c m) exp(−d²/r²),
//! E = K Ψ(φ̃) + ½ m |ẋ|²,            Ė = −λ |ẋ|² ≤ 0.
//! ```
//!
//! Ψ is increasing, so E is the energy of a conservative force with non-negative damping:
//! K Ψ(φ̃(t)) ≤ E(0) < K Ψ(1) for a start at rest in the free space, so φ̃ < 1 forever — the
//! robot never touches a boundary — and by LaSalle it converges to a critical point of φ̃ (the
//! same as φ̃'s: Ψ′ > 0), the goal from almost every start. Why Ψ: φ̃ is flat where it is close to
//! 1 (Koditschek–Rimon away from the goal, φ_H in channels), but there ∇φ̃/(1 − φ̃) is not
//! (for φ_H it is ≈ ∇g/g, of order 1/width in a channel; for Koditschek–Rimon it is the gradient
//! of k ln γ − ln β), so the force is of a useful size everywhere. Why λ: along a gradient line
//! the force K Ψ′|∇φ̃| and the damping K Ψ′|∇φ̃|/v · |ẋ| balance at |ẋ| = v — the robot cruises at
//! the top speed v wherever it goes, like the kinematic normalised law; within about r of the
//! goal the last term damps the well critically (rate v/r), so the robot stops there without
//! ringing. λ₀ (the `damping` parameter, 0 by default in scene files for this law) adds
//! ordinary damping. δ = [`DEFAULT_BARRIER_OFFSET`] keeps Ψ finite where φ̃ rounds to 1.

use super::unicycle::Unicycle;
use crate::C64;

/// Default gain K (the reference paper's choice).
pub const DEFAULT_GAIN: f64 = 1.0;

/// Default floor η of [`SpeedProfile`]: full speed wherever |u| exceeds 1e-6 · c r.
pub const DEFAULT_SPEED_FLOOR: f64 = 1e-6;

/// δ of the normalised dynamic law's potential Ψ(φ) = ln((1 + δ)/(1 − φ + δ)): far below any
/// 1 − φ̃ a robot meets (≥ 1e-6 on the shipped maps), far above the rounding of φ̃ near 1
/// (1e-16), so Ψ(1) = ln(1/δ) ≈ 20.7 and the force stays finite.
pub const DEFAULT_BARRIER_OFFSET: f64 = 1e-9;

/// An invalid controller parameter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("controller parameter `{name}` = {value} is invalid: it must be {requirement}")]
pub struct ControlError {
    pub name: &'static str,
    pub value: f64,
    pub requirement: &'static str,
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

/// Speed normalisation of the kinematic field (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedProfile {
    speed: f64,
    slowdown_radius: f64,
    floor: f64,
}

impl SpeedProfile {
    /// Cruise speed `speed` (workspace units per time), slowing down within about
    /// `slowdown_radius` (workspace units) of the goal; floor [`DEFAULT_SPEED_FLOOR`].
    pub fn new(speed: f64, slowdown_radius: f64) -> Result<Self, ControlError> {
        Ok(SpeedProfile {
            speed: positive("speed", speed)?,
            slowdown_radius: positive("slowdown_radius", slowdown_radius)?,
            floor: DEFAULT_SPEED_FLOOR,
        })
    }

    /// Sets the floor η (> 0): the field is at full speed where |u| ≫ η c r.
    pub fn with_floor(mut self, floor: f64) -> Result<Self, ControlError> {
        self.floor = positive("floor", floor)?;
        Ok(self)
    }

    pub fn speed(&self) -> f64 {
        self.speed
    }

    pub fn slowdown_radius(&self) -> f64 {
        self.slowdown_radius
    }

    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The factor s for a raw field of squared magnitude `u_norm_sqr`, at distance `distance`
    /// from the goal, where the raw field grows like `goal_rate · distance` near the goal.
    #[inline]
    pub fn factor(&self, u_norm_sqr: f64, distance: f64, goal_rate: f64) -> f64 {
        let r = self.slowdown_radius;
        let cr = goal_rate * r;
        let x = distance / r;
        let eps_sq = cr * cr * ((-x * x).exp() + self.floor * self.floor);
        self.speed / (u_norm_sqr + eps_sq).sqrt()
    }
}

/// The kinematic robot ẋ = u under the law of Proposition 4, optionally speed-normalised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematic {
    gain: f64,
    speed: Option<SpeedProfile>,
}

impl Kinematic {
    /// u = −K ∇φ̃ with gain K > 0.
    pub fn new(gain: f64) -> Result<Self, ControlError> {
        Ok(Kinematic {
            gain: positive("gain", gain)?,
            speed: None,
        })
    }

    /// Multiplies the field by the speed profile's factor s(x) > 0.
    pub fn with_speed(mut self, profile: SpeedProfile) -> Self {
        self.speed = Some(profile);
        self
    }

    pub fn gain(&self) -> f64 {
        self.gain
    }

    pub fn speed_profile(&self) -> Option<SpeedProfile> {
        self.speed
    }
}

impl Default for Kinematic {
    fn default() -> Self {
        Kinematic {
            gain: DEFAULT_GAIN,
            speed: None,
        }
    }
}

/// The dynamic robot m ẍ = u under the law of Proposition 5 with the dissipation −λ ẋ,
/// optionally speed-normalised (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamic {
    gain: f64,
    mass: f64,
    damping: f64,
    speed: Option<SpeedProfile>,
}

impl Dynamic {
    /// Gain K > 0, mass m > 0, damping λ ≥ 0 (λ = 0 conserves energy: no convergence).
    pub fn new(gain: f64, mass: f64, damping: f64) -> Result<Self, ControlError> {
        if !(damping >= 0.0 && damping.is_finite()) {
            return Err(ControlError {
                name: "damping",
                value: damping,
                requirement: "non-negative and finite",
            });
        }
        Ok(Dynamic {
            gain: positive("gain", gain)?,
            mass: positive("mass", mass)?,
            damping,
            speed: None,
        })
    }

    /// The speed-normalised law: cruise at the profile's speed v, stop within about its
    /// slow-down radius r of the goal (module documentation); the damping λ is then added.
    pub fn with_speed(mut self, profile: SpeedProfile) -> Self {
        self.speed = Some(profile);
        self
    }

    pub fn speed_profile(&self) -> Option<SpeedProfile> {
        self.speed
    }

    pub fn gain(&self) -> f64 {
        self.gain
    }

    pub fn mass(&self) -> f64 {
        self.mass
    }

    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// The stiffness K of the potential: the gain for the plain law, gain · m (v/r)² / c for
    /// the normalised one (`goal_curvature` c: the Hessian of φ̃ at the goal is c I).
    #[inline]
    pub fn stiffness(&self, goal_curvature: f64) -> f64 {
        match self.speed {
            None => self.gain,
            Some(p) => {
                let rate = p.speed / p.slowdown_radius;
                self.gain * self.mass * rate * rate / goal_curvature
            }
        }
    }

    /// The potential at φ̃ = `phi` with 1 − φ̃ = `complement` (computed without cancellation,
    /// see [`crate::navigation::PulledBack::eval_complement`]): φ̃ for the plain law, Ψ(φ̃) =
    /// ln((1 + δ)/(1 − φ̃ + δ)) for the normalised one.
    #[inline]
    pub fn potential(&self, phi: f64, complement: f64) -> f64 {
        match self.speed {
            None => phi,
            Some(_) => {
                let delta = DEFAULT_BARRIER_OFFSET;
                ((1.0 + delta) / (complement + delta)).ln()
            }
        }
    }

    /// The energy K·potential + ½ m |v|², the law's Lyapunov function (Proposition 5 for the
    /// plain law: K φ̃ + ½ m |v|²).
    pub fn energy(&self, goal_curvature: f64, phi: f64, complement: f64, velocity: C64) -> f64 {
        self.stiffness(goal_curvature) * self.potential(phi, complement)
            + 0.5 * self.mass * velocity.norm_sqr()
    }

    /// The force at 1 − φ̃ = `complement`, ∇φ̃ = `grad`, velocity `velocity`, `distance` from
    /// the goal, for a navigation function whose Hessian at the goal is `goal_curvature` times
    /// I (the plain law uses `grad` and `velocity` only).
    #[inline]
    pub fn force(
        &self,
        goal_curvature: f64,
        distance: f64,
        complement: f64,
        grad: C64,
        velocity: C64,
    ) -> C64 {
        match self.speed {
            None => -self.gain * grad - self.damping * velocity,
            Some(p) => {
                let k = self.stiffness(goal_curvature);
                let pull = grad / (complement + DEFAULT_BARRIER_OFFSET);
                let x = distance / p.slowdown_radius;
                let well = 2.0 * (k * goal_curvature * self.mass).sqrt() * (-x * x).exp();
                let lambda = self.damping + k * pull.norm() / p.speed + well;
                -k * pull - lambda * velocity
            }
        }
    }
}

/// A robot model with its controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RobotModel {
    Kinematic(Kinematic),
    Dynamic(Dynamic),
    /// A differential-drive robot ([`super::unicycle`]).
    Unicycle(Unicycle),
}

impl From<Unicycle> for RobotModel {
    fn from(u: Unicycle) -> Self {
        RobotModel::Unicycle(u)
    }
}

impl From<Kinematic> for RobotModel {
    fn from(k: Kinematic) -> Self {
        RobotModel::Kinematic(k)
    }
}

impl From<Dynamic> for RobotModel {
    fn from(d: Dynamic) -> Self {
        RobotModel::Dynamic(d)
    }
}

impl RobotModel {
    /// The gain K (for a unicycle, its heading gain k).
    pub fn gain(&self) -> f64 {
        match self {
            RobotModel::Kinematic(k) => k.gain,
            RobotModel::Dynamic(d) => d.gain,
            RobotModel::Unicycle(u) => u.heading_gain(),
        }
    }
}
