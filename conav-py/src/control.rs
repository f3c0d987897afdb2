//! The feedback laws of the library's `control` module on a `Navigation`, one command per
//! state (or per row of an array of states), and the real-time `Controller`.
//!
//! ```text
//! Kinematic.command(x)          u = −K ∇φ̃(x)  (× the speed normalisation s(x) if speed is set)
//! Dynamic.command(x, v)         u = −K ∇φ̃(x) − λ v   (a force: the acceleration is u / m)
//! Unicycle.command(pose)        (v, ω): heading descent with the limits applied (T″ needed)
//! Controller(robot).command(state, velocity)   one state → one command, limits applied
//! ```
//!
//! A single point (Python complex) is answered without releasing the GIL, which would cost
//! more than the command; arrays of more than [`DETACH_ABOVE`] points release it.
//!
//! `Unicycle` and `Controller` keep the library's borrowing law objects next to the
//! `Arc<Pulled>` they borrow from (see [`Pulled::nav_static`]): the law field is declared
//! first, so it is dropped before the `Arc`.

use crate::errors::{ControlError, EvalError, raise};
use crate::navigation::{Navigation, Pulled};
use crate::points::{self, Form, NAN, OnError, Points};
use conav::C64;
use conav::conformal::ConformalMap;
use conav::control::{
    Command, Controller as LibController, ControllerError, Dynamic as LibDynamic,
    Kinematic as LibKinematic, Phase, Pose, RobotModel, RobotState, SpeedProfile,
    Unicycle as LibUnicycle, UnicycleLaw,
};
use conav::mission::DEFAULT_SLOWDOWN_FRACTION;
use conav::navigation::PulledBack;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};
use std::sync::Arc;

/// Arrays of more points than this are evaluated with the GIL released.
const DETACH_ABOVE: usize = 64;

/// Runs `f` on the points, with the GIL released for large batches.
fn run<T: Send>(py: Python<'_>, n: usize, f: impl FnOnce() -> T + Send) -> T {
    if n > DETACH_ABOVE { py.detach(f) } else { f() }
}

/// The first failure raises `conav.EvalError` naming the point, unless `errors="nan"`.
fn check(
    pts: &Points,
    first: Option<(usize, conav::transform::EvalError)>,
    on_error: OnError,
) -> PyResult<()> {
    match (on_error, first) {
        (OnError::Raise, Some((k, e))) => {
            Err(EvalError::new_err(format!("{}: {e}", pts.describe("x", k))))
        }
        _ => Ok(()),
    }
}

/// The kinematic robot ẋ = u = −K ∇φ̃(x), optionally speed-normalised to `speed` with a
/// slow-down within `slowdown_radius` of the goal (default 2 % of the workspace diameter, as
/// for scene robots).
///
/// `Kinematic(nav, gain=1.0, speed=None, slowdown_radius=None)`; invalid parameters raise
/// `conav.ControlError`.
#[pyclass(frozen, module = "conav", name = "Kinematic")]
pub struct Kinematic {
    law: LibKinematic,
    pulled: Arc<Pulled>,
}

#[pymethods]
impl Kinematic {
    #[new]
    #[pyo3(signature = (nav, gain = conav::control::DEFAULT_GAIN, speed = None, slowdown_radius = None))]
    fn py_new(
        nav: &Bound<'_, Navigation>,
        gain: f64,
        speed: Option<f64>,
        slowdown_radius: Option<f64>,
    ) -> PyResult<Kinematic> {
        let nav = nav.get();
        let mut law = LibKinematic::new(gain).map_err(|e| raise::<ControlError>(&e))?;
        match (speed, slowdown_radius) {
            (Some(speed), r) => {
                let r = r.unwrap_or_else(|| {
                    DEFAULT_SLOWDOWN_FRACTION * nav.pulled.nav().map().region().diameter()
                });
                law = law.with_speed(
                    SpeedProfile::new(speed, r).map_err(|e| raise::<ControlError>(&e))?,
                );
            }
            (None, Some(_)) => return Err(PyValueError::new_err("slowdown_radius needs speed")),
            (None, None) => {}
        }
        Ok(Kinematic {
            law,
            pulled: nav.pulled.clone(),
        })
    }

