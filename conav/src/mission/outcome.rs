//! What a mission returns per robot: the full [`RunRecord`] and a [`RunSummary`] of the numbers
//! a report states (arrival, clearances, time, work, Lyapunov check).

use super::lyapunov::LyapunovCheck;
use crate::C64;
use crate::scene::RobotSpec;
use crate::sim::{RunRecord, StopReason};
use crate::transform::BoundaryRole;

/// The smallest clearance of a run from one boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryClearance {
    pub boundary: BoundaryRole,
    /// The smallest distance from this boundary over all accepted samples (workspace units).
    pub distance: f64,
}

/// The numbers that say whether a run did what the theory promises.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// The start position.
    pub start: C64,
    /// Stopped with [`StopReason::GoalReached`]: within the goal tolerance (and at rest, for a
    /// dynamic robot).
    pub reached_goal: bool,
    pub stop: StopReason,
    /// |x − x_d| at the end.
    pub final_distance: f64,
    /// |ẋ| at the end.
    pub final_speed: f64,
    /// Per boundary, outer first then obstacles in scene order.
    pub clearance: Vec<BoundaryClearance>,
    /// The smallest of [`Self::clearance`].
    pub min_clearance: f64,
    /// Simulated time at the end.
    pub time: f64,
    pub accepted_steps: usize,
    /// Steps rejected by the error test.
    pub rejected_steps: usize,
    /// Steps rejected by the safety test.
    pub unsafe_steps: usize,
    /// Map evaluations.
    pub evaluations: usize,
    pub lyapunov: LyapunovCheck,
}

impl RunSummary {
    /// Summarises `record`, checking its Lyapunov function with tolerance `lyapunov_rtol` · V(0).
    pub fn of(record: &RunRecord, lyapunov_rtol: f64) -> RunSummary {
        let clearance: Vec<BoundaryClearance> = record
            .min_clearance
            .iter()
            .enumerate()
            .map(|(i, &distance)| BoundaryClearance {
                boundary: if i == 0 {
                    BoundaryRole::Outer
                } else {
                    BoundaryRole::Obstacle(i - 1)
                },
                distance,
            })
            .collect();
        RunSummary {
            start: record.start.position,
            reached_goal: record.reached_goal(),
            stop: record.stop,
            final_distance: record.final_distance,
            final_speed: record.last().v.norm(),
            min_clearance: record.overall_min_clearance(),
            clearance,
            time: record.final_time,
            accepted_steps: record.accepted_steps,
            rejected_steps: record.rejected_steps,
            unsafe_steps: record.unsafe_steps,
            evaluations: record.evaluations,
            lyapunov: LyapunovCheck::of(&record.samples, lyapunov_rtol),
        }
    }

    /// Reached the goal, stayed clear of every boundary and V never increased: everything the
    /// controller guarantees.
    pub fn verified(&self) -> bool {
        self.reached_goal && self.min_clearance > 0.0 && self.lyapunov.non_increasing
    }
}

/// One robot of a mission: its scene entry, its run and the summary.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotRun {
    /// The position in the scene's `robots` list.
    pub index: usize,
    pub robot: RobotSpec,
    pub record: RunRecord,
    pub summary: RunSummary,
}
