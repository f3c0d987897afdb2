//! The simulation driver: adaptive Dormand–Prince integration of a robot under its feedback law,
//! with a safety test on every trial step.
//!
//! Safety: a trial step is rejected (and shrunk) unless every stage point, including the new
//! point, (a) lies within `clearance_fraction` × (smallest clearance at the step's start) of the
//! start — the ball of that radius is free, so the straight segment to every sample is free —,
//! (b) is `Location::Inside` by the map's `locate`, and (c) can be evaluated. After acceptance the
//! clearances of the new point are computed; a non-positive one is a `SimError::LeftWorkspace`
//! (it can only mean that `locate` and `clearances` disagree), never a result.
//!
//! Step control: standard (error ≤ 1 accepts; h ← h · clamp(0.9 err^{−1/5}, 0.2, 5), no growth
//! right after a rejection). Stops: goal reached, stall (Lyapunov function flat over a window),
//! time limit, step budget, observer.

use super::dopri::{self, ERROR_EXPONENT, Tolerance};
use super::observer::{Flow, NoObserver, Observer, Progress};
use super::params::SimParams;
use super::record::{PoseSample, RunRecord, Sample, SimError, Start, StopReason};
use crate::C64;
use crate::control::{Dynamic, Kinematic, Pose, RobotModel, UnicycleLaw};
use crate::navigation::PulledBack;
use crate::transform::{BoundaryRole, EvalError, Location, Transformation};

/// Runs robots on one pulled-back navigation function with fixed settings.
#[derive(Debug)]
pub struct Simulator<'n, 'a, T: Transformation + ?Sized> {
    nav: &'n PulledBack<'a, T>,
    robot: RobotModel,
    params: SimParams,
}

impl<'n, 'a, T: Transformation + ?Sized> Simulator<'n, 'a, T> {
    /// Validates `params`.
    pub fn new(
        nav: &'n PulledBack<'a, T>,
        robot: impl Into<RobotModel>,
        params: SimParams,
    ) -> Result<Self, SimError> {
        params.validate()?;
        Ok(Simulator {
            nav,
            robot: robot.into(),
            params,
        })
    }

    pub fn params(&self) -> &SimParams {
        &self.params
    }

    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// One run from `start` (a position, or a [`Start`] with a velocity for the dynamic model).
    pub fn run(&self, start: impl Into<Start>) -> Result<RunRecord, SimError> {
        self.run_observed(start, &mut NoObserver)
    }

    /// One run, reporting progress to `observer` after every accepted step.
    pub fn run_observed(
        &self,
        start: impl Into<Start>,
        observer: &mut dyn Observer,
    ) -> Result<RunRecord, SimError> {
        let start = start.into();
        match &self.robot {
            RobotModel::Kinematic(k) => {
                if start.velocity != C64::new(0.0, 0.0) {
                    return Err(SimError::VelocityForKinematic {
                        velocity: start.velocity,
                    });
                }
                drive(k, self.nav, &self.params, start, observer)
            }
            RobotModel::Dynamic(d) => {
                let model = DynamicRun {
                    law: *d,
                    goal_curvature: self.nav.goal_curvature(),
                };
                drive(&model, self.nav, &self.params, start, observer)
            }
            RobotModel::Unicycle(_) => Err(SimError::NeedsPose),
        }
    }

    /// One run of a unicycle from `pose`, moving at `speed` (must be 0 without an acceleration
    /// limit: the speed is then the law's); the record's `poses` hold θ, v, ω per sample.
    pub fn run_pose(&self, pose: Pose, speed: f64) -> Result<RunRecord, SimError> {
        self.run_pose_observed(pose, speed, &mut NoObserver)
    }

    /// [`Simulator::run_pose`], reporting progress to `observer`.
    pub fn run_pose_observed(
        &self,
        pose: Pose,
        speed: f64,
        observer: &mut dyn Observer,
    ) -> Result<RunRecord, SimError> {
        let RobotModel::Unicycle(u) = &self.robot else {
            return Err(SimError::PoseForPointRobot);
        };
        if !(pose.heading.is_finite() && speed.is_finite()) {
            return Err(SimError::NotFinite {
                t: 0.0,
                x: pose.position,
            });
        }
        if u.max_acceleration().is_none() && speed != 0.0 {
            return Err(SimError::VelocityForKinematic {
                velocity: C64::from_polar(speed, pose.heading),
            });
        }
        if self.nav.map().locate(pose.position) != Location::Inside {
            return Err(SimError::StartNotInside {
                start: pose.position,
                location: self.nav.map().locate(pose.position),
            });
        }
        let law = u.bind(self.nav).map_err(SimError::StartEval)?;
        let model = UnicycleRun {
            law,
            heading: pose.heading,
            speed,
        };
        let start = Start {
            position: pose.position,
            velocity: C64::from_polar(speed, pose.heading),
        };
        drive(&model, self.nav, &self.params, start, observer)
    }
}