    /// The gain K.
    #[getter]
    fn gain(&self) -> f64 {
        self.law.gain()
    }

    /// The cruise speed of the speed-normalised law, or None.
    #[getter]
    fn speed(&self) -> Option<f64> {
        self.law.speed_profile().map(|p| p.speed())
    }

    /// kin.command(x, *, errors="raise") -> u
    ///
    /// The velocity command at position(s) x: complex → complex, real (..., 2) → real
    /// (..., 2). A position outside the workspace or not finite raises `conav.EvalError`
    /// (NaN with errors="nan").
    #[pyo3(signature = (x, *, errors = "raise"))]
    fn command<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let on_error = OnError::parse(errors)?;
        let pts = points::read(x, "x")?;
        let (law, pulled, xs) = (&self.law, &self.pulled, &pts.zs);
        let (u, first) = run(py, xs.len(), || {
            let nav = pulled.nav();
            let mut first = None;
            let u: Vec<C64> = xs
                .iter()
                .enumerate()
                .map(|(k, &x)| match law.query(nav, x) {
                    Ok(q) => q.u,
                    Err(e) => {
                        first.get_or_insert((k, e));
                        NAN
                    }
                })
                .collect();
            (u, first)
        });
        check(&pts, first, on_error)?;
        points::complex_out(py, &pts.form, u)
    }

    fn __repr__(&self) -> String {
        format!(
            "Kinematic(gain={}, speed={:?})",
            self.law.gain(),
            self.speed()
        )
    }
}

/// Why a dynamic command failed at a point.
enum Failure {
    Eval(conav::transform::EvalError),
    Velocity(C64),
}

/// The dynamic robot m ẍ = u = −K ∇φ̃(x) − λ ẋ.
///
/// `Dynamic(nav, gain=1.0, mass=1.0, damping=1.0)`; invalid parameters raise
/// `conav.ControlError`.
#[pyclass(frozen, module = "conav", name = "Dynamic")]
pub struct Dynamic {
    law: LibDynamic,
    pulled: Arc<Pulled>,
}

#[pymethods]
impl Dynamic {
    #[new]
    #[pyo3(signature = (nav, gain = conav::control::DEFAULT_GAIN, mass = 1.0, damping = 1.0))]
    fn py_new(
        nav: &Bound<'_, Navigation>,
        gain: f64,
        mass: f64,
        damping: f64,
    ) -> PyResult<Dynamic> {
        let law = LibDynamic::new(gain, mass, damping).map_err(|e| raise::<ControlError>(&e))?;
        Ok(Dynamic {
            law,
            pulled: nav.get().pulled.clone(),
        })
    }

    /// The gain K.
    #[getter]
    fn gain(&self) -> f64 {
        self.law.gain()
    }

    /// The mass m.
    #[getter]
    fn mass(&self) -> f64 {
        self.law.mass()
    }

    /// The damping λ.
    #[getter]
    fn damping(&self) -> f64 {
        self.law.damping()
    }

