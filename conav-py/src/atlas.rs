//! `conav.Atlas`: a building's free space covered by overlapping conformal charts (rooms behind
//! doors, long corridors), as `conav map` builds it for a grid scene: build (GIL released),
//! save/load, the charts' report, T and T′ with the chart of every point, routes, the
//! scene's robots run through it, and a robot's real-time controller
//! ([`crate::atlas_controller`]).

use crate::atlas_controller::{AtlasController, setup_error};
use crate::atlas_simulate::AtlasSimulation;
use crate::control::positive;
use crate::errors::{EvalError, MapError, SimulationError, raise};
use crate::points::{self, Points};
use crate::report;
use crate::scene::Scene;
use conav::C64;
use conav::atlas::Atlas as LibAtlas;
use conav::atlas::Route;
use conav::mission::atlas::{atlas_source, build_atlas, plan_atlas};
use conav::transform::Transformation;
use numpy::PyArray1;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// Overlapping conformal charts covering a scene's free space, each with its own map onto
/// its own sphere world.
///
/// `Atlas.build(scene)` builds the atlas `conav map` would (a grid scene with
/// `atlas = "auto"`, the default, whose free space has narrow places; a scene of curves with
/// `atlas = "auto"` set); `atlas.eval(z)` gives the chart holding each point deepest and that
/// chart's T, T′; `atlas.route(start, goal)` the charts a robot passes; `atlas.simulate()`
/// runs the scene's robots through the charts. Immutable and safe to share between threads.
#[pyclass(frozen, module = "conav", name = "Atlas")]
pub struct Atlas {
    pub inner: Arc<LibAtlas>,
    pub scene: Py<Scene>,
}

fn no_plan() -> PyErr {
    PyValueError::new_err(
        "one chart serves this scene's free space (or workspace.atlas = \"off\"): use Map.build",
    )
}

#[pymethods]
impl Atlas {
    /// Atlas.build(scene) -> Atlas
    ///
    /// Decomposes the scene's free space at its narrow places and builds every chart's map
    /// (GIL released). Raises `ValueError` if one chart serves the scene (use `Map.build`),
    /// `conav.MapError` if no chart can be built.
    #[staticmethod]
    fn build(py: Python<'_>, scene: Py<Scene>) -> PyResult<Atlas> {
        let lib = scene.get().inner.clone();
        let plan = plan_atlas(&lib).ok_or_else(no_plan)?;
        let atlas = py
            .detach(|| build_atlas(&plan))
            .map_err(|e| raise::<MapError>(&e))?;
        Ok(Atlas {
            inner: Arc::new(atlas),
            scene,
        })
    }

