//! `conav.Map`: the conformal map T of a scene's workspace onto its sphere world — built
//! (GIL released) or loaded, saved, and evaluated on arrays of points in parallel in Rust.

use crate::errors::{EvalError, InverseError, MapError, raise};
use crate::points::{self, NAN, OnError, Points};
use crate::report;
use crate::scene::Scene;
use conav::C64;
use conav::conformal::{ConformalMap, KoebeParams, NodeCount};
use conav::transform::{BoundaryRole, Location, Transformation};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// Location codes of `Map.locate`.
pub const INSIDE: i64 = 0;
pub const ON_BOUNDARY: i64 = 1;
pub const OUTSIDE: i64 = 2;

/// The conformal map T: workspace → sphere world (the unit disk minus M disks), with
/// T(z_c) = 0 and T′(z_c) > 0.
///
/// Build it with `Map.build(scene)` (the expensive solve; the GIL is released) or
/// `Map.load(path, scene)`; then `map(z)` / `map.eval(z)` gives (T(z), T′(z)),
/// `map.inverse(w)` gives (T⁻¹(w), (T⁻¹)′(w)), `map.locate(z)` says where points lie.
/// Points are complex arrays of any shape or real arrays of shape (..., 2); answers come
/// back in the same form. A Map is immutable and safe to share between threads.
#[pyclass(frozen, module = "conav", name = "Map")]
pub struct Map {
    pub inner: Arc<ConformalMap>,
    /// The scene the map was built or loaded for (the report names its boundaries).
    pub scene: Py<Scene>,
}

#[pymethods]
impl Map {
    /// Map.build(scene, *, nodes=None, tolerance=None, max_sweeps=None) -> Map
    ///
    /// Builds the map of `scene`'s workspace (Koebe iteration of Neumann-kernel solves),
    /// normalised at the scene's centre. `nodes` (a power of two) overrides the scene's node
    /// count and disables refinement, `tolerance` the stopping tolerance (default 1e-13),
    /// `max_sweeps` the sweep limit. The GIL is released while building. Raises
    /// `conav.MapError` if the iteration does not converge or the evaluator fails its check.
    #[staticmethod]
    #[pyo3(signature = (scene, *, nodes = None, tolerance = None, max_sweeps = None))]
    pub fn build(
        py: Python<'_>,
        scene: Py<Scene>,
        nodes: Option<usize>,
        tolerance: Option<f64>,
        max_sweeps: Option<usize>,
    ) -> PyResult<Map> {
        let lib = scene.get().inner.clone();
        let mut params = KoebeParams::default();
        if let Some(t) = tolerance.or(lib.tolerance) {
            if !(t > 0.0 && t < 1.0) {
                return Err(PyValueError::new_err(format!(
                    "tolerance must lie in (0, 1), got {t}"
                )));
            }
            params.tolerance = t;
        }
        if let Some(n) = nodes.or(lib.nodes) {
            params.nodes = NodeCount::Fixed(n);
        }
        if let Some(s) = max_sweeps {
            params.max_sweeps = s;
        }
        let map = py
            .detach(|| ConformalMap::compute(&lib.region, lib.center, &params, &mut |_| {}))
            .map_err(|e| raise::<MapError>(&e))?;
        Ok(Map {
            inner: Arc::new(map),
            scene,
        })
    }