    /// dyn.command(x, v, *, errors="raise") -> u
    ///
    /// The force at position(s) x with velocity(ies) v (same form and shape as x); the
    /// acceleration is u / mass. Errors as `Kinematic.command`; a velocity that is not finite
    /// raises `conav.EvalError` naming it (NaN with errors="nan").
    #[pyo3(signature = (x, v, *, errors = "raise"))]
    fn command<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let on_error = OnError::parse(errors)?;
        let pts = points::read(x, "x")?;
        let vel = points::read(v, "v")?;
        if vel.form != pts.form {
            return Err(PyValueError::new_err(format!(
                "x and v must have the same form and shape, got {:?} and {:?}",
                pts.form, vel.form
            )));
        }
        let (law, pulled, xs, vs) = (&self.law, &self.pulled, &pts.zs, &vel.zs);
        let (u, first) = run(py, xs.len(), || {
            let nav = pulled.nav();
            let mut first = None;
            let u: Vec<C64> = xs
                .iter()
                .zip(vs)
                .enumerate()
                .map(|(k, (&x, &v))| {
                    if !(v.re.is_finite() && v.im.is_finite()) {
                        first.get_or_insert((k, Failure::Velocity(v)));
                        return NAN;
                    }
                    match law.query(nav, x, v) {
                        Ok(q) => q.u,
                        Err(e) => {
                            first.get_or_insert((k, Failure::Eval(e)));
                            NAN
                        }
                    }
                })
                .collect();
            (u, first)
        });
        if let (OnError::Raise, Some((k, f))) = (on_error, first) {
            return Err(match f {
                Failure::Eval(e) => EvalError::new_err(format!("{}: {e}", pts.describe("x", k))),
                Failure::Velocity(v) => EvalError::new_err(format!(
                    "{} = ({}, {}) is not finite",
                    vel.describe("v", k),
                    v.re,
                    v.im
                )),
            });
        }
        points::complex_out(py, &pts.form, u)
    }

    fn __repr__(&self) -> String {
        format!(
            "Dynamic(gain={}, mass={}, damping={})",
            self.law.gain(),
            self.law.mass(),
            self.law.damping()
        )
    }
}

/// Checks a limit the library does not check itself (a `Controller`'s `dt` and `max_speed`).
fn positive(name: &'static str, value: f64) -> PyResult<f64> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(raise::<ControlError>(&conav::control::ControlError {
            name,
            value,
            requirement: "positive and finite",
        }))
    }
}

fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Descent => "descent",
        Phase::FinalPose => "final_pose",
    }
}

/// The library's unicycle law borrowing the navigation function of an `Arc<Pulled>`.
type Law = UnicycleLaw<'static, PulledBack<'static, ConformalMap>>;

/// A differential-drive (unicycle) robot ẋ = v e^{iθ}, θ̇ = ω on a navigation function:
/// v = v_max σ cos(θ − θ_d) towards θ_d = arg(−∇φ̃) (so φ̃ never rises whatever ω), ω = −k e
/// plus the turning feed-forward from the Hessian of φ̃ (T″), both scaled by one factor to
/// |v| ≤ max_speed, |ω| ≤ max_turn_rate; with a final heading, a polar pose controller inside
/// an obstacle-free ball around the goal.
///
/// `Unicycle(nav, max_speed=0.5, max_turn_rate=2.0, *, max_acceleration=None, reverse=False,
/// final_heading=None, heading_gain=None, slowdown_radius=None, handover_radius=None)`:
/// defaults as for a scene's `model = "unicycle"` robot (heading gain 2·max_turn_rate,
/// slow-down radius max_speed/max_turn_rate, hand-over radius 4 × 2 % of the workspace
/// diameter, at most half the goal's clearance). Limits that are not positive and finite and
/// a final heading that is not finite raise `conav.ControlError`.
#[pyclass(frozen, module = "conav", name = "Unicycle")]
pub struct Unicycle {
    // Declared before `pulled` so it is dropped first (it borrows from it).
    law: Law,
    slowdown_radius: f64,
    goal_tolerance: f64,
    pulled: Arc<Pulled>,
}