/// A unicycle law with its initial heading and speed, as a first-order system on
/// y = [x + iy, θ + i v] (v is a state only with an acceleration limit; otherwise Im y₁ stays 0
/// and v is the law's).
struct UnicycleRun<'n, 'a, T: Transformation + ?Sized> {
    law: UnicycleLaw<'n, PulledBack<'a, T>>,
    heading: f64,
    speed: f64,
}

/// Rate at which a speed-limited v follows the law: the acceleration limit is reached for a
/// speed error of 5 % of the top speed.
const SPEED_FOLLOW: f64 = 0.05;

impl<T: Transformation + ?Sized> Model<2> for UnicycleRun<'_, '_, T> {
    fn state(&self, start: Start) -> [C64; 2] {
        [start.position, C64::new(self.heading, self.speed)]
    }
    fn position(y: &[C64; 2]) -> C64 {
        y[0]
    }
    fn velocity(_: &[C64; 2], f: &[C64; 2]) -> C64 {
        f[0]
    }
    #[inline]
    fn rhs<U: Transformation + ?Sized>(
        &self,
        _: &PulledBack<'_, U>,
        y: &[C64; 2],
    ) -> Result<([C64; 2], Level), EvalError> {
        let pose = Pose {
            position: y[0],
            heading: y[1].re,
        };
        let u = self.law.unicycle();
        let measured = u.max_acceleration().map(|_| y[1].im);
        let c = self.law.law_moving(pose, measured)?;
        let (v, dv) = match u.max_acceleration() {
            None => (c.v, 0.0),
            Some(a) => {
                let v = y[1].im;
                let k = a / (SPEED_FOLLOW * u.max_speed());
                (v, (k * (c.v - v)).clamp(-a, a))
            }
        };
        Ok((
            [
                v * C64::from_polar(1.0, pose.heading),
                C64::new(c.omega, dv),
            ],
            Level::of(c.phi),
        ))
    }
    fn lyapunov(&self, level: Level, y: &[C64; 2]) -> f64 {
        match self.law.handover() {
            Some(ho) if (y[0] - self.law.goal()).norm() <= ho.radius => {
                ho.level * ((y[0] - self.law.goal()).norm() / ho.radius).powi(2)
            }
            _ => level.phi,
        }
    }
    fn arrived(&self, y: &[C64; 2], _: C64, params: &SimParams) -> bool {
        let pose = Pose {
            position: y[0],
            heading: y[1].re,
        };
        self.law.arrived(pose, params.goal_tolerance)
            && (self.law.unicycle().max_acceleration().is_none()
                || y[1].im.abs() <= params.velocity_tolerance)
    }
    fn at_rest(&self, y: &[C64; 2], f: &[C64; 2], params: &SimParams) -> bool {
        f[0].norm() <= params.velocity_tolerance
            && f[1].re.abs() <= params.velocity_tolerance
            && y[1].im.abs() <= params.velocity_tolerance
    }
    fn pose(&self, y: &[C64; 2], f: &[C64; 2]) -> Option<PoseSample> {
        let theta = y[1].re;
        Some(PoseSample {
            theta,
            v: (f[0] * C64::from_polar(1.0, -theta)).re,
            omega: f[1].re,
        })
    }
}

/// φ̃ and 1 − φ̃ at a state.
#[derive(Clone, Copy, Debug)]
struct Level {
    phi: f64,
    complement: f64,
}

impl Level {
    fn of(phi: f64) -> Level {
        Level {
            phi,
            complement: 1.0 - phi,
        }
    }
}

