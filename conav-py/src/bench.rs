//! Private timing helpers for `conav-py/bench/bench_eval.py`: the same work as the Python
//! calls, timed inside Rust, so both numbers of the benchmark table come from one process on
//! the same points.

use crate::control::Kinematic;
use crate::map::Map;
use crate::points;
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
