//! The workspace figure (paper Figs. 2 and 4): the exterior shaded, level sets of φ∘T, the
//! obstacles filled, every robot's trajectory in its own colour, start and goal markers.
//!
//! φ∘T is sampled on a grid over the workspace's bounding box with NaN outside the workspace
//! (by `locate`), so level sets end at the boundaries instead of running along them.

use super::draw;
use super::error::FigureError;
use super::levels::{DEFAULT_LEVEL_COUNT, navigation_levels};
use crate::C64;
use crate::conformal::ConformalMap;
use crate::mission::RobotRun;
use crate::navigation::PulledBack;
use crate::plot::{Bounds, Color, ContourStyle, Figure, LegendPosition, ScalarGrid};
use crate::transform::{BoundaryRole, Location, Transformation};

/// Settings of the workspace and sphere-world figures.
#[derive(Clone, Debug, PartialEq)]
pub struct NavigationFigureParams {
    /// Figure width in pixels. Default 640.
    pub width_px: u32,
    /// Grid nodes along the longer side of the sampled rectangle. Default 400.
    pub grid: usize,
    /// Contour levels of φ. Default [`navigation_levels`]`(`[`DEFAULT_LEVEL_COUNT`]`)`.
    pub levels: Vec<f64>,
    /// Legend corner. Default upper right (outside the elliptical workspaces of the paper).
    pub legend: LegendPosition,
    /// Title above the plot; `None`: no title.
    pub title: Option<String>,
    /// Trajectory colours by robot; robots beyond the list use the palette. Default empty.
    pub colors: Vec<Color>,
}

impl Default for NavigationFigureParams {
    fn default() -> Self {
        NavigationFigureParams {
            width_px: 640,
            grid: 400,
            levels: navigation_levels(DEFAULT_LEVEL_COUNT),
            legend: LegendPosition::UpperRight,
            title: None,
            colors: Vec::new(),
        }
    }
}

impl NavigationFigureParams {
    /// The same settings with a title.
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }
}

/// Grid nodes (nx, ny) with `longer` nodes along the longer side and about square cells.
pub(crate) fn grid_size(bounds: &Bounds, longer: usize) -> (usize, usize) {
    let longer = longer.max(2);
    let (w, h) = (bounds.width(), bounds.height());
    let shorter = |a: f64, b: f64| ((longer as f64 * a / b).round() as usize).max(2);
    if w >= h {
        (longer, shorter(h, w))
    } else {
        (shorter(w, h), longer)
    }
}

pub(crate) fn figure(bounds: Bounds, params: &NavigationFigureParams) -> Figure {
    let fig = Figure::new(bounds, params.width_px).legend_position(params.legend);
    match &params.title {
        Some(title) => fig.title(title.clone()),
        None => fig,
    }
}

/// The workspace figure of `nav` with the trajectories of `runs` (one polyline each).
pub fn workspace_figure(
    nav: &PulledBack<'_, ConformalMap>,
    runs: &[RobotRun],
    params: &NavigationFigureParams,
) -> Result<Figure, FigureError> {
    let map = nav.map();
    let region = map.region();
    let bb = region.bounding_box();
    let pad = 0.03 * bb.size().re.max(bb.size().im);
    // A workspace that fills its bounding box (rooms, grid maps) gets headroom for the legend,
    // which would otherwise cover part of it; ellipses leave the corners free.
    let corner = bb.max - 0.1 * bb.size();
    let headroom = match (params.legend, region.locate(corner)) {
        (
            LegendPosition::UpperRight | LegendPosition::UpperLeft,
            Location::Inside | Location::Outside(BoundaryRole::Obstacle(_)),
        ) => {
            // The plot area is about 85 % of the figure's width.
            let per_px = (bb.size().re + 2.0 * pad) / (0.85 * f64::from(params.width_px));
            Figure::legend_height_px(runs.len() + 2) * per_px
        }
        _ => 0.0,
    };
    let bounds = Bounds::new(
        bb.min - C64::new(pad, pad),
        bb.max + C64::new(pad, pad + headroom),
    )?;
    let (nx, ny) = grid_size(&bounds, params.grid);
    let phi = nav.sphere_function();
    let field = ScalarGrid::sample(&bounds, nx, ny, |z| match map.locate(z) {
        Location::Inside => phi.value(map.eval_unchecked(z).w),
        _ => f64::NAN,
    });
    let mut fig = figure(bounds, params);
    draw::workspace_exterior(&mut fig, region);
    fig.contours(&field, &params.levels, ContourStyle::default());
    draw::workspace_obstacles(&mut fig, region);
    let identity = |points: &[C64]| points.to_vec();
    draw::runs(
        &mut fig,
        runs,
        &params.colors,
        region.diameter() / 500.0,
        &identity,
        nav.goal(),
    );
    Ok(fig)
}
