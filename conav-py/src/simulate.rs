//! `conav.simulate(scene)`: the scene's robots driven to its goal on one map (the library's
//! `Mission`), as per-run numpy arrays (θ, v, ω too for unicycles) and the summary of
//! `conav simulate`.

use crate::errors::{SimulationError, raise};
use crate::map::Map;
use crate::report;
use crate::scene::Scene;
use conav::C64;
use conav::mission::{Mission, MissionParams, RobotRun};
use conav::navigation::CriticalPointParams;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyIterator, PyList};
use serde_json::json;

/// One robot's run: the samples at the start and every accepted step as arrays, and its
/// summary dict (the fields of a run in `conav simulate --json`). A unicycle's run also has
/// `theta`, `speed` and `omega` (the CSV's theta, v, omega columns); `v` is the velocity
/// vector ẋ for every model. A run through an atlas is an `AtlasRun`, this class with the
/// chart of every sample and the route ([`crate::atlas_simulate`]).
#[pyclass(frozen, subclass, module = "conav", name = "Run")]
pub struct Run {
    /// Index of the robot in the scene.
    #[pyo3(get)]
    pub(crate) index: usize,
    /// "kinematic", "dynamic" or "unicycle".
    #[pyo3(get)]
    pub(crate) model: &'static str,
    /// Times, shape (N,).
    #[pyo3(get)]
    pub(crate) t: Py<PyAny>,
    /// Positions (complex), shape (N,).
    #[pyo3(get)]
    x: Py<PyAny>,
    /// Velocities ẋ (complex), shape (N,) (for a unicycle v e^{iθ}).
    #[pyo3(get)]
    v: Py<PyAny>,
    /// A unicycle's heading θ (radians, integrated: not wrapped), shape (N,); None for point
    /// robots.
    #[pyo3(get)]
    theta: Option<Py<PyAny>>,
    /// A unicycle's forward speed v, shape (N,); None for point robots.
    #[pyo3(get)]
    speed: Option<Py<PyAny>>,
    /// A unicycle's turn rate ω, shape (N,); None for point robots.
    #[pyo3(get)]
    omega: Option<Py<PyAny>>,
    /// φ̃ at the positions, shape (N,).
    #[pyo3(get)]
    phi: Py<PyAny>,
    /// The Lyapunov function (φ̃, or K φ̃ + ½ m |ẋ|² for dynamic robots), shape (N,).
    #[pyo3(get)]
    lyapunov: Py<PyAny>,
    /// The run's summary: reached_goal, stop, final_distance, min_clearance, clearance per
    /// boundary, time, steps, evaluations, lyapunov check, unicycle (limits against the
    /// recorded v, ω and the final heading; None for point robots), verified.
    #[pyo3(get)]
    pub(crate) summary: Py<PyAny>,
}

#[pymethods]
impl Run {
    /// Positions as a real (N, 2) array.
    #[getter]
    fn xy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let x = self.x.bind(py);
        let np = py.import("numpy")?;
        np.getattr("stack")?
            .call1(((x.getattr("real")?, x.getattr("imag")?), -1))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary.bind(py);
        Ok(format!(
            "Run(index={}, model={}, samples={}, stop={}, verified={})",
            self.index,
            self.model,
            self.t.bind(py).len()?,
            s.get_item("stop")?,
            s.get_item("verified")?
        ))
    }
}

/// The outcome of `simulate`: the runs in scene order, the goal, k, the critical-point check
/// of the exponent and the whole summary (the dict `conav simulate --json` prints). A sequence
/// of its runs: `len`, indexing and iteration as on `runs`.
#[pyclass(frozen, module = "conav", name = "Simulation")]
pub struct Simulation {
    /// The runs, one per scene robot.
    #[pyo3(get)]
    runs: Vec<Py<Run>>,
    /// The goal (complex).
    #[pyo3(get)]
    goal: C64,
    /// The exponent k of the Koditschek–Rimon function (None for the harmonic one).
    #[pyo3(get)]
    k: Option<u32>,
    /// The map the robots ran on.
    #[pyo3(get)]
    map: Py<Map>,
    /// goal, k, navigation (the function; for the harmonic one its harmonic measures and the
    /// Green's function's residual), critical_points, map (report), simulation_seconds, runs.
    #[pyo3(get)]
    summary: Py<PyAny>,
}

#[pymethods]
impl Simulation {
    /// True if every run reached the goal, kept a positive clearance and V never rose.
    #[getter]
    fn verified(&self, py: Python<'_>) -> PyResult<bool> {
        all_verified(py, self.runs.iter().map(|r| r.get()))
    }

    fn __len__(&self) -> usize {
        self.runs.len()
    }

    /// `sim[i]` is `sim.runs[i]` (negative indices and slices as on a list).
    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        index: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, &self.runs)?.as_any().get_item(index)
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyIterator>> {
        PyList::new(py, &self.runs)?.as_any().try_iter()
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation(runs={}, goal=({}, {}), k={})",
            self.runs.len(),
            self.goal.re,
            self.goal.im,
            self.k.map_or("None".to_string(), |k| k.to_string())
        )
    }
}