    /// Map.load(path, scene) -> Map
    ///
    /// Loads a map saved by `map.save` or `conav map --save`, checked against `scene`'s
    /// geometry (a map of another workspace raises `conav.MapError`). A loaded map evaluates
    /// exactly as the saved one did.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf, scene: Py<Scene>) -> PyResult<Map> {
        let lib = scene.get().inner.clone();
        let map = py
            .detach(|| ConformalMap::load(&path, &lib.region))
            .map_err(|e| raise::<MapError>(&e))?;
        Ok(Map {
            inner: Arc::new(map),
            scene,
        })
    }

    /// map.save(path) -> None
    ///
    /// Writes the map (versioned JSON with the geometry's fingerprint), atomically.
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let map = self.inner.clone();
        py.detach(|| map.save(&path))
            .map_err(|e| raise::<MapError>(&e))
    }

    /// The build report as a dict with the fields of `conav map --json` (converged,
    /// termination, sweeps, change, history, nodes, center, circularity, circles, …,
    /// compact, occupancy), without the timing fields (see `map.timing()`).
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        report::to_python(py, &report::map_json(&self.inner, &self.scene.get().inner))
    }

    /// map.timing() -> dict
    ///
    /// Median times on this machine (ns): eval_ns, checked_eval_ns, query_ns, inverse_ns —
    /// the timing fields of `conav map --json`. Takes about a second.
    fn timing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let map = self.inner.clone();
        let scene = self.scene.get().inner.clone();
        let timing = py
            .detach(|| report::timing(&map, &scene))
            .map_err(|e| raise::<MapError>(&*e))?;
        report::to_python(py, &timing)
    }

    /// The map centre z_c (complex): T(z_c) = 0.
    #[getter]
    fn center(&self) -> C64 {
        self.inner.report().center
    }

    /// The sphere-world obstacles as an (M, 3) array of rows (centre x, centre y, radius).
    #[getter]
    fn circles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self
            .inner
            .circles()
            .iter()
            .flat_map(|d| [d.center.re, d.center.im, d.radius])
            .collect();
        let m = flat.len() / 3;
        Ok(PyArray1::from_vec(py, flat).reshape([m, 3])?.into_any())
    }

    /// The scene this map belongs to.
    #[getter]
    fn scene(&self, py: Python<'_>) -> Py<Scene> {
        self.scene.clone_ref(py)
    }

    /// map.eval(z, *, errors="raise") -> (w, dw)
    ///
    /// T(z) and T′(z) at every point of `z`: a complex scalar or array of any shape (answers:
    /// complex of the same shape) or a real array of shape (..., 2) (answers: real (..., 2),
    /// T′ as (Re, Im)). Evaluated in parallel in Rust with the GIL released. A point outside
    /// the workspace or not finite (NaN, inf) raises `conav.EvalError` naming its index, or
    /// with errors="nan" gets NaN answers.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let on_error = OnError::parse(errors)?;
        let pts = points::read(z, "z")?;
        let (w, dw) = self.eval_points(py, &pts, on_error)?;
        Ok((
            points::complex_out(py, &pts.form, w)?,
            points::complex_out(py, &pts.form, dw)?,
        ))
    }

    /// map(z, *, errors="raise") -> (w, dw): the same as `map.eval(z)`.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        self.eval(py, z, errors)
    }

    /// map.inverse(w, *, errors="raise") -> (z, dz)
    ///
    /// T⁻¹(w) and (T⁻¹)′(w) = 1/T′(z) for points w of the closed sphere world, in the same
    /// forms as `eval`. A point outside the sphere world, not finite, or where Newton's method
    /// fails raises `conav.InverseError` (or gets NaN with errors="nan").
    #[pyo3(signature = (w, *, errors = "raise"))]
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        w: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let on_error = OnError::parse(errors)?;
        let pts = points::read(w, "w")?;
        let map = self.inner.clone();
        let ws = &pts.zs;
        let (zs, dzs, first_error) = py.detach(|| {
            let mut out =
                vec![Err(conav::conformal::InverseError::NotFinite { point: NAN }); ws.len()];
            map.eval_inverse_into(ws, &mut out);
            let mut first_error = None;
            let mut zs = Vec::with_capacity(ws.len());
            let mut dzs = Vec::with_capacity(ws.len());
            for (k, r) in out.into_iter().enumerate() {
                match r {
                    Ok(v) => {
                        zs.push(v.z);
                        dzs.push(v.dz);
                    }
                    Err(e) => {
                        if first_error.is_none() {
                            first_error = Some((k, e));
                        }
                        zs.push(NAN);
                        dzs.push(NAN);
                    }
                }
            }
            (zs, dzs, first_error)
        });
        if let (OnError::Raise, Some((k, e))) = (on_error, first_error) {
            return Err(InverseError::new_err(format!(
                "{}: {e}",
                pts.describe("w", k)
            )));
        }
        Ok((
            points::complex_out(py, &pts.form, zs)?,
            points::complex_out(py, &pts.form, dzs)?,
        ))
    }

    /// map.locate(z) -> (location, boundary)
    ///
    /// Where each point lies, as two int64 arrays of the points' shape: `location` is
    /// conav.INSIDE (0), conav.ON_BOUNDARY (1) or conav.OUTSIDE (2); `boundary` the boundary
    /// concerned (0 the outer one, i + 1 obstacle i; −1 for inside points). Non-finite points
    /// are OUTSIDE the outer boundary.
    fn locate<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let pts = points::read(z, "z")?;
        let map = self.inner.clone();
        let zs = &pts.zs;
        let (loc, bnd): (Vec<i64>, Vec<i64>) = py.detach(|| {
            zs.iter()
                .map(|&z| {
                    if !(z.re.is_finite() && z.im.is_finite()) {
                        return (OUTSIDE, 0);
                    }
                    match map.locate(z) {
                        Location::Inside => (INSIDE, -1),
                        Location::OnBoundary(role) => (ON_BOUNDARY, boundary_index(role)),
                        Location::Outside(role) => (OUTSIDE, boundary_index(role)),
                    }
                })
                .unzip()
        });
        Ok((
            points::int_out(py, &pts.form, loc)?,
            points::int_out(py, &pts.form, bnd)?,
        ))
    }

    /// map.navigation(goal=None, k=None, *, function=None) -> Navigation
    ///
    /// A navigation function pulled back through this map, for the workspace goal `goal`
    /// (default: the scene's goal): `function` "koditschek-rimon" (exponent k, default the
    /// scene's, else 6) or "harmonic" (no k); default the scene's `[navigation] function`,
    /// else Koditschek–Rimon. One evaluation of T (and one Green's-function solve for the
    /// harmonic function); the map is shared, not copied.
    #[pyo3(signature = (goal = None, k = None, *, function = None))]
    fn navigation(
        slf: &Bound<'_, Self>,
        goal: Option<C64>,
        k: Option<u32>,
        function: Option<&str>,
    ) -> PyResult<crate::navigation::Navigation> {
        crate::navigation::Navigation::create(slf, goal, k, function)
    }

    fn __repr__(&self) -> String {
        let r = self.inner.report();
        format!(
            "Map(obstacles={}, center=({}, {}), sweeps={}, circularity={:.2e})",
            self.inner.circles().len(),
            r.center.re,
            r.center.im,
            r.sweeps,
            r.max_circularity()
        )
    }
}

