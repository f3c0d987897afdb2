//! `[workspace] occupancy_map = "map.yaml"`: a scene on a map_server grid map. The map is read
//! ([`super::load_occupancy_map`]), its free space around the goal, the starts and the map
//! centre is traced for the robot radius and smoothed into boundaries
//! ([`crate::occupancy::grid_workspace`]), and those become the scene's [`Region`].

use super::error::SceneProblem;
use super::spec::{AtlasName, OpenBorderName, WorkspaceTable};
use crate::C64;
use crate::geometry::Region;
use crate::occupancy::{
    DEFAULT_SMOOTHING_CELLS, FreeSpaceParams, GridParams, GridWorkspace, OccupancyError,
    OccupancyGrid, OpenBorder, grid_workspace,
};
use std::path::Path;

/// Doublings of the default smoothing tried for a grid scene's one region when an atlas may
/// cover the map (see [`grid_region_of`]).
pub const WIDER_SMOOTHING_STEPS: usize = 3;

/// The region of the grid map at `map` for a robot of radius `robot_radius` (0: a point),
/// holding every named seed point.
pub(crate) fn grid_region(
    map: &Path,
    workspace: &WorkspaceTable,
    robot_radius: f64,
    seeds: &[(String, C64)],
) -> Result<(Region, GridWorkspace, OccupancyGrid), SceneProblem> {
    let grid = super::load_occupancy_map(map).map_err(SceneProblem::OccupancyFile)?;
    let (region, space) = grid_region_of(
        &grid,
        &map.display().to_string(),
        workspace,
        robot_radius,
        seeds,
    )?;
    Ok((region, space, grid))
}

/// [`grid_region`] for a grid already in memory, named `map` in messages.
pub(crate) fn grid_region_of(
    grid: &OccupancyGrid,
    map: &str,
    workspace: &WorkspaceTable,
    robot_radius: f64,
    seeds: &[(String, C64)],
) -> Result<(Region, GridWorkspace), SceneProblem> {
    let mut params = grid_params(workspace)?;
    let describe = |error| SceneProblem::Occupancy {
        map: map.to_string(),
        error,
    };
    // A large map whose contours need more Fourier terms than the engine resolves at the
    // default smoothing: with an atlas (each chart traces its own piece, much shorter
    // contours) this one region only checks the seeds, so it is traced wider, as many times
    // as needed up to WIDER_SMOOTHING_STEPS doublings. A smoothing the scene sets is kept.
    let widen = workspace.smoothing.is_none() && !matches!(workspace.atlas, Some(AtlasName::Off));
    let mut traced = grid_workspace(grid, robot_radius, seeds, &params);
    for _ in 0..WIDER_SMOOTHING_STEPS {
        match &traced {
            Err(OccupancyError::Smoothing { .. }) if widen => {}
            _ => break,
        }
        let used = params
            .smoothing
            .unwrap_or(DEFAULT_SMOOTHING_CELLS * grid.resolution());
        params.smoothing = Some(2.0 * used);
        traced = grid_workspace(grid, robot_radius, seeds, &params);
    }
    let space = traced.map_err(describe)?;
    let region = space
        .region("occupancy contour")
        .map_err(SceneProblem::Geometry)?;
    Ok((region, space))
}

/// The tracing options a scene's `[workspace]` sets for a grid map.
pub(crate) fn grid_params(workspace: &WorkspaceTable) -> Result<GridParams, SceneProblem> {
    let mut params = GridParams {
        smoothing: workspace.smoothing,
        free_space: FreeSpaceParams::default(),
    };
    params.free_space.open_border = match workspace.open_border {
        None | Some(OpenBorderName::Unknown) => OpenBorder::Unknown,
        Some(OpenBorderName::Refuse) => OpenBorder::Refuse,
    };
    if let Some(cells) = workspace.min_speck_cells {
        params.free_space.min_speck_cells =
            usize::try_from(cells).map_err(|_| SceneProblem::OutOfRange {
                field: "workspace.min_speck_cells".to_string(),
                value: cells as f64,
                expected: "must be ≥ 0",
            })?;
    }
    Ok(params)
}
