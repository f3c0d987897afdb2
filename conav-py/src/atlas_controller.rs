//! `conav.AtlasController`: the library's real-time `mission::AtlasController` — one call from
//! a robot's measured state to its command and the chart in use, handing over from chart to
//! chart inside the switching balls — for one of the scene's robots on an `Atlas`.
//!
//! ```text
//! atlas.controller(robot=0, *, dt=None, start=None) -> AtlasController
//! ctrl.command(state, velocity=None, *, dt=None) -> (command, chart)
//! ```
//!
//! The library's controller borrows its stages, which borrow the atlas: all three are kept in
//! this object, declared in the order they must be dropped (controller, stages, atlas), the
//! stages boxed so they do not move with it.

use crate::controller::one_point;
use crate::errors::{ControlError, EvalError, SimulationError, raise};
use crate::points;
use conav::C64;
use conav::atlas::Atlas as LibAtlas;
use conav::control::{Command, Pose, RobotState};
use conav::mission::{
    AtlasControlError, AtlasController as LibController, AtlasStages, MissionParams,
};
use conav::scene::{RobotModel, RobotSpec};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};
use std::sync::Arc;

/// The real-time controller of one robot on an atlas: `command(state)` hands over to the next
/// chart of the route when the state is inside the current stage's switching ball (never
/// back), then answers with that chart's one-map controller — the law `atlas.simulate()`
/// follows, with the same per-stage settings.
///
/// Made by `atlas.controller(robot=0, *, dt=None, start=None)` for `scene.robots[robot]`
/// (its model, gain, speed, unicycle limits) towards the scene's goal, from `start` (default:
/// the robot's start). Then
///
/// * kinematic: `command(x)` → (velocity ẋ, chart);
/// * dynamic: `command(x, v)` → (force m ẍ, chart);
/// * unicycle: `command((x, y, theta), speed)` → ((v, omega), chart);
///
/// positions as complex numbers or (x, y), answered in the same form. A state that is not
/// finite, or a position outside the current stage's chart, raises `conav.EvalError` (the
/// message names the charts that hold the point: `replan(start)` plans again from there); a
/// state of the wrong kind `TypeError`.
#[pyclass(module = "conav", name = "AtlasController")]
pub struct AtlasController {
    // Declared first: dropped first (it borrows `stages`).
    ctrl: LibController<'static, 'static>,
    // Borrows `atlas`; boxed so that its address is fixed.
    stages: Box<AtlasStages<'static>>,
    atlas: Arc<LibAtlas>,
    model: RobotModel,
    dt: Option<f64>,
}

impl AtlasController {
    /// The controller of `robot` on `atlas` (GIL released by the caller).
    pub fn build(
        atlas: Arc<LibAtlas>,
        robot: &RobotSpec,
        navigation: &conav::scene::NavigationSpec,
        dt: Option<f64>,
    ) -> Result<AtlasController, AtlasControlError> {
        // SAFETY: `atlas` is kept in the same object as everything that borrows it, and dropped
        // after them (field order); an `Arc`'s pointee does not move.
        let atlas_ref: &'static LibAtlas = unsafe { &*Arc::as_ptr(&atlas) };
        let stages = Box::new(AtlasStages::new(
            atlas_ref,
            robot,
            navigation,
            &MissionParams::default(),
        )?);
        Self::bind(atlas, stages, robot.model, dt)
    }

    fn bind(
        atlas: Arc<LibAtlas>,
        stages: Box<AtlasStages<'static>>,
        model: RobotModel,
        dt: Option<f64>,
    ) -> Result<AtlasController, AtlasControlError> {
        // SAFETY: `ctrl` is dropped before `stages` (field order), and the box's contents do
        // not move when the box does.
        let stages_ref: &'static AtlasStages<'static> = unsafe { &*(&*stages as *const _) };
        let ctrl = stages_ref.controller()?;
        Ok(AtlasController {
            ctrl,
            stages,
            atlas,
            model,
            dt,
        })
    }
}

/// A setup error as the Python exception its kind calls for.
pub fn setup_error(e: &AtlasControlError) -> PyErr {
    match e {
        AtlasControlError::Law { .. } => raise::<ControlError>(e),
        _ => raise::<SimulationError>(e),
    }
}

