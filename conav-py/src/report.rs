//! `map.report` and `map.timing()`: the fields of `conav map --json` as Python dicts.
//!
//! The JSON comes from the library's `conav::report`, the same source as `conav map --json`
//! (the pytest suite checks that the keys agree).

use conav::conformal::ConformalMap;
use conav::scene::Scene;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::{Value, json};

/// The report of `map` as `conav map --json` prints it, without the timing fields.
pub fn map_json(map: &ConformalMap, scene: &Scene) -> Value {
    conav::report::map_json(map, scene)
}

/// The timing fields of `conav map --json`: medians on this machine, the control query at
/// the scene's goal (else z_c).
pub fn timing(
    map: &ConformalMap,
    scene: &Scene,
) -> Result<Value, Box<dyn std::error::Error + Send + Sync>> {
    let goal = scene
        .navigation
        .map(|n| n.goal)
        .unwrap_or(map.report().center);
    let k = scene
        .navigation
        .map(|n| n.k)
        .unwrap_or(conav::scene::DEFAULT_K);
    let k = conav::mission::exponent_from_spec(k)?;
    let t = conav::mission::timing::measure(map, goal, k)?;
    Ok(json!({
        "eval_ns": t.eval_ns,
        "checked_eval_ns": t.checked_eval_ns,
        "query_ns": t.query_ns,
        "inverse_ns": t.inverse_ns,
    }))
}

/// A JSON value as Python objects (dict, list, str, int, float, bool, None).
pub fn to_python<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}
