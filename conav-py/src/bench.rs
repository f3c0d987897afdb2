//! Private timing helpers for `conav-py/bench/bench_eval.py`: the same work as the Python
//! calls, timed inside Rust, so both numbers of the benchmark table come from one process on
//! the same points.

use crate::control::Kinematic;
use crate::controller::Controller;
use crate::map::Map;
use crate::points;
use conav::control::{Pose, RobotState};
use conav::transform::MapValue;
use num_complex::Complex64 as C64;
use pyo3::prelude::*;

/// _rust_eval_seconds(map, z, repeats) -> list[float]
///
/// Seconds of each of `repeats` calls of the library's batch evaluation alone
/// (`ConformalMap::eval_into` into a fresh answer vector, as the criterion bench's
/// `eval_batch`) on the points `z`, in Rust with the GIL released.
#[pyfunction]
#[pyo3(name = "_rust_eval_seconds")]
pub fn rust_eval_seconds(
    py: Python<'_>,
    map: &Bound<'_, Map>,
    z: &Bound<'_, PyAny>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let pts = points::read(z, "z")?;
    let m = map.get().inner.clone();
    let zs = &pts.zs;
    Ok(py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = std::time::Instant::now();
                let mut out = vec![
                    Ok(MapValue {
                        w: C64::ZERO,
                        dw: C64::ZERO
                    });
                    zs.len()
                ];
                m.eval_into(zs, &mut out);
                std::hint::black_box(&out);
                start.elapsed().as_secs_f64()
            })
            .collect()
    }))
}

/// _rust_command_seconds(controller, x, n) -> float
///
/// Seconds per call of the kinematic law at the position `x` (complex), over `n` calls in
/// Rust.
#[pyfunction]
#[pyo3(name = "_rust_command_seconds")]
pub fn rust_command_seconds(controller: &Bound<'_, Kinematic>, x: C64, n: usize) -> f64 {
    controller.get().rust_seconds(x, n)
}

/// _rust_controller_seconds(controller, state, velocity, n) -> float
///
/// Seconds per Rust call of `conav::control::Controller::command` on one state, over `n` calls
/// with the controller's dt: `state` a complex position (point robots, `velocity` complex) or
/// a pose (x, y, theta) (unicycle, `velocity` the forward speed).
#[pyfunction]
#[pyo3(name = "_rust_controller_seconds")]
pub fn rust_controller_seconds(
    controller: &Bound<'_, Controller>,
    state: &Bound<'_, PyAny>,
    velocity: &Bound<'_, PyAny>,
    n: usize,
) -> PyResult<f64> {
    let c = controller.get();
    let state = if c.takes_pose() {
        let (x, y, heading): (f64, f64, f64) = state.extract()?;
        RobotState::Pose {
            pose: Pose {
                position: C64::new(x, y),
                heading,
            },
            speed: velocity.extract()?,
        }
    } else {
        RobotState::Point {
            position: state.extract()?,
            velocity: velocity.extract()?,
        }
    };
    Ok(c.rust_seconds(state, c.period(), n))
}

/// _convert_seconds(z, repeats) -> list[float]
///
/// Seconds of each of `repeats` round trips of the points `z` through the binding's conversions
/// alone: reading them into Rust memory and handing two answers of their form back to numpy
/// (what `map.eval` adds to the library's evaluation, without evaluating).
#[pyfunction]
#[pyo3(name = "_convert_seconds")]
pub fn convert_seconds(z: &Bound<'_, PyAny>, repeats: usize) -> PyResult<Vec<f64>> {
    let py = z.py();
    (0..repeats)
        .map(|_| {
            let start = std::time::Instant::now();
            let pts = points::read(z, "z")?;
            let a = points::complex_out(py, &pts.form, pts.zs.clone())?;
            let b = points::complex_out(py, &pts.form, pts.zs)?;
            std::hint::black_box((a, b));
            Ok(start.elapsed().as_secs_f64())
        })
        .collect()
}
