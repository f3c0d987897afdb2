//! `conav.Navigation` (φ̃ = φ∘T on the workspace, with its Hessian from T″) and
//! `conav.SphereNavigation` (φ on the sphere world), for either navigation function — the
//! Koditschek–Rimon one (exponent k) or the harmonic one (no parameter; its harmonic measures
//! are reported) — evaluated on arrays of points.
//!
//! The library's `PulledBack<'a, ConformalMap>` borrows its map; Python objects must own what
//! they use, so [`Pulled`] keeps the map alive in an `Arc` next to a `PulledBack` borrowing
//! it (see the SAFETY note there).

use crate::errors::{EvalError, NavigationError, raise};
use crate::map::Map;
use crate::points::{self, NAN, OnError, Points};
use conav::C64;
use conav::conformal::ConformalMap;
use conav::control::SteeringField;
use conav::navigation::{FunctionKind, PulledBack, SphereFunction};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A pulled-back navigation function that owns (a share of) its map.
pub struct Pulled {
    // Declared before `_map` so it is dropped first (it only holds a reference).
    nav: PulledBack<'static, ConformalMap>,
    _map: Arc<ConformalMap>,
}

impl Pulled {
    pub fn new(
        map: Arc<ConformalMap>,
        goal: C64,
        kind: FunctionKind,
        k: u32,
    ) -> Result<Pulled, conav::navigation::NavigationError> {
        // SAFETY: the reference points into the `Arc`'s allocation, which never moves and
        // lives as long as `_map`, i.e. as long as `nav`; `nav` never hands out the
        // reference beyond `self` (only `nav()` borrows of `&self` leave this type).
        let map_ref: &'static ConformalMap = unsafe { &*Arc::as_ptr(&map) };
        let nav = PulledBack::with_function(map_ref, goal, kind, k)?;
        Ok(Pulled { nav, _map: map })
    }

    /// The navigation function, borrowed for no longer than `self`.
    pub fn nav<'s>(&'s self) -> &'s PulledBack<'s, ConformalMap> {
        &self.nav
    }

    /// The navigation function with the lifetime of the `Pulled` erased, for control laws that
    /// keep a reference to it next to the `Arc<Pulled>` owning it.
    ///
    /// # Safety
    /// The caller must keep an `Arc` of this `Pulled` alive for as long as the reference (or
    /// anything holding it) lives, and drop the holder before that `Arc`.
    pub unsafe fn nav_static(self: &Arc<Self>) -> &'static PulledBack<'static, ConformalMap> {
        // SAFETY: the `Arc`'s allocation never moves; the caller keeps it alive (see above).
        unsafe { &*(&self.nav as *const PulledBack<'static, ConformalMap>) }
    }
}

/// The kind named `name` ("koditschek-rimon" or "harmonic"), for Python arguments.
pub fn function_kind(name: &str) -> PyResult<FunctionKind> {
    FunctionKind::from_name(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "function must be \"koditschek-rimon\" or \"harmonic\", got {name:?}"
        ))
    })
}

/// The harmonic measures of `f`'s obstacles seen from its goal as a float64 array (None for
/// the Koditschek–Rimon function).
fn measures<'py>(py: Python<'py>, f: &SphereFunction) -> Option<Bound<'py, PyAny>> {
    f.harmonic()
        .map(|h| PyArray1::from_vec(py, h.harmonic_measures()).into_any())
}

/// A navigation function pulled back to the workspace, φ̃ = φ∘T, for one goal x_d:
/// φ̃(x_d) = 0, φ̃ = 1 on every boundary, no other minimum. φ is the Koditschek–Rimon function
/// γ/(γᵏ + β)^{1/k} (`function="koditschek-rimon"`, exponent k) or the harmonic one
/// φ_H = exp(−2g), g the Green's function with its pole at T(x_d) (`function="harmonic"`, no
/// parameter, exactly M saddles).
///
/// Create with `map.navigation(goal, k, function=…)` or `Navigation(map, goal, k, function=…)`
/// (defaults: the scene's [navigation] table). `value(z)`, `gradient(z)`, `eval(z)` and
/// `hessian(z)` (from T″) take points as `Map.eval` does; `nav.sphere` is φ on the sphere
/// world; `harmonic_measures` the harmonic function's a_k.
#[pyclass(frozen, module = "conav", name = "Navigation")]
pub struct Navigation {
    pub pulled: Arc<Pulled>,
    pub map: Py<Map>,
}

