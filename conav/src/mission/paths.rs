//! How good a run's path is: its length against the shortest collision-free path on the same
//! free space (computed on a fine grid, [`crate::occupancy::shortest_path`]) and its arrival
//! time against shortest length / top speed.

use super::outcome::RobotRun;
use super::plan::Mission;
use crate::C64;
use crate::occupancy::shortest_path;
use crate::sim::RunRecord;

/// Default grid cell of the shortest-path yardstick, as a fraction of the workspace diameter
/// (1/800: 4 mm on the paper scenes, 2 cm on a 12 m × 10 m map).
pub const DEFAULT_SHORTEST_FRACTION: f64 = 1.0 / 800.0;

/// A run's path and time against the shortest path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathReport {
    /// Length of the run's polyline through its accepted samples.
    pub path_length: f64,
    /// Length of the shortest collision-free path from the start to the goal on the grid
    /// (an upper bound within a few cells of the true one); `None` if the grid found none.
    pub shortest: Option<f64>,
    /// `path_length / shortest`.
    pub length_ratio: Option<f64>,
    /// The top speed: the speed of a speed-normalised law, else the largest speed sampled.
    pub top_speed: f64,
    /// `shortest / top_speed`: the arrival time of a robot on the shortest path at top speed.
    pub ideal_time: Option<f64>,
    /// Arrival time / ideal time (`None` unless the robot arrived).
    pub time_ratio: Option<f64>,
    /// The grid cell used.
    pub resolution: f64,
}

/// The length of the polyline through a run's samples.
pub fn path_length(record: &RunRecord) -> f64 {
    record
        .samples
        .windows(2)
        .map(|w| (w[1].x - w[0].x).norm())
        .sum()
}

impl Mission<'_> {
    /// The shortest collision-free path length from `start` to the goal on a grid of cell
    /// `fraction` × the workspace diameter.
    pub fn shortest_length(&self, start: C64, fraction: f64) -> Option<f64> {
        let region = self.map().region();
        shortest_path(region, start, self.goal(), fraction * region.diameter()).map(|p| p.length)
    }

    /// The [`PathReport`] of `run` (one shortest-path search on a grid of cell
    /// [`DEFAULT_SHORTEST_FRACTION`] × diameter).
    pub fn path_report(&self, run: &RobotRun) -> PathReport {
        let fraction = DEFAULT_SHORTEST_FRACTION;
        let path_length = path_length(&run.record);
        let shortest = self.shortest_length(run.robot.start, fraction);
        let top_speed = run.robot.speed.unwrap_or_else(|| {
            run.record
                .samples
                .iter()
                .fold(0.0f64, |m, s| m.max(s.v.norm()))
        });
        let ideal_time = shortest.map(|l| l / top_speed);
        PathReport {
            path_length,
            shortest,
            length_ratio: shortest.map(|l| path_length / l),
            top_speed,
            ideal_time,
            time_ratio: ideal_time
                .filter(|_| run.summary.reached_goal)
                .map(|t| run.summary.time / t),
            resolution: fraction * self.map().region().diameter(),
        }
    }
}