fn command_error(e: AtlasControlError) -> PyErr {
    match e {
        AtlasControlError::Command { .. } => PyTypeError::new_err(e.to_string()),
        e => raise::<EvalError>(&e),
    }
}

#[pymethods]
impl AtlasController {
    /// "kinematic", "dynamic" or "unicycle".
    #[getter]
    fn model(&self) -> &'static str {
        self.model.name()
    }

    /// The current stage (index into the route's charts).
    #[getter]
    fn stage(&self) -> usize {
        self.ctrl.stage()
    }

    /// The chart of the current stage.
    #[getter]
    fn chart(&self) -> usize {
        self.ctrl.chart()
    }

    /// The control period given at construction, or None.
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.dt
    }

    /// The route, as `Atlas.route` gives it: charts, local_goals, balls, length.
    #[getter]
    fn route<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::atlas::route_dict(py, self.stages.route())
    }

    /// ctrl.command(state, velocity=None, *, dt=None) -> (command, chart)
    ///
    /// The command for one measured state and the chart that gave it (see the class
    /// documentation); `dt` overrides the control period (used by a unicycle's acceleration
    /// limit).
    #[pyo3(signature = (state, velocity = None, *, dt = None))]
    fn command<'py>(
        &mut self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        velocity: Option<&Bound<'py, PyAny>>,
        dt: Option<f64>,
    ) -> PyResult<(Bound<'py, PyAny>, usize)> {
        let dt = match dt {
            Some(d) if d > 0.0 && d.is_finite() => d,
            Some(d) => {
                return Err(raise::<ControlError>(&conav::control::ControlError {
                    name: "dt",
                    value: d,
                    requirement: "positive and finite",
                }));
            }
            None => self.dt.unwrap_or(0.0),
        };
        match self.model {
            RobotModel::Kinematic | RobotModel::Dynamic => {
                let (position, form) = one_point(state, "state")?;
                let velocity = match (self.model, velocity) {
                    (RobotModel::Dynamic, None) => {
                        return Err(PyTypeError::new_err(
                            "a dynamic robot's command needs its velocity: command(x, v)",
                        ));
                    }
                    (RobotModel::Dynamic, Some(v)) => one_point(v, "velocity")?.0,
                    _ => C64::ZERO,
                };
                let c = self
                    .ctrl
                    .command(RobotState::Point { position, velocity }, dt)
                    .map_err(command_error)?;
                let (Command::Velocity(u) | Command::Force(u)) = c.command else {
                    unreachable!("a point robot's controller")
                };
                let out = match form {
                    None => PyComplex::from_doubles(py, u.re, u.im).into_any(),
                    Some(form) => points::complex_out(py, &form, vec![u])?,
                };
                Ok((out, c.chart))
            }
            RobotModel::Unicycle => {
                let (position, heading) =
                    crate::controller::one_pose(state, "an AtlasController", "")?;
                let speed = match velocity {
                    Some(v) => v.extract::<f64>().map_err(|_| {
                        PyTypeError::new_err(
                            "a unicycle's velocity is its current forward speed, a float",
                        )
                    })?,
                    None => 0.0,
                };
                let state = RobotState::Pose {
                    pose: Pose { position, heading },
                    speed,
                };
                let c = self.ctrl.command(state, dt).map_err(command_error)?;
                let Command::Unicycle { v, omega } = c.command else {
                    unreachable!("a unicycle's controller")
                };
                Ok(((v, omega).into_pyobject(py)?.into_any(), c.chart))
            }
        }
    }

    /// ctrl.replan(start) -> AtlasController
    ///
    /// A new controller for the same robot and goal from `start` (complex), at its first
    /// stage; the navigation functions of stages shared with this route are reused.
    fn replan(&self, py: Python<'_>, start: C64) -> PyResult<AtlasController> {
        let (atlas, model, dt) = (self.atlas.clone(), self.model, self.dt);
        let stages = &self.stages;
        py.detach(|| {
            let again = Box::new(stages.replan(start)?);
            AtlasController::bind(atlas, again, model, dt)
        })
        .map_err(|e| setup_error(&e))
    }

    fn __repr__(&self) -> String {
        format!(
            "AtlasController(model={}, route={:?}, stage={})",
            self.model.name(),
            self.stages.route().charts(),
            self.ctrl.stage()
        )
    }
}