/// A robot model as a first-order system y′ = f(y) with N complex components.
trait Model<const N: usize> {
    fn state(&self, start: Start) -> [C64; N];
    fn position(y: &[C64; N]) -> C64;
    fn velocity(y: &[C64; N], f: &[C64; N]) -> C64;
    /// f(y), φ̃ and 1 − φ̃ at the position (the complement is exact only where a law needs it,
    /// [`Dynamic`]'s normalised law; `1 − φ̃` otherwise).
    fn rhs<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        y: &[C64; N],
    ) -> Result<([C64; N], Level), EvalError>;
    fn lyapunov(&self, level: Level, y: &[C64; N]) -> f64;
    fn arrived(&self, y: &[C64; N], goal: C64, params: &SimParams) -> bool;
    /// Whether a flat Lyapunov function means the robot is stuck: always for the kinematic
    /// model (V̇ = −sK|∇φ̃|²); for the dynamic one only at rest (V̇ = −λ|ẋ|² says nothing
    /// when λ = 0); for a unicycle only when it neither moves nor turns.
    fn at_rest(&self, y: &[C64; N], f: &[C64; N], params: &SimParams) -> bool;
    /// θ, v, ω of a unicycle (`None` for point robots).
    fn pose(&self, _y: &[C64; N], _f: &[C64; N]) -> Option<PoseSample> {
        None
    }
}

impl Model<1> for Kinematic {
    fn state(&self, start: Start) -> [C64; 1] {
        [start.position]
    }
    fn position(y: &[C64; 1]) -> C64 {
        y[0]
    }
    fn velocity(_: &[C64; 1], f: &[C64; 1]) -> C64 {
        f[0]
    }
    #[inline]
    fn rhs<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        y: &[C64; 1],
    ) -> Result<([C64; 1], Level), EvalError> {
        let q = self.query(nav, y[0])?;
        Ok(([q.u], Level::of(q.phi)))
    }
    fn lyapunov(&self, level: Level, _: &[C64; 1]) -> f64 {
        level.phi
    }
    fn arrived(&self, y: &[C64; 1], goal: C64, params: &SimParams) -> bool {
        (y[0] - goal).norm() <= params.goal_tolerance
    }
    fn at_rest(&self, _: &[C64; 1], _: &[C64; 1], _: &SimParams) -> bool {
        true
    }
}

/// A dynamic law with the goal curvature its energy needs.
struct DynamicRun {
    law: Dynamic,
    goal_curvature: f64,
}

impl Model<2> for DynamicRun {
    fn state(&self, start: Start) -> [C64; 2] {
        [start.position, start.velocity]
    }
    fn position(y: &[C64; 2]) -> C64 {
        y[0]
    }
    fn velocity(y: &[C64; 2], _: &[C64; 2]) -> C64 {
        y[1]
    }
    #[inline]
    fn rhs<T: Transformation + ?Sized>(
        &self,
        nav: &PulledBack<'_, T>,
        y: &[C64; 2],
    ) -> Result<([C64; 2], Level), EvalError> {
        let q = self.law.query(nav, y[0], y[1])?;
        let level = Level {
            phi: q.phi,
            complement: q.complement,
        };
        Ok(([y[1], q.u / self.law.mass()], level))
    }
    fn lyapunov(&self, level: Level, y: &[C64; 2]) -> f64 {
        self.law
            .energy(self.goal_curvature, level.phi, level.complement, y[1])
    }
    fn arrived(&self, y: &[C64; 2], goal: C64, params: &SimParams) -> bool {
        (y[0] - goal).norm() <= params.goal_tolerance && y[1].norm() <= params.velocity_tolerance
    }
    fn at_rest(&self, y: &[C64; 2], _: &[C64; 2], params: &SimParams) -> bool {
        y[1].norm() <= params.velocity_tolerance
    }
}

/// Why a stage evaluation failed.
enum StageFailure {
    /// Farther from the step's start than the safe radius (displacement given).
    TooFar(f64),
    /// Not inside the workspace, or the map refused it.
    Unsafe,
    /// A non-finite state or field.
    NotFinite(C64),
}

fn is_finite<const N: usize>(v: &[C64; N]) -> bool {
    v.iter().all(|c| c.re.is_finite() && c.im.is_finite())
}

fn role(index: usize) -> BoundaryRole {
    if index == 0 {
        BoundaryRole::Outer
    } else {
        BoundaryRole::Obstacle(index - 1)
    }
}

