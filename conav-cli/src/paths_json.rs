//! The navigation function in use and each run's path quality, as summary.json values.

use conav::mission::{Mission, RobotRun};
use serde_json::{Value, json};

/// `"navigation"`: the function, its parameter, and for the harmonic one the harmonic measures
/// of the obstacles seen from the goal and the Green's function's boundary residual.
pub fn navigation(mission: &Mission<'_>) -> Value {
    let f = mission.navigation().sphere_function();
    match f.harmonic() {
        Some(h) => json!({
            "function": f.kind().name(),
            "harmonic_measures": h.harmonic_measures(),
            "green_residual": h.residual(),
            "green_terms": h.terms(),
        }),
        None => json!({ "function": f.kind().name(), "k": f.exponent() }),
    }
}

/// `"law"` and `"path"` of one run: path length vs the shortest path, time vs shortest / speed.
pub fn run(mission: &Mission<'_>, run: &RobotRun) -> Value {
    let p = mission.path_report(run);
    json!({
        "law": if run.robot.speed.is_some() { "normalised" } else { "gradient" },
        "length": p.path_length,
        "shortest": p.shortest,
        "length_ratio": p.length_ratio,
        "top_speed": p.top_speed,
        "ideal_time": p.ideal_time,
        "time_ratio": p.time_ratio,
        "grid_resolution": p.resolution,
    })
}
