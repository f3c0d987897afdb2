//! Figures of a map or a mission rendered in memory (SVG and PNG) for a staged output directory.

use anyhow::{Context, Result};
use conav::conformal::{ConformalMap, KoebeParams};
use conav::figures::{
    FigureSet, NavigationFigureParams, PolarGridParams, SweepParams, first_sweep, polar_grid,
    sphere_world_figure, workspace_figure, workspace_figure_on_grid,
};
use conav::mission::{Mission, RobotRun};
use conav::plot::Figure;
use conav::scene::Scene;

use crate::output::Staged;

fn name(prefix: &str, stem: &str) -> String {
    if prefix.is_empty() {
        stem.to_string()
    } else {
        format!("{prefix}-{stem}")
    }
}

/// `figure` as `file`.svg and `file`.png.
pub fn add_figure(staged: &mut Staged, file: &str, figure: &Figure) -> Result<()> {
    staged.add(
        format!("{file}.svg"),
        figure
            .to_svg_string()
            .with_context(|| format!("drawing {file}"))?,
    );
    staged.add(
        format!("{file}.png"),
        figure
            .to_png_bytes()
            .with_context(|| format!("drawing {file}"))?,
    );
    Ok(())
}

fn add_set(staged: &mut Staged, file: &str, set: &FigureSet) -> Result<()> {
    let panel = set.panel();
    staged.add(
        format!("{file}.svg"),
        panel
            .to_svg_string()
            .with_context(|| format!("drawing {file}"))?,
    );
    staged.add(
        format!("{file}.png"),
        panel
            .to_png_bytes()
            .with_context(|| format!("drawing {file}"))?,
    );
    Ok(())
}

/// The workspace figure (level sets of φ∘T, trajectories; the paper's Figs. 2 and 4; for grid
/// maps with the blocked cells) and the sphere-world figure (Fig. 3) of a mission.
pub fn add_mission_figures(
    staged: &mut Staged,
    mission: &Mission<'_>,
    runs: &[RobotRun],
    scene: &Scene,
    prefix: &str,
) -> Result<()> {
    let params = NavigationFigureParams::default();
    let nav = mission.navigation();
    // Grid maps: the real walls (to the grid's border) under the smoothed, grown boundaries.
    let workspace = match &scene.occupancy {
        Some(grid) => workspace_figure_on_grid(nav, runs, &params, grid.free_space.field.grid())?,
        None => workspace_figure(nav, runs, &params)?,
    };
    add_figure(staged, &name(prefix, "workspace"), &workspace)?;
    add_figure(
        staged,
        &name(prefix, "sphere-world"),
        &sphere_world_figure(nav, runs, &params)?,
    )?;
    Ok(())
}

/// The boundaries after each step of the first sweep (the paper's Fig. 1) and a polar grid
/// with its image; returns the map built on the way.
pub fn add_sweep_figures(
    staged: &mut Staged,
    scene: &Scene,
    params: &KoebeParams,
    prefix: &str,
) -> Result<ConformalMap> {
    let (map, sweep) = first_sweep(&scene.region, scene.center, params, &SweepParams::default())?;
    add_set(staged, &name(prefix, "first-sweep"), &sweep)?;
    add_set(
        staged,
        &name(prefix, "polar-grid"),
        &polar_grid(&map, &PolarGridParams::default())?,
    )?;
    Ok(map)
}