#[pymethods]
impl Unicycle {
    #[new]
    #[pyo3(signature = (
        nav,
        max_speed = conav::scene::DEFAULT_MAX_SPEED,
        max_turn_rate = conav::scene::DEFAULT_MAX_TURN_RATE,
        *,
        max_acceleration = None,
        reverse = false,
        final_heading = None,
        heading_gain = None,
        slowdown_radius = None,
        handover_radius = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        py: Python<'_>,
        nav: &Bound<'_, Navigation>,
        max_speed: f64,
        max_turn_rate: f64,
        max_acceleration: Option<f64>,
        reverse: bool,
        final_heading: Option<f64>,
        heading_gain: Option<f64>,
        slowdown_radius: Option<f64>,
        handover_radius: Option<f64>,
    ) -> PyResult<Unicycle> {
        let n = nav.get();
        let err = |e: conav::control::ControlError| raise::<ControlError>(&e);
        let mut model = LibUnicycle::new(max_speed, max_turn_rate).map_err(err)?;
        let diameter = n.pulled.nav().map().region().diameter();
        model = model
            .reversing(reverse)
            .with_handover_radius(
                handover_radius.unwrap_or(4.0 * DEFAULT_SLOWDOWN_FRACTION * diameter),
            )
            .map_err(err)?;
        if let Some(a) = max_acceleration {
            model = model.with_max_acceleration(a).map_err(err)?;
        }
        if let Some(h) = final_heading {
            model = model.with_final_heading(h).map_err(err)?;
        }
        if let Some(k) = heading_gain {
            model = model.with_heading_gain(k).map_err(err)?;
        }
        let slowdown = slowdown_radius.unwrap_or(max_speed / max_turn_rate);
        model = model.with_slowdown_radius(slowdown).map_err(err)?;
        let pulled = n.pulled.clone();
        let goal_tolerance = n.map.get().scene.get().inner.simulation.goal_tolerance;
        // SAFETY: `law` is stored next to `pulled` and dropped before it (field order).
        let field = unsafe { pulled.nav_static() };
        let law = py
            .detach(|| {
                field.map().prepare_second_derivative();
                model.bind(field)
            })
            .map_err(|e| EvalError::new_err(format!("binding the unicycle law: {e}")))?;
        Ok(Unicycle {
            law,
            slowdown_radius: slowdown,
            goal_tolerance,
            pulled,
        })
    }

    /// The speed limit: |v| ≤ max_speed.
    #[getter]
    fn max_speed(&self) -> f64 {
        self.law.unicycle().max_speed()
    }

    /// The turn-rate limit: |ω| ≤ max_turn_rate (rad/s).
    #[getter]
    fn max_turn_rate(&self) -> f64 {
        self.law.unicycle().max_turn_rate()
    }

    /// The acceleration limit |v̇| ≤ max_acceleration, or None.
    #[getter]
    fn max_acceleration(&self) -> Option<f64> {
        self.law.unicycle().max_acceleration()
    }

    /// Whether the robot may drive backwards (v < 0).
    #[getter]
    fn reverse(&self) -> bool {
        self.law.unicycle().reverses()
    }

    /// The heading to arrive with (radians, wrapped to (−π, π]), or None.
    #[getter]
    fn final_heading(&self) -> Option<f64> {
        self.law.unicycle().final_heading()
    }

    /// The heading gain k (1/s): ω = −k e + feed-forward.
    #[getter]
    fn heading_gain(&self) -> f64 {
        self.law.unicycle().heading_gain()
    }

    /// The slow-down radius r of σ = d/√(d² + r²) (d the distance to the goal).
    #[getter]
    fn slowdown_radius(&self) -> f64 {
        self.slowdown_radius
    }

    /// The radius of the obstacle-free ball around the goal in which the pose controller
    /// takes over (with a final heading; None without).
    #[getter]
    fn handover_radius(&self) -> Option<f64> {
        self.law.handover().map(|h| h.radius)
    }

    /// Arrival with a final heading needs |wrap(θ − final_heading)| ≤ this (rad).
    #[getter]
    fn heading_tolerance(&self) -> f64 {
        self.law.unicycle().heading_tolerance()
    }

    /// The goal x_d (complex).
    #[getter]
    fn goal(&self) -> C64 {
        self.law.goal()
    }

    /// uni.command(pose, speed=None, *, dt=None, errors="raise") -> (v, omega)
    ///
    /// The forward speed v and turn rate ω at `pose`: a tuple (x, y, theta) or
    /// (position, theta) with a complex position, or a real array of shape (3,) (answers:
    /// floats) or (..., 3) (answers: arrays of the poses' shape). With `dt` (the control
    /// period) and an acceleration limit, v is kept within speed ± max_acceleration·dt of the
    /// current forward speed `speed` (a float or an array of the poses' shape; default 0);
    /// without `dt` the law itself (as the simulator integrates it). A position outside the
    /// workspace or a pose that is not finite raises `conav.EvalError` naming it (NaN with
    /// errors="nan"); a speed that is not finite raises `ValueError`.
    #[pyo3(signature = (pose, speed = None, *, dt = None, errors = "raise"))]
    fn command<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        speed: Option<&Bound<'py, PyAny>>,
        dt: Option<f64>,
        errors: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let on_error = OnError::parse(errors)?;
        let poses = points::read_poses(pose, "pose")?;
        let speeds = match speed {
            Some(s) => points::per_pose(s, &poses, "speed")?,
            None => vec![0.0; poses.poses.len()],
        };
        let dt = dt.map(|d| positive("dt", d)).transpose()?.unwrap_or(0.0);
        let (law, ps) = (&self.law, &poses.poses);
        let (v, omega, first) = run(py, ps.len(), || {
            let mut first = None;
            let mut v = Vec::with_capacity(ps.len());
            let mut omega = Vec::with_capacity(ps.len());
            for (k, (&(position, heading), &speed)) in ps.iter().zip(&speeds).enumerate() {
                match unicycle_command(law, position, heading, speed, dt) {
                    Ok((a, b)) => {
                        v.push(a);
                        omega.push(b);
                    }
                    Err(e) => {
                        first.get_or_insert((k, e));
                        v.push(f64::NAN);
                        omega.push(f64::NAN);
                    }
                }
            }
            (v, omega, first)
        });
        if let (OnError::Raise, Some((k, e))) = (on_error, first) {
            return Err(EvalError::new_err(format!(
                "{}: {e}",
                poses.describe("pose", k)
            )));
        }
        Ok((
            points::pose_out(py, &poses.shape, v)?,
            points::pose_out(py, &poses.shape, omega)?,
        ))
    }

    /// uni.evaluate(pose) -> dict
    ///
    /// The law at one pose with its parts: v, omega, phi (φ̃ at the position), lyapunov (the
    /// law's Lyapunov function: φ̃, or the pose controller's inside the hand-over ball) and
    /// phase ("descent" or "final_pose"). Errors as `command`.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let poses = points::read_poses(pose, "pose")?;
        let &[(position, heading)] = poses.poses.as_slice() else {
            return Err(PyValueError::new_err(format!(
                "pose: evaluate takes one pose, got {} (use command for arrays)",
                poses.poses.len()
            )));
        };
        if !heading.is_finite() {
            return Err(EvalError::new_err(format!(
                "pose: heading {heading} is not finite"
            )));
        }
        let c = self
            .law
            .law(Pose { position, heading })
            .map_err(|e| EvalError::new_err(format!("pose: {e}")))?;
        let d = PyDict::new(py);
        d.set_item("v", c.v)?;
        d.set_item("omega", c.omega)?;
        d.set_item("phi", c.phi)?;
        d.set_item("lyapunov", c.lyapunov)?;
        d.set_item("phase", phase_name(c.phase))?;
        Ok(d)
    }

    /// uni.arrived(pose, tolerance=None) -> bool
    ///
    /// Within `tolerance` (default: the scene's goal tolerance) of the goal and, with a final
    /// heading, within `heading_tolerance` of it.
    #[pyo3(signature = (pose, tolerance = None))]
    fn arrived(&self, pose: &Bound<'_, PyAny>, tolerance: Option<f64>) -> PyResult<bool> {
        let poses = points::read_poses(pose, "pose")?;
        let &[(position, heading)] = poses.poses.as_slice() else {
            return Err(PyValueError::new_err("pose: arrived takes one pose"));
        };
        let tolerance = tolerance.unwrap_or(self.goal_tolerance);
        Ok(self.law.arrived(Pose { position, heading }, tolerance))
    }

    fn __repr__(&self) -> String {
        let u = self.law.unicycle();
        let opt = |x: Option<f64>| x.map_or("None".to_string(), |x| x.to_string());
        format!(
            "Unicycle(max_speed={}, max_turn_rate={}, max_acceleration={}, reverse={}, final_heading={})",
            u.max_speed(),
            u.max_turn_rate(),
            opt(u.max_acceleration()),
            if u.reverses() { "True" } else { "False" },
            opt(u.final_heading())
        )
    }
}

