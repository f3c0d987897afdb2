//! `conav.Unicycle`: the library's differential-drive law (`control::unicycle`) on a
//! `Navigation`, (v, ω) per pose or per row of an array of poses.
//!
//! ```text
//! Unicycle.command(pose)   (v, ω): heading descent, limits by a common time scale (T″ needed)
//! ```
//!
//! The library's `UnicycleLaw` borrows its navigation function; it is kept next to the
//! `Arc<Pulled>` it borrows from (see [`Pulled::nav_static`]), declared first so that it is
//! dropped before the `Arc`.

use crate::control::{positive, run};
use crate::errors::{ControlError, EvalError, raise};
use crate::navigation::{Navigation, Pulled};
use crate::points::{self, OnError};
use conav::C64;
use conav::conformal::ConformalMap;
use conav::control::{Phase, Pose, Unicycle as LibUnicycle, UnicycleLaw};
use conav::mission::DEFAULT_SLOWDOWN_FRACTION;
use conav::navigation::PulledBack;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Descent => "descent",
        Phase::FinalPose => "final_pose",
    }
}

/// The library's unicycle law borrowing the navigation function of an `Arc<Pulled>`.
pub type Law = UnicycleLaw<'static, PulledBack<'static, ConformalMap>>;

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
    pub law: Law,
    slowdown_radius: f64,
    goal_tolerance: f64,
    pub pulled: Arc<Pulled>,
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
