//! `map.report` and `map.timing()`: the fields of `conav map --json` as Python dicts.
//!
//! The JSON is built here with the same field names as conav-cli's `map_cmd` (the CLI's
//! functions live in a binary crate and print-oriented code; the pytest suite checks that the
//! keys agree with `conav map --json`, so a new CLI field shows up as a failing test).

use conav::conformal::ConformalMap;
use conav::conformal::cells::Cells;
use conav::scene::Scene;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::{Value, json};

/// The report of `map` as `conav map --json` prints it, without the timing fields.
pub fn map_json(map: &ConformalMap, scene: &Scene) -> Value {
    let r = map.report();
    let mut v = json!({
        "converged": r.converged(),
        "termination": format!("{:?}", r.termination),
        "sweeps": r.sweeps,
        "change": finite_or_null(r.change()),
        "best_change": finite_or_null(r.best_change()),
        "history": r.history.iter().map(|&c| finite_or_null(c)).collect::<Vec<_>>(),
        "nodes": r.nodes,
        "center": [r.center.re, r.center.im],
        "circularity": finite_or_null(r.max_circularity()),
        "circularity_per_boundary": r.circularity.iter().map(|&c| finite_or_null(c)).collect::<Vec<_>>(),
        "resolution_per_boundary": r.resolution.iter().map(|&c| finite_or_null(c)).collect::<Vec<_>>(),
        "c_spread": finite_or_null(r.c_spread),
        "refinements": r.refinements,
        "factorizations": r.factorizations,
        "refined_solves": r.refined_solves,
        "build_seconds": r.build_seconds,
        "circles": r.circles.iter().map(|d| json!({"center": [d.center.re, d.center.im], "radius": d.radius})).collect::<Vec<_>>(),
    });
    let report = map.compact_report();
    let (forward, inverse) = map.composed().compact().cells();
    let cells = |c: Option<&Cells>| {
        c.map(|c| {
            json!({
                "leaves": c.leaf_count(),
                "max_direct_nodes": c.max_near_nodes(),
                "bytes": c.bytes(),
            })
        })
    };
    v["compact"] = json!({
        "nodes": report.kept_nodes(),
        "built_nodes": report.built_nodes(),
        "agreement": report.agreement.as_ref().map(|a| json!({"value": a.value(), "deriv": a.deriv(), "points": a.points()})),
        "cells": cells(forward),
        "inverse_cells": cells(inverse),
    });
    if let Some(grid) = &scene.occupancy {
        let g = grid.free_space.field.grid();
        v["occupancy"] = json!({
            "width": g.width(),
            "height": g.height(),
            "resolution": g.resolution(),
            "specks_removed": grid.free_space.specks.specks.len(),
            "traced_at": grid.free_space.clearance,
            "smoothing": grid.smoothing,
            "clearance_kept": grid.clearance,
            "robot_radius": scene.robot_radius.unwrap_or(0.0),
        });
    }
    v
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

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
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