/// One unicycle command; a heading that is not finite is an error (the library would answer
/// NaN).
#[inline]
fn unicycle_command(
    law: &Law,
    position: C64,
    heading: f64,
    speed: f64,
    dt: f64,
) -> Result<(f64, f64), String> {
    if !heading.is_finite() {
        return Err(format!("heading {heading} is not finite"));
    }
    let c = law
        .command(Pose { position, heading }, speed, dt)
        .map_err(|e| e.to_string())?;
    Ok((c.v, c.omega))
}

/// Which robot a `Controller` drives.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Robot {
    Kinematic,
    Dynamic,
    /// A unicycle; `true` with an acceleration limit (it needs the current speed and dt).
    Unicycle(bool),
}

/// The real-time controller: one call from a robot's measured state to its command, with the
/// limits applied and nothing allocated in the library (`conav::control::Controller`).
///
/// `Controller(robot, *, dt=None, max_speed=None)` for a `Kinematic`, `Dynamic` or `Unicycle`
/// robot: `dt` the control period (needed by a unicycle with max_acceleration; a call may
/// pass its own), `max_speed` a speed limit for a kinematic robot (|ẋ| scaled down to it: the
/// same path, the same guarantee). Then
///
/// * kinematic: `command(x)` → the velocity ẋ (complex, or a (2,) array for x = (x, y));
/// * dynamic: `command(x, v)` → the force m ẍ (same forms);
/// * unicycle: `command((x, y, theta), speed)` → (v, omega) floats; `speed` the current
///   forward speed (needed with an acceleration limit, else ignored).
///
/// A position outside the workspace or a state that is not finite raises `conav.EvalError`;
/// invalid dt/max_speed raise `conav.ControlError`; a state of the wrong kind `TypeError`.
#[pyclass(frozen, module = "conav", name = "Controller")]
pub struct Controller {
    // Declared before `pulled` so it is dropped first (it borrows from it).
    ctrl: LibController<'static, 'static, ConformalMap>,
    robot: Robot,
    dt: Option<f64>,
    max_speed: Option<f64>,
    robot_object: Py<PyAny>,
    /// Keeps the navigation function `ctrl` borrows alive.
    _pulled: Arc<Pulled>,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (robot, *, dt = None, max_speed = None))]
    fn py_new(
        py: Python<'_>,
        robot: &Bound<'_, PyAny>,
        dt: Option<f64>,
        max_speed: Option<f64>,
    ) -> PyResult<Controller> {
        let dt = dt.map(|d| positive("dt", d)).transpose()?;
        let max_speed = max_speed.map(|s| positive("max_speed", s)).transpose()?;
        let (model, kind, pulled): (RobotModel, Robot, Arc<Pulled>) =
            if let Ok(k) = robot.cast::<Kinematic>() {
                let k = k.get();
                (k.law.into(), Robot::Kinematic, k.pulled.clone())
            } else if let Ok(d) = robot.cast::<Dynamic>() {
                let d = d.get();
                (d.law.into(), Robot::Dynamic, d.pulled.clone())
            } else if let Ok(u) = robot.cast::<Unicycle>() {
                let u = u.get();
                let model = *u.law.unicycle();
                let limited = model.max_acceleration().is_some();
                (model.into(), Robot::Unicycle(limited), u.pulled.clone())
            } else {
                return Err(PyTypeError::new_err(format!(
                    "robot must be a conav.Kinematic, conav.Dynamic or conav.Unicycle, got {}",
                    robot.get_type().name()?
                )));
            };
        if max_speed.is_some() && kind != Robot::Kinematic {
            return Err(PyValueError::new_err(
                "max_speed limits a kinematic robot only (a unicycle's limits are its own max_speed and max_turn_rate)",
            ));
        }
        if kind == Robot::Unicycle(true) && dt.is_none() {
            return Err(PyValueError::new_err(
                "a unicycle with max_acceleration needs dt, the control period (its acceleration limit is applied over one period)",
            ));
        }
        // SAFETY: `ctrl` is stored next to `pulled` and dropped before it (field order).
        let nav = unsafe { pulled.nav_static() };
        let mut ctrl = py
            .detach(|| LibController::new(nav, model))
            .map_err(|e| EvalError::new_err(format!("binding the controller: {e}")))?;
        if let Some(limit) = max_speed {
            ctrl = ctrl.with_max_speed(limit);
        }
        Ok(Controller {
            ctrl,
            robot: kind,
            dt,
            max_speed,
            robot_object: robot.clone().unbind(),
            _pulled: pulled,
        })
    }

    /// The robot (Kinematic, Dynamic or Unicycle) this controller drives.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyAny> {
        self.robot_object.clone_ref(py)
    }

    /// "kinematic", "dynamic" or "unicycle".
    #[getter]
    fn model(&self) -> &'static str {
        match self.robot {
            Robot::Kinematic => "kinematic",
            Robot::Dynamic => "dynamic",
            Robot::Unicycle(_) => "unicycle",
        }
    }

    /// The control period given at construction, or None.
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.dt
    }

    /// A kinematic robot's speed limit, or None.
    #[getter]
    fn max_speed(&self) -> Option<f64> {
        self.max_speed
    }

    /// ctrl.command(state, velocity=None, *, dt=None) -> command
    ///
    /// The command for one measured state (see the class documentation): `state` a position
    /// (complex or (x, y)) for point robots, a pose (x, y, theta) or (position, theta) for a
    /// unicycle; `velocity` the dynamic robot's velocity (same forms as the position) or the
    /// unicycle's current forward speed (a float); `dt` overrides the control period.
    #[pyo3(signature = (state, velocity = None, *, dt = None))]
    fn command<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        velocity: Option<&Bound<'py, PyAny>>,
        dt: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let dt = match dt {
            Some(d) => positive("dt", d)?,
            None => self.dt.unwrap_or(0.0),
        };
        match self.robot {
            Robot::Kinematic | Robot::Dynamic => {
                let (position, form) = one_point(state, "state")?;
                let velocity = match (self.robot, velocity) {
                    (Robot::Dynamic, None) => {
                        return Err(PyTypeError::new_err(
                            "a dynamic robot's command needs its velocity: command(x, v)",
                        ));
                    }
                    (Robot::Dynamic, Some(v)) => {
                        let (v, _) = one_point(v, "velocity")?;
                        if !(v.re.is_finite() && v.im.is_finite()) {
                            return Err(EvalError::new_err(format!(
                                "velocity ({}, {}) is not finite",
                                v.re, v.im
                            )));
                        }
                        v
                    }
                    _ => C64::ZERO,
                };
                let u = match self
                    .ctrl
                    .command(RobotState::Point { position, velocity }, dt)
                {
                    Ok(Command::Velocity(u) | Command::Force(u)) => u,
                    Ok(Command::Unicycle { .. }) => unreachable!("a point robot's controller"),
                    Err(e) => return Err(controller_error(e)),
                };
                match form {
                    None => Ok(PyComplex::from_doubles(py, u.re, u.im).into_any()),
                    Some(form) => points::complex_out(py, &form, vec![u]),
                }
            }
            Robot::Unicycle(limited) => {
                if state.is_instance_of::<PyComplex>() {
                    return Err(PyTypeError::new_err(
                        "state: a unicycle's state is a pose (x, y, theta) or (position, theta), got a complex number",
                    ));
                }
                let poses = points::read_poses(state, "state")?;
                let &[(position, heading)] = poses.poses.as_slice() else {
                    return Err(PyValueError::new_err(format!(
                        "state: a Controller takes one pose, got {} (Unicycle.command evaluates arrays)",
                        poses.poses.len()
                    )));
                };
                if !heading.is_finite() {
                    return Err(EvalError::new_err(format!(
                        "state: heading {heading} is not finite"
                    )));
                }
                let speed = match velocity {
                    Some(v) => {
                        let s: f64 = v.extract().map_err(|_| {
                            PyTypeError::new_err(
                                "a unicycle's velocity is its current forward speed, a float",
                            )
                        })?;
                        if !s.is_finite() {
                            return Err(EvalError::new_err(format!("speed {s} is not finite")));
                        }
                        s
                    }
                    None if limited => {
                        return Err(PyTypeError::new_err(
                            "a unicycle with max_acceleration needs its current forward speed: command(pose, speed)",
                        ));
                    }
                    None => 0.0,
                };
                let state = RobotState::Pose {
                    pose: Pose { position, heading },
                    speed,
                };
                match self.ctrl.command(state, dt) {
                    Ok(Command::Unicycle { v, omega }) => {
                        Ok((v, omega).into_pyobject(py)?.into_any())
                    }
                    Ok(_) => unreachable!("a unicycle's controller"),
                    Err(e) => Err(controller_error(e)),
                }
            }
        }
    }

    fn __repr__(&self) -> String {
        let opt = |x: Option<f64>| x.map_or("None".to_string(), |x| x.to_string());
        format!(
            "Controller(model={}, dt={}, max_speed={})",
            self.model(),
            opt(self.dt),
            opt(self.max_speed)
        )
    }
}

