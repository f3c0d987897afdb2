//! `conav.Controller`: the library's real-time `control::Controller` — one call from a robot's
//! measured state to its command, limits applied — for a `Kinematic`, `Dynamic` or `Unicycle`.
//!
//! ```text
//! Controller(robot, dt=…).command(state, velocity)   position/pose (+ velocity/speed) → command
//! ```
//!
//! The single state is read without numpy for the common forms (a Python complex, a tuple)
//! and answered without releasing the GIL. The library's controller borrows its navigation
//! function; it is kept next to the `Arc<Pulled>` it borrows from (see
//! [`Pulled::nav_static`]), declared first so that it is dropped before the `Arc`.

use crate::control::{Dynamic, Kinematic, positive};
use crate::errors::EvalError;
use crate::navigation::Pulled;
use crate::points::{self, Form};
use crate::unicycle::Unicycle;
use conav::C64;
use conav::conformal::ConformalMap;
use conav::control::{
    Command, Controller as LibController, ControllerError, Pose, RobotModel, RobotState,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyComplex;
use std::sync::Arc;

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
                let (position, heading) = one_pose(
                    state,
                    "a Controller",
                    " (Unicycle.command evaluates arrays)",
                )?;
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
pub(crate) fn one_point(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(C64, Option<Form>)> {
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

/// The one pose a real-time controller (`who`) takes: (x, y, theta) or (position, theta);
/// `hint` follows the count in the error for several poses.
pub(crate) fn one_pose(state: &Bound<'_, PyAny>, who: &str, hint: &str) -> PyResult<(C64, f64)> {
    if state.is_instance_of::<PyComplex>() {
        return Err(PyTypeError::new_err(
            "state: a unicycle's state is a pose (x, y, theta) or (position, theta), got a complex number",
        ));
    }
    let poses = points::read_poses(state, "state")?;
    let &[pose] = poses.poses.as_slice() else {
        return Err(PyValueError::new_err(format!(
            "state: {who} takes one pose, got {}{hint}",
            poses.poses.len()
        )));
    };
    Ok(pose)
}
