//! `conav.Navigation` (φ∘T on the workspace) and `conav.SphereNavigation` (φ on the sphere
//! world, with its Hessian), evaluated on arrays of points.
//!
//! The library's `PulledBack<'a, ConformalMap>` borrows its map; Python objects must own what
//! they use, so [`Pulled`] keeps the map alive in an `Arc` next to a `PulledBack` borrowing
//! it (see the SAFETY note there).

use crate::errors::{EvalError, NavigationError, raise};
use crate::map::Map;
use crate::points::{self, NAN, OnError, Points};
use conav::C64;
use conav::conformal::ConformalMap;
use conav::navigation::{NavigationFunction, PulledBack, SphereFunction};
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
        k: u32,
    ) -> Result<Pulled, conav::navigation::NavigationError> {
        // SAFETY: the reference points into the `Arc`'s allocation, which never moves and
        // lives as long as `_map`, i.e. as long as `nav`; `nav` never hands out the
        // reference beyond `self` (only `nav()` borrows of `&self` leave this type).
        let map_ref: &'static ConformalMap = unsafe { &*Arc::as_ptr(&map) };
        let nav = PulledBack::new(map_ref, goal, k)?;
        Ok(Pulled { nav, _map: map })
    }

    /// The navigation function, borrowed for no longer than `self`.
    pub fn nav<'s>(&'s self) -> &'s PulledBack<'s, ConformalMap> {
        &self.nav
    }
}

/// The Koditschek–Rimon navigation function pulled back to the workspace, φ̃ = φ∘T, for one
/// goal x_d and exponent k: φ̃(x_d) = 0, φ̃ = 1 on every boundary, no other minimum.
///
/// Create with `map.navigation(goal, k)` or `Navigation(map, goal, k)`. `value(z)`,
/// `gradient(z)` and `eval(z)` take points as `Map.eval` does; the Hessian lives on the sphere
/// world (`nav.sphere.hessian(w)`) since φ̃'s needs T″, which the library does not compute.
#[pyclass(frozen, module = "conav", name = "Navigation")]
pub struct Navigation {
    pub pulled: Arc<Pulled>,
    pub map: Py<Map>,
}

impl Navigation {
    pub fn create(map: &Bound<'_, Map>, goal: Option<C64>, k: Option<u32>) -> PyResult<Navigation> {
        let m = map.get();
        let scene = &m.scene.get().inner;
        let goal = goal.or(scene.navigation.map(|n| n.goal)).ok_or_else(|| {
            NavigationError::new_err("no goal: pass goal=… (the scene has no [navigation] table)")
        })?;
        let k = match k {
            Some(k) => k,
            None => match scene.navigation {
                Some(n) => conav::mission::exponent_from_spec(n.k)
                    .map_err(|e| raise::<NavigationError>(&e))?,
                None => conav::navigation::DEFAULT_EXPONENT,
            },
        };
        let pulled =
            Pulled::new(m.inner.clone(), goal, k).map_err(|e| raise::<NavigationError>(&e))?;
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
    /// Navigation(map, goal=None, k=None): the same as `map.navigation(goal, k)`.
    #[new]
    #[pyo3(signature = (map, goal = None, k = None))]
    fn py_new(map: &Bound<'_, Map>, goal: Option<C64>, k: Option<u32>) -> PyResult<Navigation> {
        Navigation::create(map, goal, k)
    }

    /// The workspace goal x_d (complex).
    #[getter]
    fn goal(&self) -> C64 {
        self.pulled.nav().goal()
    }

    /// The exponent k (a `Navigation` is always Koditschek–Rimon).
    #[getter]
    fn k(&self) -> u32 {
        self.pulled.nav().sphere_function().exponent().unwrap_or(0)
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

    /// φ on the sphere world for the goal image T(x_d), with value, gradient and Hessian.
    #[getter]
    fn sphere(&self) -> PyResult<SphereNavigation> {
        match self.pulled.nav().sphere_function() {
            SphereFunction::KoditschekRimon(nav) => Ok(SphereNavigation { nav: nav.clone() }),
            SphereFunction::Harmonic(_) => Err(pyo3::exceptions::PyNotImplementedError::new_err(
                "the harmonic navigation function has no Python sphere-world object yet",
            )),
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

    fn __repr__(&self) -> String {
        let g = self.pulled.nav().goal();
        format!("Navigation(goal=({}, {}), k={})", g.re, g.im, self.k())
    }
}

/// The Koditschek–Rimon navigation function φ = γ/(γᵏ + β)^{1/k} on a sphere world (the unit
/// disk minus M disks), for a goal q_d in its free space. φ = 1 on and beyond every boundary.
#[pyclass(frozen, module = "conav", name = "SphereNavigation")]
pub struct SphereNavigation {
    nav: NavigationFunction,
}

#[pymethods]
impl SphereNavigation {
    /// SphereNavigation(circles, goal, k=6): `circles` an (M, 3) array of (x, y, radius) rows
    /// (as `map.circles`), `goal` a point of the free space. Raises `conav.NavigationError`
    /// for overlapping disks, a goal outside the free space or k outside 1..=MAX.
    #[new]
    #[pyo3(signature = (circles, goal, k = 6))]
    fn py_new(circles: Vec<[f64; 3]>, goal: C64, k: u32) -> PyResult<SphereNavigation> {
        let world = conav::transform::SphereWorld {
            obstacles: circles
                .iter()
                .map(|&[x, y, r]| conav::transform::Disk {
                    center: C64::new(x, y),
                    radius: r,
                })
                .collect(),
        };
        let nav =
            NavigationFunction::new(&world, goal, k).map_err(|e| raise::<NavigationError>(&e))?;
        Ok(SphereNavigation { nav })
    }

    /// The goal q_d (complex).
    #[getter]
    fn goal(&self) -> C64 {
        self.nav.goal()
    }

    /// The exponent k.
    #[getter]
    fn k(&self) -> u32 {
        self.nav.exponent()
    }

    /// sph.value(w) -> φ(w), floats of the points' shape (any finite point; 1 outside).
    fn value<'py>(&self, py: Python<'py>, w: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(w, "w")?;
        let nav = &self.nav;
        let ws = &pts.zs;
        let phi: Vec<f64> = py.detach(|| ws.iter().map(|&w| nav.value(w)).collect());
        points::real_out(py, &pts.form, phi)
    }

    /// sph.gradient(w) -> ∇φ(w), complex or real (..., 2) as the points were given.
    fn gradient<'py>(&self, py: Python<'py>, w: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let pts = points::read(w, "w")?;
        let nav = &self.nav;
        let ws = &pts.zs;
        let grad: Vec<C64> = py.detach(|| ws.iter().map(|&w| nav.eval(w).grad).collect());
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
                    let h = nav.jet(w).hessian;
                    [h.xx, h.xy, h.xy, h.yy]
                })
                .collect()
        });
        points::block_out(py, &pts.form, flat, &[2, 2])
    }

    fn __repr__(&self) -> String {
        let g = self.nav.goal();
        format!(
            "SphereNavigation(obstacles={}, goal=({}, {}), k={})",
            self.nav.obstacle_count(),
            g.re,
            g.im,
            self.nav.exponent()
        )
    }
}
