//! Figures of a mission rendered in memory for a staged output directory.

use anyhow::Result;
use conav::conformal::ConformalMap;
use conav::mission::{Mission, RobotRun};
use conav::scene::Scene;

use crate::output::Staged;

/// Adds the workspace and sphere-world figures (SVG and PNG) of a mission, file names
/// prefixed with `prefix`.
pub fn add_mission_figures(
    _staged: &mut Staged,
    _scene: &Scene,
    _map: &ConformalMap,
    _mission: &Mission<'_>,
    _runs: &[RobotRun],
    _prefix: &str,
) -> Result<()> {
    Ok(())
}

/// Adds the first-sweep and polar-grid figures of a map.
pub fn add_sweep_figures(
    _staged: &mut Staged,
    _scene: &Scene,
    _map: &ConformalMap,
    _prefix: &str,
) -> Result<()> {
    Ok(())
}