impl Navigation {
    pub fn create(
        map: &Bound<'_, Map>,
        goal: Option<C64>,
        k: Option<u32>,
        function: Option<&str>,
    ) -> PyResult<Navigation> {
        let m = map.get();
        let scene = &m.scene.get().inner;
        let goal = goal.or(scene.navigation.map(|n| n.goal)).ok_or_else(|| {
            NavigationError::new_err("no goal: pass goal=… (the scene has no [navigation] table)")
        })?;
        let kind = match function {
            Some(name) => function_kind(name)?,
            None => scene.navigation.map(|n| n.function).unwrap_or_default(),
        };
        if kind == FunctionKind::Harmonic && k.is_some() {
            return Err(PyValueError::new_err(
                "k is the Koditschek–Rimon exponent: the harmonic navigation function has no parameter (pass function=\"koditschek-rimon\" with k)",
            ));
        }
        let k = match (k, kind) {
            (Some(k), _) => k,
            (None, FunctionKind::Harmonic) => conav::navigation::DEFAULT_EXPONENT,
            (None, FunctionKind::KoditschekRimon) => match scene.navigation {
                Some(n) => conav::mission::exponent_from_spec(n.k)
                    .map_err(|e| raise::<NavigationError>(&e))?,
                None => conav::navigation::DEFAULT_EXPONENT,
            },
        };
        let map_arc = m.inner.clone();
        let pulled = map
            .py()
            .detach(|| Pulled::new(map_arc, goal, kind, k))
            .map_err(|e| raise::<NavigationError>(&e))?;
        Ok(Navigation {
            pulled: Arc::new(pulled),
            map: map.clone().unbind(),
        })
    }

    /// φ̃ and ∇φ̃ at every point (GIL released).
    fn eval_points(
        &self,
        py: Python<'_>,
        pts: &Points,
        on_error: OnError,
    ) -> PyResult<(Vec<f64>, Vec<C64>)> {
        let pulled = self.pulled.clone();
        let zs = &pts.zs;
        let (phi, grad, first) = py.detach(|| {
            let nav = pulled.nav();
            let mut first = None;
            let mut phi = Vec::with_capacity(zs.len());
            let mut grad = Vec::with_capacity(zs.len());
            for (k, &z) in zs.iter().enumerate() {
                match nav.eval(z) {
                    Ok(p) => {
                        phi.push(p.phi);
                        grad.push(p.grad_z);
                    }
                    Err(e) => {
                        first.get_or_insert((k, e));
                        phi.push(f64::NAN);
                        grad.push(NAN);
                    }
                }
            }
            (phi, grad, first)
        });
        if let (OnError::Raise, Some((k, e))) = (on_error, first) {
            return Err(EvalError::new_err(format!("{}: {e}", pts.describe("z", k))));
        }
        Ok((phi, grad))
    }
}

#[pymethods]
impl Navigation {
    /// Navigation(map, goal=None, k=None, *, function=None): the same as
    /// `map.navigation(goal, k, function=function)`.
    #[new]
    #[pyo3(signature = (map, goal = None, k = None, *, function = None))]
    fn py_new(
        map: &Bound<'_, Map>,
        goal: Option<C64>,
        k: Option<u32>,
        function: Option<&str>,
    ) -> PyResult<Navigation> {
        Navigation::create(map, goal, k, function)
    }

    /// The workspace goal x_d (complex).
    #[getter]
    fn goal(&self) -> C64 {
        self.pulled.nav().goal()
    }

    /// The Koditschek–Rimon exponent k (None for the harmonic function).
    #[getter]
    fn k(&self) -> Option<u32> {
        self.pulled.nav().sphere_function().exponent()
    }

