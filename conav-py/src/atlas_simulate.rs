//! `atlas.simulate()`: the scene's robots run through an atlas (the library's `AtlasMission`),
//! as `AtlasRun`s — a `Run` (the same arrays and names as `conav.simulate`'s) with the chart
//! of every sample, the route and the hand-over times — in an `AtlasSimulation` whose summary
//! is the summary.json `conav simulate` writes for an atlas scene.

use crate::atlas::{Atlas, route_dict};
use crate::errors::{SimulationError, raise};
use crate::report;
use crate::simulate::{Run, all_verified, to_run};
use conav::C64;
use conav::mission::{AtlasMission, ChartedRun, MissionError};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyIterator, PyList};
use serde_json::{Value, json};

/// One robot's run through an atlas: a `Run` (t, x, v, theta/speed/omega, phi — the
/// navigation function of the chart in use —, lyapunov — each stage's own —, summary, xy) and
/// the atlas's own fields. Its summary has the fields of a run in the summary.json of
/// `conav simulate` on an atlas scene (robot, verdict, route, switches, stages, …) and
/// `verified`.
#[pyclass(frozen, extends = Run, module = "conav", name = "AtlasRun")]
pub struct AtlasRun {
    /// The chart (index into the atlas's charts) of every sample, int64 shape (N,).
    #[pyo3(get)]
    chart: Py<PyAny>,
    /// The route planned from the robot's start: `charts`, `local_goals`, `balls`, `length`,
    /// as `Atlas.route` gives it.
    #[pyo3(get)]
    route: Py<PyDict>,
    /// The times of the hand-overs, shape (len(route["charts"]) − 1,) for a run that arrived:
    /// each is the time of the last sample on the chart handed over from.
    #[pyo3(get)]
    switch_times: Py<PyAny>,
    /// The path's smallest distance (densified to a quarter cell) to an occupied, unknown or
    /// outside cell of the map.
    #[pyo3(get)]
    closest_to_blocked: f64,
    /// `route["charts"]`, for the repr.
    route_charts: Vec<usize>,
}

#[pymethods]
impl AtlasRun {
    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let py = slf.py();
        let run = slf.as_super().get();
        let this = slf.get();
        let s = run.summary.bind(py);
        let times: Vec<f64> = this.switch_times.bind(py).extract()?;
        let times: Vec<String> = times.iter().map(|t| format!("{t:.4}")).collect();
        Ok(format!(
            "AtlasRun(index={}, model={}, samples={}, route={:?}, switch_times=[{}], stop={}, verified={})",
            run.index,
            run.model,
            run.t.bind(py).len()?,
            this.route_charts,
            times.join(", "),
            s.get_item("stop")?,
            s.get_item("verified")?
        ))
    }
}

/// The outcome of `atlas.simulate()`: the runs in scene order, the goal, the atlas and the
/// whole summary (goal, navigation, atlas, simulation_seconds, runs: the summary.json of
/// `conav simulate` on an atlas scene). A sequence of its runs, as `Simulation` is.
#[pyclass(frozen, module = "conav", name = "AtlasSimulation")]
pub struct AtlasSimulation {
    /// The runs, one per scene robot.
    #[pyo3(get)]
    runs: Vec<Py<AtlasRun>>,
    /// The goal (complex).
    #[pyo3(get)]
    goal: C64,
    /// The atlas the robots ran through.
    #[pyo3(get)]
    atlas: Py<Atlas>,
    /// goal, navigation (the function), atlas (the charts' report), simulation_seconds, runs
    /// (each run's summary, without `verified`): the summary.json of `conav simulate`.
    #[pyo3(get)]
    summary: Py<PyAny>,
}

#[pymethods]
impl AtlasSimulation {
    /// True if every run reached the goal, kept a positive clearance and V never rose on any
    /// stage.
    #[getter]
    fn verified(&self, py: Python<'_>) -> PyResult<bool> {
        all_verified(py, self.runs.iter().map(|r| r.bind(py).as_super().get()))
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

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "AtlasSimulation(runs={}, goal=({}, {}), charts={}, verified={})",
            self.runs.len(),
            self.goal.re,
            self.goal.im,
            self.atlas.get().inner.charts.len(),
            if self.verified(py)? { "True" } else { "False" }
        ))
    }
}

/// Runs the scene of `atlas` through it (GIL released) and returns the typed outcome.
pub fn simulate(atlas: &Bound<'_, Atlas>) -> PyResult<AtlasSimulation> {
    let py = atlas.py();
    let lib = atlas.get().inner.clone();
    let scene = atlas.get().scene.get().inner.clone();
    let outcome = py.detach(|| -> Result<_, MissionError> {
        let mission = AtlasMission::from_scene(&lib, &scene)?;
        let started = std::time::Instant::now();
        let runs = mission.run()?;
        let seconds = started.elapsed().as_secs_f64();
        let summaries: Vec<Value> = runs
            .iter()
            .map(|r| conav::report::atlas_run_json(&mission, r))
            .collect();
        let function = scene
            .navigation
            .map(|n| n.function.name())
            .unwrap_or("koditschek-rimon");
        let goal = mission.goal();
        let summary = json!({
            "goal": conav::report::point_json(goal),
            "navigation": { "function": function },
            "atlas": conav::report::atlas_json(&lib),
            "simulation_seconds": seconds,
            "runs": summaries,
        });
        Ok((runs, summaries, summary, goal))
    });
    let (runs, summaries, summary, goal) = outcome.map_err(|e| raise::<SimulationError>(&e))?;
    let py_runs = runs
        .iter()
        .zip(&summaries)
        .map(|(r, s)| {
            let base = to_run(py, &r.run, s)?;
            let init = PyClassInitializer::from(base).add_subclass(atlas_run(py, r)?);
            Py::new(py, init)
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(AtlasSimulation {
        runs: py_runs,
        goal,
        atlas: atlas.clone().unbind(),
        summary: report::to_python(py, &summary)?.unbind(),
    })
}

fn atlas_run(py: Python<'_>, r: &ChartedRun) -> PyResult<AtlasRun> {
    Ok(AtlasRun {
        chart: PyArray1::from_vec(py, r.charts.iter().map(|&c| c as i64).collect())
            .into_any()
            .unbind(),
        route: route_dict(py, &r.route)?.unbind(),
        switch_times: PyArray1::from_vec(py, r.handovers.iter().map(|h| h.t).collect())
            .into_any()
            .unbind(),
        closest_to_blocked: r.closest_to_blocked,
        route_charts: r.route.charts(),
    })
}