/// One position: a Python complex (answered with a complex: `None`) or anything `points::read`
/// takes holding exactly one point (answered in its form).
#[inline]
fn one_point(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(C64, Option<Form>)> {
    if let Ok(c) = obj.cast::<PyComplex>() {
        return Ok((C64::new(c.real(), c.imag()), None));
    }
    let pts = points::read(obj, what)?;
    if pts.zs.len() != 1 {
        return Err(PyValueError::new_err(format!(
            "{what}: a Controller takes one state, got {} points (Kinematic.command and Dynamic.command evaluate arrays)",
            pts.zs.len()
        )));
    }
    Ok((pts.zs[0], Some(pts.form)))
}

fn controller_error(e: ControllerError) -> PyErr {
    match e {
        ControllerError::Eval(e) => EvalError::new_err(format!("state: {e}")),
        e @ ControllerError::WrongState { .. } => PyTypeError::new_err(e.to_string()),
    }
}

impl Controller {
    /// Seconds per Rust call of the controller on `state` (the benchmark's reference), over
    /// `n` calls.
    pub fn rust_seconds(&self, state: RobotState, dt: f64, n: usize) -> f64 {
        let start = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(self.ctrl.command(std::hint::black_box(state), dt).ok());
        }
        start.elapsed().as_secs_f64() / n.max(1) as f64
    }

    /// The kind of state this controller takes: true for a unicycle pose.
    pub fn takes_pose(&self) -> bool {
        matches!(self.robot, Robot::Unicycle(_))
    }

    /// The control period used when a call gives none.
    pub fn period(&self) -> f64 {
        self.dt.unwrap_or(0.0)
    }
}

impl Kinematic {
    /// Seconds per Rust call of the law at `x` (the benchmark's reference), over `n` calls.
    pub fn rust_seconds(&self, x: C64, n: usize) -> f64 {
        let nav = self.pulled.nav();
        let start = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(self.law.query(nav, std::hint::black_box(x)).ok());
        }
        start.elapsed().as_secs_f64() / n.max(1) as f64
    }
}