fn drive<const N: usize, M: Model<N>, T: Transformation + ?Sized>(
    model: &M,
    nav: &PulledBack<'_, T>,
    params: &SimParams,
    start: Start,
    observer: &mut dyn Observer,
) -> Result<RunRecord, SimError> {
    let map = nav.map();
    let goal = nav.goal();
    let x0 = start.position;
    match map.locate(x0) {
        Location::Inside => {}
        location => {
            return Err(SimError::StartNotInside {
                start: x0,
                location,
            });
        }
    }
    let mut y = model.state(start);
    if !is_finite(&y) {
        return Err(SimError::NotFinite { t: 0.0, x: x0 });
    }
    let mut evaluations = 1;
    let (mut f, mut level) = model.rhs(nav, &y).map_err(SimError::StartEval)?;
    if !is_finite(&f) || !level.phi.is_finite() {
        return Err(SimError::NotFinite { t: 0.0, x: x0 });
    }
    let mut clear = Vec::new();
    map.clearances(x0, &mut clear);
    if let Some((i, &c)) = clear
        .iter()
        .enumerate()
        .find(|(_, c)| c.is_nan() || **c <= 0.0)
    {
        let location = if c < 0.0 {
            Location::Outside(role(i))
        } else {
            Location::OnBoundary(role(i))
        };
        return Err(SimError::StartNotInside {
            start: x0,
            location,
        });
    }
    let mut min_clear = clear.clone();
    let mut clear_now = clear.iter().copied().fold(f64::INFINITY, f64::min);

    let mut t = 0.0;
    let v0 = model.lyapunov(level, &y);
    let mut samples = vec![Sample {
        t,
        x: x0,
        v: M::velocity(&y, &f),
        phi: level.phi,
        lyapunov: v0,
    }];
    let mut poses: Vec<PoseSample> = model.pose(&y, &f).into_iter().collect();
    let tol = Tolerance {
        rtol: params.rtol,
        atol: params.atol,
        origin: nav.goal(),
    };
    let mut h = match params.initial_step {
        Some(h) => h,
        None => initial_step(model, nav, &y, &f, tol, &mut evaluations),
    };
    let (mut accepted, mut rejected, mut unsafe_steps) = (0usize, 0usize, 0usize);
    let mut rejections_in_row = 0usize;
    let mut stalled = false;

    let stop = loop {
        if model.arrived(&y, goal, params) {
            break StopReason::GoalReached;
        }
        if stalled {
            break StopReason::Stalled;
        }
        let remaining = params.t_max - t;
        if remaining <= params.min_step {
            break StopReason::TimeLimit;
        }
        if accepted + rejected + unsafe_steps >= params.max_steps {
            break StopReason::StepLimit;
        }
        h = h.min(params.max_step);
        if h < params.min_step || t + h == t {
            return Err(SimError::StepSizeUnderflow {
                t,
                x: M::position(&y),
                h,
                rejections: rejections_in_row,
            });
        }
        // Land exactly on t_max, without leaving a sliver of a last step (stretch ≤ 11 %).
        if h > 0.9 * remaining {
            h = remaining;
        }

        let x_n = M::position(&y);
        let radius = params.clearance_fraction * clear_now;
        let mut stage = |s: &[C64; N]| -> Result<([C64; N], Level), StageFailure> {
            let x = M::position(s);
            if !is_finite(s) {
                return Err(StageFailure::NotFinite(x));
            }
            let displacement = (x - x_n).norm();
            if displacement > radius {
                return Err(StageFailure::TooFar(displacement));
            }
            if map.locate(x) != Location::Inside {
                return Err(StageFailure::Unsafe);
            }
            evaluations += 1;
            let (d, level) = model.rhs(nav, s).map_err(|_| StageFailure::Unsafe)?;
            if !is_finite(&d) || !level.phi.is_finite() {
                return Err(StageFailure::NotFinite(x));
            }
            Ok((d, level))
        };
        let trial = match dopri::step(&mut stage, &y, &f, h, tol) {
            Ok(trial) => trial,
            Err(StageFailure::NotFinite(x)) => return Err(SimError::NotFinite { t, x }),
            Err(StageFailure::TooFar(displacement)) => {
                unsafe_steps += 1;
                rejections_in_row += 1;
                // Stage displacements grow about linearly with h.
                h *= (0.9 * radius / displacement).clamp(0.1, 0.9);
                continue;
            }
            Err(StageFailure::Unsafe) => {
                unsafe_steps += 1;
                rejections_in_row += 1;
                h *= 0.5;
                continue;
            }
        };
        if trial.error.is_nan() {
            return Err(SimError::NotFinite { t, x: x_n });
        }
        if trial.error > 1.0 {
            rejected += 1;
            rejections_in_row += 1;
            h *= (0.9 * trial.error.powf(-ERROR_EXPONENT)).max(0.2);
            continue;
        }

        // Accept.
        t += h;
        y = trial.y;
        f = trial.f;
        level = trial.aux;
        let x = M::position(&y);
        map.clearances(x, &mut clear);
        for (i, (&c, m)) in clear.iter().zip(min_clear.iter_mut()).enumerate() {
            if c.is_nan() || c <= 0.0 {
                return Err(SimError::LeftWorkspace {
                    t,
                    x,
                    boundary: role(i),
                    clearance: c,
                });
            }
            *m = m.min(c);
        }
        clear_now = clear.iter().copied().fold(f64::INFINITY, f64::min);
        let lyapunov = model.lyapunov(level, &y);
        samples.push(Sample {
            t,
            x,
            v: M::velocity(&y, &f),
            phi: level.phi,
            lyapunov,
        });
        poses.extend(model.pose(&y, &f));
        accepted += 1;
        let mut factor = if trial.error == 0.0 {
            5.0
        } else {
            (0.9 * trial.error.powf(-ERROR_EXPONENT)).clamp(0.2, 5.0)
        };
        if rejections_in_row > 0 {
            factor = factor.min(1.0);
        }
        rejections_in_row = 0;
        h *= factor;

        // Stall: V has not decreased by more than stall_rtol·V over the last `stall_window`
        // time units or the last `stall_steps` accepted steps (the second catches a robot held
        // at a saddle by tiny, stability-limited steps of a stiff speed-normalised field).
        let flat = |old: f64| old - lyapunov <= params.stall_rtol * old.abs();
        let since = samples.partition_point(|s| s.t <= t - params.stall_window);
        let n = samples.len();
        stalled = (x - goal).norm() > params.goal_tolerance
            && model.at_rest(&y, &f, params)
            && ((since > 0 && flat(samples[since - 1].lyapunov))
                || (n > params.stall_steps && flat(samples[n - 1 - params.stall_steps].lyapunov)));

        let progress = Progress {
            sample: samples.last().expect("just pushed"),
            distance_to_goal: (x - goal).norm(),
            accepted_steps: accepted,
            rejected_steps: rejected,
            unsafe_steps,
            t_max: params.t_max,
        };
        if observer.observe(&progress) == Flow::Stop {
            break StopReason::Cancelled;
        }
    };

    let x = M::position(&y);
    Ok(RunRecord {
        start,
        goal,
        stop,
        final_distance: (x - goal).norm(),
        min_clearance: min_clear,
        final_time: t,
        accepted_steps: accepted,
        rejected_steps: rejected,
        unsafe_steps,
        evaluations,
        samples,
        poses,
    })
}