impl Map {
    /// T, T′ at every point (GIL released); the first failure in C order raises `EvalError`
    /// unless `on_error` is `Nan`.
    pub fn eval_points(
        &self,
        py: Python<'_>,
        pts: &Points,
        on_error: OnError,
    ) -> PyResult<(Vec<C64>, Vec<C64>)> {
        let map = self.inner.clone();
        let zs = &pts.zs;
        let (w, dw, first_error) = py.detach(|| eval_split(&map, zs));
        if let (OnError::Raise, Some((k, e))) = (on_error, first_error) {
            return Err(EvalError::new_err(format!("{}: {e}", pts.describe("z", k))));
        }
        Ok((w, dw))
    }
}

/// Points per parallel task (as the library's `eval_into`).
const MIN_TASK: usize = 256;

/// T and T′ at every point (NaN where a point fails), with the first failure: the library's
/// batch evaluation (`eval_into` is `Transformation::eval` per point, in parallel) in one
/// parallel pass writing straight into the two answers. Earlier versions called `eval_into`
/// on blocks of 2¹⁴ points and split each block's answers in a second parallel pass: ~180
/// fork-joins per 10⁶ points, each waiting for the slowest thread, which cost 10–20 % on a
/// loaded machine (other processes preempt a worker inside every join).
#[allow(clippy::type_complexity)]
pub fn eval_split(
    map: &ConformalMap,
    zs: &[C64],
) -> (
    Vec<C64>,
    Vec<C64>,
    Option<(usize, conav::transform::EvalError)>,
) {
    use rayon::prelude::*;
    let mut w = vec![NAN; zs.len()];
    let mut dw = vec![NAN; zs.len()];
    let first_error = w
        .par_iter_mut()
        .zip(dw.par_iter_mut())
        .zip(zs.par_iter())
        .enumerate()
        .with_min_len(MIN_TASK)
        .filter_map(|(k, ((w, dw), &z))| match map.eval(z) {
            Ok(v) => {
                *w = v.w;
                *dw = v.dw;
                None
            }
            Err(e) => Some((k, e)),
        })
        .min_by_key(|(k, _)| *k);
    (w, dw, first_error)
}

/// 0 for the outer boundary, i + 1 for obstacle i.
pub fn boundary_index(role: BoundaryRole) -> i64 {
    match role {
        BoundaryRole::Outer => 0,
        BoundaryRole::Obstacle(i) => i as i64 + 1,
    }
}
