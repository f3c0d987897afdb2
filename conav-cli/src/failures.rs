//! Loud failures: robots that did not reach the goal and failed critical-point checks, told on
//! stderr with what to change, and the exit status they lead to.

use conav::mission::Ending;
use conav::navigation::CriticalPointReport;
use conav::scene::Scene;
use serde_json::{Value, json};

use crate::simulate_cmd::{Outcome, robot_label};

/// Exit status of a run in which some robot did not reach its goal (every output is written).
pub const EXIT_NOT_ARRIVED: u8 = 3;

/// How a command that ran to the end went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Everything asked for was done (every robot arrived).
    Done,
    /// The outputs are written, but some robot did not reach its goal.
    NotAllArrived,
}

impl Status {
    pub fn and(self, other: Status) -> Status {
        if self == Status::Done { other } else { self }
    }
}

/// Prints to stderr the critical-point warning (if the check failed) and, per robot that did
/// not arrive, how its run ended and what to change; `name` prefixes every line (the scene
/// file). Returns whether every robot arrived.
pub fn tell(name: &str, scene: &Scene, outcome: &Outcome<'_>) -> Status {
    if !outcome.report.ok {
        eprintln!(
            "warning: {name}: {}",
            critical_warning(&outcome.report, outcome)
        );
    }
    let k = outcome.report.exponent;
    let mut missed = 0;
    for (run, verdict) in outcome.runs.iter().zip(&outcome.verdicts) {
        if verdict.arrived() {
            continue;
        }
        missed += 1;
        eprintln!(
            "{name}: robots[{}] ({}) did not reach the goal: it {verdict}",
            run.index,
            robot_label(&run.robot)
        );
        let advice = verdict.advice(&run.robot, k, outcome.passing_k);
        if !advice.is_empty() {
            eprintln!("  what to change: {advice}");
        }
    }
    if missed == 0 {
        return Status::Done;
    }
    eprintln!(
        "{name}: {missed} of {} robots did not reach the goal (exit status {EXIT_NOT_ARRIVED}; \
         every output was written)",
        scene.robots.len()
    );
    Status::NotAllArrived
}

/// "the critical-point check … failed: spurious minima at …; raise k …".
fn critical_warning(report: &CriticalPointReport, outcome: &Outcome<'_>) -> String {
    let map = outcome.mission.map();
    let spurious: Vec<String> = report
        .spurious_minima()
        .map(|p| {
            let z = map
                .eval_inverse(p.w)
                .map(|v| format!(", x = ({:.4}, {:.4}) in the workspace", v.z.re, v.z.im))
                .unwrap_or_default();
            format!("T(x) = ({:.4}, {:.4}){z}", p.w.re, p.w.im)
        })
        .collect();
    let harmonic = outcome
        .mission
        .navigation()
        .sphere_function()
        .harmonic()
        .is_some();
    if harmonic {
        // φ_H has exactly one minimum and one saddle per obstacle by theory (the maximum
        // principle); a count that differs is the numerical search's, not the function's.
        return format!(
            "the critical-point search on the harmonic navigation function found {} minima, {} \
             saddles, {} maxima and {} degenerate points for {} obstacles, where theory gives \
             exactly one minimum and one saddle per obstacle: two critical points closer than \
             the search resolution, or one it missed; the runs do not depend on it",
            report.minima.len(),
            report.saddles.len(),
            report.maxima.len(),
            report.degenerate.len(),
            outcome.mission.map().region().obstacle_count()
        );
    }
    let mut text = format!(
        "the critical-point check of the navigation function (k = {}) failed: ",
        report.exponent
    );
    if spurious.is_empty() {
        text += &format!(
            "no spurious minima were found, but {} maxima, {} degenerate points and {} saddles \
             for {} obstacles do not add up to a navigation function",
            report.maxima.len(),
            report.degenerate.len(),
            report.saddles.len(),
            outcome.mission.map().region().obstacle_count()
        );
    } else {
        text += &format!(
            "spurious minima (local minima other than the goal, {} found) at {}",
            spurious.len(),
            spurious.join("; ")
        );
    }
    match outcome.passing_k {
        Some(k) => text += &format!("; raise `k` in [navigation]: k = {k} passes the check"),
        None => text += "; raise `k` in [navigation] (no larger k tried passed the check)",
    }
    text
}

/// The verdict of a run for summary.json: `{"ending": …, "text": …, "advice": …}`.
pub fn verdict_json(outcome: &Outcome<'_>, index: usize) -> Value {
    let verdict = &outcome.verdicts[index];
    let run = &outcome.runs[index];
    let kind = match verdict.ending {
        Ending::Arrived => "arrived",
        Ending::TimeLimit => "time_limit",
        Ending::FlatField => "flat_field",
        Ending::Saddle { .. } => "saddle",
        Ending::SpuriousMinimum { .. } => "spurious_minimum",
        Ending::StepLimit => "step_limit",
        Ending::Cancelled => "cancelled",
    };
    json!({
        "ending": kind,
        "text": verdict.to_string(),
        "advice": verdict.advice(&run.robot, outcome.report.exponent, outcome.passing_k),
        "grad": if verdict.grad.is_finite() { json!(verdict.grad) } else { Value::Null },
    })
}
