//! Reports as JSON values, one source for every front end (`conav map --json`, `summary.json`,
//! the Python package's `map.report`): a map's build report, its fast evaluator, how a grid
//! map became the workspace, and an atlas's charts. Non-finite numbers become `null`.

use crate::C64;
use crate::atlas::Atlas;
use crate::conformal::{ConformalMap, KoebeReport, cells::Cells};
use crate::mission::{AtlasMission, ChartedRun, RobotRun};
use crate::scene::Scene;
use serde_json::{Value, json};

/// `x` as JSON, `null` if it is NaN or infinite.
pub fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// The build report of a map: convergence, sweeps, changes, nodes, centre, circles and the
/// a-posteriori accuracy.
pub fn koebe_json(r: &KoebeReport) -> Value {
    json!({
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
    })
}

/// What the fast evaluator holds: kept nodes, its agreement with the composition, and the
/// quadtrees over the workspace and the sphere world.
pub fn compact_json(map: &ConformalMap) -> Value {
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
    json!({
        "nodes": report.kept_nodes(),
        "built_nodes": report.built_nodes(),
        "agreement": report.agreement.as_ref().map(|a| json!({"value": a.value(), "deriv": a.deriv(), "points": a.points()})),
        "cells": cells(forward),
        "inverse_cells": cells(inverse),
    })
}

/// For scenes traced on a grid (occupancy maps, merged grown obstacles): the grid, the
/// smoothing and the clearance the boundaries keep from every blocked cell.
pub fn grid_json(scene: &Scene) -> Option<Value> {
    let grid = scene.occupancy.as_ref()?;
    let g = grid.free_space.field.grid();
    Some(json!({
        "width": g.width(),
        "height": g.height(),
        "resolution": g.resolution(),
        "specks_removed": grid.free_space.specks.specks.len(),
        "traced_at": grid.free_space.clearance,
        "smoothing": grid.smoothing,
        "clearance_kept": grid.clearance,
        "robot_radius": scene.robot_radius.unwrap_or(0.0),
    }))
}

/// `conav map --json` of one map (without the timing fields): the build report, `compact`
/// and, for grid scenes, `occupancy`.
pub fn map_json(map: &ConformalMap, scene: &Scene) -> Value {
    let mut v = koebe_json(map.report());
    v["compact"] = compact_json(map);
    if let Some(grid) = grid_json(scene) {
        v["occupancy"] = grid;
    }
    v
}

/// `conav map --json` of an atlas: per chart its piece, centre, sweeps, accuracy, nodes,
/// aspect and crowding (min |T′| over its piece / |T′| at its centre) and its map's report;
/// the pieces that got no chart and why; the doors.
pub fn atlas_json(atlas: &Atlas) -> Value {
    let charts: Vec<Value> = atlas
        .charts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let r = &c.report;
            json!({
                "chart": i,
                "piece": c.piece,
                "center": [c.center.re, c.center.im],
                "termination": format!("{:?}", r.termination),
                "sweeps": r.sweeps,
                "best_change": finite_or_null(r.best_change),
                "nodes": r.nodes,
                "aspect": r.aspect,
                "crowding_estimate": finite_or_null(r.crowding_estimate),
                "crowding": finite_or_null(r.crowding),
                "clearance": r.clearance,
                "build_seconds": r.build_seconds,
                "map": koebe_json(c.map.report()),
            })
        })
        .collect();
    json!({
        "atlas": true,
        "converged": atlas.charts.iter().all(|c| c.map.report().converged()),
        "build_seconds": atlas.build_seconds,
        "pieces": atlas.decomposition.pieces.len(),
        "charts": charts,
        "not_built": atlas.failed.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
        "doors": atlas.decomposition.doors.iter().map(|d| json!({
            "pieces": [d.a, d.b],
            "midpoint": [d.midpoint.re, d.midpoint.im],
            "clearance": d.clearance,
        })).collect::<Vec<_>>(),
    })
}

/// A unicycle run's limits against the recorded v, ω, and its final heading (`null` for point
/// robots): `summary.json`'s `unicycle`.
pub fn unicycle_json(r: &RobotRun) -> Value {
    let (Some(u), Some(last)) = (r.robot.unicycle, r.record.poses.last()) else {
        return Value::Null;
    };
    let max = |f: fn(&crate::sim::PoseSample) -> f64| {
        r.record
            .poses
            .iter()
            .map(|p| f(p).abs())
            .fold(0.0, f64::max)
    };
    json!({
        "max_speed": u.max_speed,
        "max_turn_rate": u.max_turn_rate,
        "max_v": max(|p| p.v),
        "max_omega": max(|p| p.omega),
        "final_theta": last.theta,
        "final_heading": u.final_heading,
        "heading_error": u.final_heading.map(|h| crate::control::unicycle::wrap(last.theta - h).abs()),
    })
}

/// A point as `[x, y]`.
pub fn point_json(z: C64) -> Value {
    json!([z.re, z.im])
}

/// One robot's entry in the summary.json of `conav simulate` on an atlas scene (and in the
/// Python package's `AtlasRun.summary`): verdict, outcome, route, hand-overs and stages.
pub fn atlas_run_json(mission: &AtlasMission<'_>, r: &ChartedRun) -> Value {
    let s = &r.run.summary;
    json!({
        "robot": r.run.index,
        "model": r.run.robot.model.name(),
        "verdict": mission.verdict(r).to_string(),
        "start": point_json(s.start),
        "reached_goal": s.reached_goal,
        "stop": format!("{:?}", s.stop),
        "final_distance": s.final_distance,
        "final_speed": s.final_speed,
        "time": s.time,
        "steps": s.accepted_steps,
        "min_clearance": s.min_clearance,
        "closest_to_blocked": r.closest_to_blocked,
        "lyapunov_per_stage": s.lyapunov.non_increasing,
        "route": {
            "charts": r.route.charts(),
            "length": r.route.length,
            "local_goals": r.route.stages.iter().map(|st| point_json(st.goal)).collect::<Vec<_>>(),
        },
        "switches": r.handovers.iter().map(|h| json!({
            "t": h.t,
            "from": h.from,
            "to": h.to,
            "at": point_json(h.at),
            "local_goal": point_json(h.local_goal),
            "ball": h.ball,
        })).collect::<Vec<_>>(),
        "stages": r.stages.iter().map(|st| {
            let nav = mission.stage_navigation(st.chart, st.goal);
            json!({
                "chart": st.chart,
                "goal": point_json(st.goal),
                "t_start": st.t_start,
                "time": st.run.summary.time,
                "stop": format!("{:?}", st.run.summary.stop),
                "k": nav.and_then(|n| n.nav.sphere_function().exponent()),
                "critical_points_ok": nav.map(|n| n.critical.ok),
                "lyapunov_non_increasing": st.run.summary.lyapunov.non_increasing,
                "min_clearance": st.run.summary.min_clearance,
            })
        }).collect::<Vec<_>>(),
    })
}