/// simulate(scene, map=None, *, goal=None, rtol=1e-6, atol=1e-9, max_steps=1000000) -> Simulation
///
/// Runs every robot of `scene` to its goal (or `goal`) on `map` (built if None; the GIL is
/// released while building and running), in parallel across robots. Raises
/// `conav.SimulationError` for a scene without [navigation], invalid settings, or a run that
/// lost its guarantee (the message names the robot).
#[pyfunction]
#[pyo3(signature = (scene, map = None, *, goal = None, rtol = None, atol = None, max_steps = None))]
pub fn simulate(
    py: Python<'_>,
    scene: Py<Scene>,
    map: Option<Py<Map>>,
    goal: Option<C64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_steps: Option<usize>,
) -> PyResult<Simulation> {
    let map = match map {
        Some(m) => m,
        None => Py::new(py, Map::build(py, scene.clone_ref(py), None, None, None)?)?,
    };
    let lib_scene = scene.get().inner.clone();
    let lib_map = map.get().inner.clone();
    let mut params = MissionParams::default();
    if let Some(r) = rtol {
        params.rtol = r;
    }
    if let Some(a) = atol {
        params.atol = a;
    }
    if let Some(s) = max_steps {
        params.max_steps = s;
    }
    let outcome = py.detach(|| -> Result<_, conav::mission::MissionError> {
        let nav = lib_scene
            .navigation
            .ok_or(conav::mission::MissionError::NoNavigation)?;
        let start = std::time::Instant::now();
        let mut mission = Mission::with_params(
            &lib_map,
            &nav,
            &lib_scene.robots,
            &lib_scene.simulation,
            params,
        )?;
        if let Some(g) = goal {
            mission.set_goal(g)?;
        }
        let critical = mission.check_critical_points(&CriticalPointParams::default());
        let runs = mission.run()?;
        let goal = mission.goal();
        let f = mission.navigation().sphere_function();
        let k = f.exponent();
        let navigation = match f.harmonic() {
            Some(h) => json!({
                "function": f.kind().name(),
                "harmonic_measures": h.harmonic_measures(),
                "green_residual": h.residual(),
                "green_terms": h.terms(),
            }),
            None => json!({ "function": f.kind().name(), "k": k }),
        };
        Ok((
            runs,
            critical,
            goal,
            k,
            navigation,
            start.elapsed().as_secs_f64(),
        ))
    });
    let (runs, critical, goal, k, navigation, seconds) =
        outcome.map_err(|e| raise::<SimulationError>(&e))?;
    let summaries: Vec<serde_json::Value> = runs.iter().map(|r| run_json(&lib_scene, r)).collect();
    let summary = json!({
        "goal": [goal.re, goal.im],
        "k": k,
        "navigation": navigation,
        "critical_points": {
            "exponent": critical.exponent,
            "ok": critical.ok,
            "minima": critical.minima.len(),
            "saddles": critical.saddles.len(),
            "maxima": critical.maxima.len(),
            "degenerate": critical.degenerate.len(),
        },
        "map": report::map_json(&lib_map, &lib_scene),
        "simulation_seconds": seconds,
        "runs": summaries,
    });
    let py_runs = runs
        .iter()
        .zip(&summaries)
        .map(|(r, s)| Py::new(py, to_run(py, r, s)?))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Simulation {
        runs: py_runs,
        goal,
        k,
        map,
        summary: report::to_python(py, &summary)?.unbind(),
    })
}

/// True if every run's summary says `verified`.
pub(crate) fn all_verified<'a>(
    py: Python<'_>,
    runs: impl IntoIterator<Item = &'a Run>,
) -> PyResult<bool> {
    for r in runs {
        if !r.summary.bind(py).get_item("verified")?.extract::<bool>()? {
            return Ok(false);
        }
    }
    Ok(true)
}

/// A run's arrays and `summary` (with `verified` added).
pub(crate) fn to_run(py: Python<'_>, r: &RobotRun, summary: &serde_json::Value) -> PyResult<Run> {
    let s = &r.record.samples;
    let summary = report::to_python(py, summary)?;
    summary
        .cast::<PyDict>()?
        .set_item("verified", r.summary.verified())?;
    let arr = |v: Vec<f64>| PyArray1::from_vec(py, v).into_any().unbind();
    let carr = |v: Vec<C64>| PyArray1::from_vec(py, v).into_any().unbind();
    let p = &r.record.poses;
    let pose = |f: fn(&conav::sim::PoseSample) -> f64| {
        (!p.is_empty()).then(|| arr(p.iter().map(f).collect()))
    };
    Ok(Run {
        index: r.index,
        model: r.robot.model.name(),
        t: arr(s.iter().map(|s| s.t).collect()),
        x: carr(s.iter().map(|s| s.x).collect()),
        v: carr(s.iter().map(|s| s.v).collect()),
        theta: pose(|p| p.theta),
        speed: pose(|p| p.v),
        omega: pose(|p| p.omega),
        phi: arr(s.iter().map(|s| s.phi).collect()),
        lyapunov: arr(s.iter().map(|s| s.lyapunov).collect()),
        summary: summary.unbind(),
    })
}

/// A run's summary with the field names of `conav simulate --json`.
fn run_json(scene: &conav::scene::Scene, r: &RobotRun) -> serde_json::Value {
    let s = &r.summary;
    json!({
        "robot": r.index,
        "model": r.robot.model.name(),
        "start": [s.start.re, s.start.im],
        "reached_goal": s.reached_goal,
        "stop": format!("{:?}", s.stop),
        "final_distance": s.final_distance,
        "final_speed": s.final_speed,
        "min_clearance": s.min_clearance,
        "clearance": s.clearance.iter().map(|c| json!({
            "boundary": scene.boundary_name(c.boundary).to_string(),
            "distance": c.distance,
        })).collect::<Vec<_>>(),
        "time": s.time,
        "steps": s.accepted_steps,
        "rejected_steps": s.rejected_steps,
        "unsafe_steps": s.unsafe_steps,
        "evaluations": s.evaluations,
        "lyapunov": {
            "samples": s.lyapunov.samples,
            "initial": s.lyapunov.initial,
            "final": s.lyapunov.last,
            "max_increase": s.lyapunov.max_increase,
            "non_increasing": s.lyapunov.non_increasing,
        },
        "unicycle": conav::report::unicycle_json(r),
    })
}
