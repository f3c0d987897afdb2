//! `conav.Kinematic` and `conav.Dynamic`: the point robots' feedback laws of the library's
//! `control` module on a `Navigation`, one command per state (or per row of an array of
//! states). The unicycle is in [`crate::unicycle`], the real-time `Controller` in
//! [`crate::controller`].
//!
//! ```text
//! Kinematic.command(x)    u = −K ∇φ̃(x)  (× the speed normalisation s(x) if speed is set)
//! Dynamic.command(x, v)   u = −K ∇φ̃(x) − λ v   (a force: the acceleration is u / m)
//! ```
//!
//! A single point (Python complex) is answered without releasing the GIL, which would cost
//! more than the command; arrays of more than [`DETACH_ABOVE`] points release it.

use crate::errors::{ControlError, EvalError, raise};
use crate::navigation::{Navigation, Pulled};
use crate::points::{self, NAN, OnError, Points};
use conav::C64;
use conav::control::{Dynamic as LibDynamic, Kinematic as LibKinematic, SpeedProfile};
use conav::mission::DEFAULT_SLOWDOWN_FRACTION;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// Arrays of more points than this are evaluated with the GIL released.
pub const DETACH_ABOVE: usize = 64;

/// Runs `f` on the points, with the GIL released for large batches.
pub fn run<T: Send>(py: Python<'_>, n: usize, f: impl FnOnce() -> T + Send) -> T {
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
    pub law: LibKinematic,
    pub pulled: Arc<Pulled>,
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
    pub law: LibDynamic,
    pub pulled: Arc<Pulled>,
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
pub fn positive(name: &'static str, value: f64) -> PyResult<f64> {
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