    /// "koditschek-rimon" or "harmonic".
    #[getter]
    fn function(&self) -> &'static str {
        self.pulled.nav().sphere_function().kind().name()
    }

    /// The harmonic function's a_k: the harmonic measure of each obstacle seen from the goal
    /// (the probability that Brownian motion from the goal first hits obstacle k), a float64
    /// array of length M; the outer boundary has 1 − their sum. None for Koditschek–Rimon.
    #[getter]
    fn harmonic_measures<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        measures(py, self.pulled.nav().sphere_function())
    }

    /// T(x_d), the goal's image in the sphere world (complex).
    #[getter]
    fn goal_image(&self) -> C64 {
        self.pulled.nav().goal_image().w
    }

    /// The Hessian of φ̃ at the goal is this number times the identity.
    #[getter]
    fn goal_curvature(&self) -> f64 {
        self.pulled.nav().goal_curvature()
    }

    /// The map T this function is pulled back through.
    #[getter]
    fn map(&self, py: Python<'_>) -> Py<Map> {
        self.map.clone_ref(py)
    }

    /// φ on the sphere world for the goal image T(x_d), with value, gradient and Hessian (a
    /// copy of the function in use, Koditschek–Rimon or harmonic).
    #[getter]
    fn sphere(&self) -> SphereNavigation {
        SphereNavigation {
            nav: self.pulled.nav().sphere_function().clone(),
        }
    }

    /// nav.value(z, *, errors="raise") -> φ̃(z): floats of the points' shape.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn value<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(z, "z")?;
        let (phi, _) = self.eval_points(py, &pts, OnError::parse(errors)?)?;
        points::real_out(py, &pts.form, phi)
    }

    /// nav.gradient(z, *, errors="raise") -> ∇φ̃(z) = conj(T′(z))·∇φ(T(z)), complex
    /// (∂x + i∂y) or real (..., 2) as the points were given.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(z, "z")?;
        let (_, grad) = self.eval_points(py, &pts, OnError::parse(errors)?)?;
        points::complex_out(py, &pts.form, grad)
    }

    /// nav.eval(z, *, errors="raise") -> (φ̃(z), ∇φ̃(z)) from one evaluation of T per point.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let pts = points::read(z, "z")?;
        let (phi, grad) = self.eval_points(py, &pts, OnError::parse(errors)?)?;
        Ok((
            points::real_out(py, &pts.form, phi)?,
            points::complex_out(py, &pts.form, grad)?,
        ))
    }

    /// nav.hessian(z, *, errors="raise") -> float array of shape points' shape + (2, 2):
    /// the Hessian [[φ̃_xx, φ̃_xy], [φ̃_xy, φ̃_yy]] of φ̃ = φ∘T from T, T′ and T″ (what the
    /// unicycle law steers with). Errors as `value`.
    #[pyo3(signature = (z, *, errors = "raise"))]
    fn hessian<'py>(
        &self,
        py: Python<'py>,
        z: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let on_error = OnError::parse(errors)?;
        let pts = points::read(z, "z")?;
        let pulled = self.pulled.clone();
        let zs = &pts.zs;
        let (flat, first) = py.detach(|| {
            let nav = pulled.nav();
            // Build T″'s evaluator before the loop (it is built once per map, in parallel).
            nav.map().prepare_second_derivative();
            let mut first = None;
            let mut flat = Vec::with_capacity(4 * zs.len());
            for (k, &z) in zs.iter().enumerate() {
                match nav.steering(z) {
                    Ok(j) => flat.extend_from_slice(&[
                        j.hessian.xx,
                        j.hessian.xy,
                        j.hessian.xy,
                        j.hessian.yy,
                    ]),
                    Err(e) => {
                        first.get_or_insert((k, e));
                        flat.extend_from_slice(&[f64::NAN; 4]);
                    }
                }
            }
            (flat, first)
        });
        if let (OnError::Raise, Some((k, e))) = (on_error, first) {
            return Err(EvalError::new_err(format!("{}: {e}", pts.describe("z", k))));
        }
        points::block_out(py, &pts.form, flat, &[2, 2])
    }

    fn __repr__(&self) -> String {
        let g = self.pulled.nav().goal();
        match self.k() {
            Some(k) => format!("Navigation(goal=({}, {}), k={k})", g.re, g.im),
            None => format!(
                "Navigation(goal=({}, {}), function=\"harmonic\")",
                g.re, g.im
            ),
        }
    }
}

/// A navigation function on a sphere world (the unit disk minus M disks) for a goal q_d in its
/// free space: the Koditschek–Rimon φ = γ/(γᵏ + β)^{1/k} or the harmonic φ_H = exp(−2g).
/// φ = 1 on and beyond every boundary.
#[pyclass(frozen, module = "conav", name = "SphereNavigation")]
pub struct SphereNavigation {
    nav: SphereFunction,
}

