//! The sphere-world figure (paper Fig. 3): the unit circle and the obstacle disks, level sets
//! of φ, the trajectories carried through T, and the markers at T(start) and T(goal); disks
//! labelled with their obstacle index, those too small to see circled.

use super::draw;
use super::error::FigureError;
use super::trajectory::mapped_trajectory;
use super::workspace::{NavigationFigureParams, figure, grid_size};
use crate::C64;
use crate::conformal::ConformalMap;
use crate::mission::RobotRun;
use crate::navigation::PulledBack;
use crate::plot::{Bounds, ContourStyle, Figure, ScalarGrid};
use crate::transform::Transformation;

/// The sphere-world figure of `nav` with the trajectories of `runs` mapped through T.
pub fn sphere_world_figure(
    nav: &PulledBack<'_, ConformalMap>,
    runs: &[RobotRun],
    params: &NavigationFigureParams,
) -> Result<Figure, FigureError> {
    let map = nav.map();
    let phi = nav.sphere_function();
    let bounds = Bounds::square(C64::new(0.0, 0.0), 1.06)?;
    let (nx, ny) = grid_size(&bounds, params.grid);
    let field = ScalarGrid::sample(&bounds, nx, ny, |w| {
        if phi.min_clearance(w).1 > 0.0 {
            phi.value(w)
        } else {
            f64::NAN
        }
    });
    let mut fig = figure(bounds, params).axis_labels("Re w", "Im w");
    draw::sphere_exterior(&mut fig);
    fig.contours(&field, &params.levels, ContourStyle::default());
    draw::sphere_obstacles(&mut fig, map.sphere_world());
    let carry = |points: &[C64]| mapped_trajectory(map, points);
    draw::runs(
        &mut fig,
        runs,
        &params.colors,
        map.region().diameter() / 2000.0,
        &carry,
        nav.goal_image().w,
    );
    draw::sphere_labels(&mut fig, map.sphere_world());
    fig.legend_entry(
        "level sets of φ (violet low → yellow high)",
        crate::plot::LegendKey::Line(super::workspace::contour_key(
            &params.levels,
            ContourStyle::default(),
        )),
    );
    Ok(fig)
}
