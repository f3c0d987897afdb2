//! One stage of a robot's route through an atlas: its law and its hand-over rule, the single
//! copy used by the simulated run ([`super::AtlasMission`]) and the real-time controller
//! ([`super::AtlasController`]), so both drive a robot alike.
//!
//! ```text
//! stage i < n (ends in a hand-over):  slow-down radius ρ_i (the switching ball's), speed floor
//!                                     HANDOVER_SPEED_FLOOR (full speed however flat φ_i is)
//! stage n (the real goal):            slow-down radius slowdown_fraction × chart diameter
//! hand-over from stage i to i + 1:    |x − g_i| < ρ_i (the open switching ball), i < n
//! ```

use super::atlas::HANDOVER_SPEED_FLOOR;
use super::plan::controller_with_floor;
use crate::C64;
use crate::atlas::{Atlas, Route};
use crate::control::{ControlError, RobotModel};
use crate::scene::RobotSpec;

/// Whether a robot at `x` on stage `stage` of `route` hands over to the next stage: the stage
/// is not the last and `x` lies in its (open) switching ball.
///
/// # Panics
/// If `stage` is out of range.
#[inline]
pub fn hands_over(route: &Route, stage: usize, x: C64) -> bool {
    let s = &route.stages[stage];
    stage + 1 < route.stages.len() && (x - s.goal).norm() < s.ball
}

/// The law `robot` follows on stage `stage` of `route` through `atlas` (the module doc's
/// settings; `slowdown_fraction` as [`super::MissionParams::slowdown_fraction`]).
///
/// # Panics
/// If `stage` is out of range.
pub fn stage_model(
    atlas: &Atlas,
    route: &Route,
    stage: usize,
    robot: &RobotSpec,
    slowdown_fraction: f64,
) -> Result<RobotModel, ControlError> {
    let s = &route.stages[stage];
    let last = stage + 1 == route.stages.len();
    let slowdown = if last {
        slowdown_fraction * atlas.charts[s.chart].region().diameter()
    } else {
        s.ball
    };
    // Stages that end in a hand-over: full speed along −∇φ̃/|∇φ̃| down to a floor far below
    // any gradient met (a chart's function can be very flat near its doors).
    let floor = (!last).then_some(HANDOVER_SPEED_FLOOR);
    controller_with_floor(robot, slowdown, floor)
}
