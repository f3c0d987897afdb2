//! Errors of a mission: bad settings, a goal the map rejects, and per-robot failures that name
//! the robot as the scene file does (`robots[2]`).

use crate::control::ControlError;
use crate::navigation::NavigationError;
use crate::sim::SimError;

/// Why a mission could not be set up or run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MissionError {
    /// The scene has no `[navigation]` table, so there is no goal.
    #[error("the scene has no [navigation] table: add one with `goal = [x, y]` to run robots")]
    NoNavigation,
    /// `navigation.k` is not a whole number the navigation function accepts.
    #[error(
        "navigation.k = {k} is not usable: the navigation function needs a whole number from 1 to {max}",
        max = crate::navigation::MAX_EXPONENT
    )]
    InvalidExponent { k: f64 },
    /// The navigation function could not be built for the goal (or the new goal).
    #[error("navigation function: {0}")]
    Navigation(#[from] NavigationError),
    /// A mission setting is invalid.
    #[error("mission parameter `{name}` = {value} is invalid: it must be {requirement}")]
    InvalidParams {
        name: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// The simulation settings are invalid (from the scene's `[simulation]` table or the params).
    #[error("simulation settings: {0}")]
    Simulation(SimError),
    /// One robot could not be set up or its run lost its guarantee.
    #[error("robots[{index}]: {error}")]
    Robot { index: usize, error: RobotError },
}

/// What went wrong with one robot.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RobotError {
    /// Its gain, mass, damping or speed is invalid for the controller.
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// Its run failed (start not inside, step-size underflow, left the workspace, …).
    #[error("simulation: {0}")]
    Sim(#[from] SimError),
    /// No route through the atlas's charts (a start or the goal outside every chart, no
    /// passage wide enough).
    #[error("route: {0}")]
    Route(crate::atlas::AtlasError),
}