#[pymethods]
impl SphereNavigation {
    /// SphereNavigation(circles, goal, k=None, *, function="koditschek-rimon"): `circles` an
    /// (M, 3) array of (x, y, radius) rows (as `map.circles`), `goal` a point of the free
    /// space, k the Koditschek–Rimon exponent (default 6; the harmonic function takes none).
    /// Raises `conav.NavigationError` for overlapping disks, a goal outside the free space, k
    /// outside 1..=MAX_EXPONENT or a Green's function that does not converge.
    #[new]
    #[pyo3(signature = (circles, goal, k = None, *, function = "koditschek-rimon"))]
    fn py_new(
        py: Python<'_>,
        circles: Vec<[f64; 3]>,
        goal: C64,
        k: Option<u32>,
        function: &str,
    ) -> PyResult<SphereNavigation> {
        let kind = function_kind(function)?;
        if kind == FunctionKind::Harmonic && k.is_some() {
            return Err(PyValueError::new_err(
                "k is the Koditschek–Rimon exponent: the harmonic navigation function has no parameter (pass function=\"koditschek-rimon\" with k)",
            ));
        }
        let world = conav::transform::SphereWorld {
            obstacles: circles
                .iter()
                .map(|&[x, y, r]| conav::transform::Disk {
                    center: C64::new(x, y),
                    radius: r,
                })
                .collect(),
        };
        let k = k.unwrap_or(conav::navigation::DEFAULT_EXPONENT);
        let nav = py
            .detach(|| SphereFunction::new(kind, &world, goal, k))
            .map_err(|e| raise::<NavigationError>(&e))?;
        Ok(SphereNavigation { nav })
    }

    /// The goal q_d (complex).
    #[getter]
    fn goal(&self) -> C64 {
        self.nav.goal()
    }

    /// The Koditschek–Rimon exponent k (None for the harmonic function).
    #[getter]
    fn k(&self) -> Option<u32> {
        self.nav.exponent()
    }

    /// "koditschek-rimon" or "harmonic".
    #[getter]
    fn function(&self) -> &'static str {
        self.nav.kind().name()
    }

    /// The Hessian of φ at the goal is this number times the identity.
    #[getter]
    fn goal_curvature(&self) -> f64 {
        self.nav.goal_curvature()
    }

    /// The harmonic function's a_k (the harmonic measure of each obstacle seen from the goal),
    /// float64 of length M; the outer boundary has 1 − their sum. None for Koditschek–Rimon.
    #[getter]
    fn harmonic_measures<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        measures(py, &self.nav)
    }

    /// The harmonic function's Dirichlet residual max |g| on the boundaries (its accuracy
    /// certificate) and N, the Fourier modes per circle: (residual, terms). None for
    /// Koditschek–Rimon.
    #[getter]
    fn green_residual(&self) -> Option<(f64, usize)> {
        self.nav.harmonic().map(|h| (h.residual(), h.terms()))
    }

    /// sph.value(w) -> φ(w), floats of the points' shape (any point; 1 outside, NaN for NaN).
    fn value<'py>(&self, py: Python<'py>, w: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(w, "w")?;
        let nav = &self.nav;
        let ws = &pts.zs;
        let phi: Vec<f64> = py.detach(|| {
            ws.iter()
                .map(|&w| if finite(w) { nav.value(w) } else { f64::NAN })
                .collect()
        });
        points::real_out(py, &pts.form, phi)
    }

    /// sph.gradient(w) -> ∇φ(w), complex or real (..., 2) as the points were given.
    fn gradient<'py>(&self, py: Python<'py>, w: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(w, "w")?;
        let nav = &self.nav;
        let ws = &pts.zs;
        let grad: Vec<C64> = py.detach(|| {
            ws.iter()
                .map(|&w| if finite(w) { nav.eval(w).grad } else { NAN })
                .collect()
        });
        points::complex_out(py, &pts.form, grad)
    }

    /// sph.hessian(w) -> float array of shape points' shape + (2, 2): [[φ_xx, φ_xy],
    /// [φ_xy, φ_yy]] (analytic; meant for the open free space). NaN points give NaN.
    fn hessian<'py>(&self, py: Python<'py>, w: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(w, "w")?;
        let nav = &self.nav;
        let ws = &pts.zs;
        let flat: Vec<f64> = py.detach(|| {
            ws.iter()
                .flat_map(|&w| {
                    if !finite(w) {
                        return [f64::NAN; 4];
                    }
                    let h = nav.jet(w).hessian;
                    [h.xx, h.xy, h.xy, h.yy]
                })
                .collect()
        });
        points::block_out(py, &pts.form, flat, &[2, 2])
    }

    fn __repr__(&self) -> String {
        let g = self.nav.goal();
        let m = self.nav.obstacle_count();
        match self.nav.exponent() {
            Some(k) => format!(
                "SphereNavigation(obstacles={m}, goal=({}, {}), k={k})",
                g.re, g.im
            ),
            None => format!(
                "SphereNavigation(obstacles={m}, goal=({}, {}), function=\"harmonic\")",
                g.re, g.im
            ),
        }
    }
}

/// Both coordinates finite (the sphere-world functions answer NaN for anything else without
/// evaluating: the exterior policy's nearest-point search needs a real point).
fn finite(w: C64) -> bool {
    w.re.is_finite() && w.im.is_finite()
}