/// Hairer's starting-step heuristic (Solving ODEs I, §II.4): h from |y|/|f| and from an
/// estimate of f′, using one extra evaluation (skipped if that point cannot be evaluated).
fn initial_step<const N: usize, M: Model<N>, T: Transformation + ?Sized>(
    model: &M,
    nav: &PulledBack<'_, T>,
    y: &[C64; N],
    f: &[C64; N],
    tol: Tolerance,
    evaluations: &mut usize,
) -> f64 {
    let norm = |v: &[C64; N]| {
        let mut s = 0.0;
        for (i, (vi, yi)) in v.iter().zip(y).enumerate() {
            let yi = if i == 0 { yi - tol.origin } else { *yi };
            s += (vi.re / (tol.atol + tol.rtol * yi.re.abs())).powi(2);
            s += (vi.im / (tol.atol + tol.rtol * yi.im.abs())).powi(2);
        }
        (s / (2 * N) as f64).sqrt()
    };
    let (d0, d1) = (norm(y), norm(f));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let mut y1 = *y;
    for (a, b) in y1.iter_mut().zip(f) {
        *a += h0 * b;
    }
    if nav.map().locate(M::position(&y1)) != Location::Inside {
        return h0;
    }
    *evaluations += 1;
    let Ok((f1, _)) = model.rhs(nav, &y1) else {
        return h0;
    };
    let mut df = f1;
    for (a, b) in df.iter_mut().zip(f) {
        *a -= b;
    }
    let d2 = norm(&df) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(ERROR_EXPONENT)
    };
    (100.0 * h0).min(h1)
}