    /// Atlas.load(path, scene) -> Atlas
    ///
    /// Loads an atlas saved by `atlas.save` or `conav map --save`, checked against the scene's
    /// grid and robot radius (`conav.MapError` otherwise).
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf, scene: Py<Scene>) -> PyResult<Atlas> {
        let lib = scene.get().inner.clone();
        let source = atlas_source(&lib).ok_or_else(no_plan)?;
        let atlas = py
            .detach(|| source.load(&path))
            .map_err(|e| raise::<MapError>(&e))?;
        Ok(Atlas {
            inner: Arc::new(atlas),
            scene,
        })
    }

    /// atlas.save(path) -> None: every chart's region and map in one versioned file.
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let atlas = self.inner.clone();
        py.detach(|| atlas.save(&path))
            .map_err(|e| raise::<MapError>(&e))
    }

    /// The report as a dict with the fields of `conav map --json` on an atlas: per chart its
    /// piece, centre, sweeps, best_change, nodes, aspect, crowding and map report; not_built;
    /// doors.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        report::to_python(py, &conav::report::atlas_json(&self.inner))
    }

    /// The number of charts.
    fn __len__(&self) -> usize {
        self.inner.charts.len()
    }

    /// atlas.eval(z) -> (chart, w, dw)
    ///
    /// For every point of `z` (complex of any shape, or real (..., 2)): the chart holding it
    /// deepest (int array, -1 outside every chart) and that chart's T(z), T′(z) in the forms of
    /// `Map.eval` (NaN outside every chart).
    fn eval<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let pts: Points = points::read(z, "z")?;
        let atlas = self.inner.clone();
        let zs = &pts.zs;
        let (charts, w, dw) = py
            .detach(|| {
                let nan = C64::new(f64::NAN, f64::NAN);
                let mut out = (Vec::new(), Vec::new(), Vec::new());
                for &z in zs.iter() {
                    let best = atlas.deepest_chart(z);
                    match best.map(|(i, _)| (i, atlas.charts[i].map.eval(z))) {
                        Some((i, Ok(v))) => {
                            out.0.push(i as i64);
                            out.1.push(v.w);
                            out.2.push(v.dw);
                        }
                        Some((i, Err(e))) => return Err((i, e)),
                        None => {
                            out.0.push(-1);
                            out.1.push(nan);
                            out.2.push(nan);
                        }
                    }
                }
                Ok(out)
            })
            .map_err(|(i, e)| EvalError::new_err(format!("chart {i}: {e}")))?;
        Ok((
            points::int_out(py, &pts.form, charts)?,
            points::complex_out(py, &pts.form, w)?,
            points::complex_out(py, &pts.form, dw)?,
        ))
    }

    /// atlas.route(start, goal) -> dict
    ///
    /// The route a robot from `start` to `goal` (complex) follows: `charts`, `local_goals`
    /// (complex, the last the goal), `balls` (switching-ball radii), `length`. Raises
    /// `conav.SimulationError` naming the point or the narrowest door if there is none.
    fn route<'py>(&self, py: Python<'py>, start: C64, goal: C64) -> PyResult<Bound<'py, PyDict>> {
        let route = self
            .inner
            .route(start, goal)
            .map_err(|e| raise::<SimulationError>(&e))?;
        route_dict(py, &route)
    }

    /// atlas.simulate() -> AtlasSimulation
    ///
    /// Runs the scene's robots through the atlas (GIL released): an `AtlasSimulation` (the
    /// runs, goal, atlas, summary — the summary.json of `conav simulate` on this scene) of one
    /// `AtlasRun` per robot: a `Run` (t, x, v, theta/speed/omega, phi, lyapunov, summary, xy,
    /// as `conav.simulate` gives) with `chart` (per sample), `route` (as `Atlas.route`),
    /// `switch_times` and `closest_to_blocked`. (It used to return a list of dicts: their
    /// reached_goal, stop and time are now `run.summary`'s, their route `run.route["charts"]`.)
    fn simulate(slf: &Bound<'_, Self>) -> PyResult<AtlasSimulation> {
        crate::atlas_simulate::simulate(slf)
    }

    /// atlas.controller(robot=0, *, dt=None, start=None) -> AtlasController
    ///
    /// The real-time controller of `scene.robots[robot]` towards the scene's goal through the
    /// charts, from `start` (complex; default the robot's start): its route and every stage's
    /// navigation function are built now (GIL released). `dt` is the control period (a
    /// unicycle's acceleration limit needs it). Raises `IndexError` for a robot the scene does
    /// not have, `conav.SimulationError` if there is no route, `conav.ControlError` for
    /// invalid robot settings.
    #[pyo3(signature = (robot = 0, *, dt = None, start = None))]
    fn controller(
        &self,
        py: Python<'_>,
        robot: usize,
        dt: Option<f64>,
        start: Option<C64>,
    ) -> PyResult<AtlasController> {
        let scene = self.scene.get().inner.clone();
        let navigation = scene.navigation.ok_or_else(|| {
            PyValueError::new_err("the scene has no [navigation] table, so no goal")
        })?;
        let mut spec = *scene.robots.get(robot).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "robot {robot}: the scene has {} robots",
                scene.robots.len()
            ))
        })?;
        if let Some(start) = start {
            spec.start = start;
        }
        let dt = dt.map(|d| positive("dt", d)).transpose()?;
        if dt.is_none() && spec.unicycle.is_some_and(|u| u.max_acceleration.is_some()) {
            return Err(PyValueError::new_err(
                "a unicycle with max_acceleration needs dt, the control period (its acceleration limit is applied over one period)",
            ));
        }
        let atlas = self.inner.clone();
        py.detach(|| AtlasController::build(atlas, &spec, &navigation, dt))
            .map_err(|e| setup_error(&e))
    }

    /// The scene this atlas belongs to.
    #[getter]
    fn scene(&self, py: Python<'_>) -> Py<Scene> {
        self.scene.clone_ref(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Atlas({} charts over {} pieces, {} doors)",
            self.inner.charts.len(),
            self.inner.decomposition.pieces.len(),
            self.inner.decomposition.doors.len()
        )
    }
}

/// A route as Python sees it: `charts`, `local_goals`, `balls` and `length`.
pub(crate) fn route_dict<'py>(py: Python<'py>, route: &Route) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("charts", route.charts())?;
    d.set_item(
        "local_goals",
        PyArray1::from_vec(py, route.stages.iter().map(|s| s.goal).collect()),
    )?;
    d.set_item(
        "balls",
        PyArray1::from_vec(py, route.stages.iter().map(|s| s.ball).collect()),
    )?;
    d.set_item("length", route.length)?;
    Ok(d)
}
