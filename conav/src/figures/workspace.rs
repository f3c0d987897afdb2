//! The workspace figure (paper Figs. 2 and 4): the exterior shaded, level sets of φ∘T, the
//! obstacles filled, every robot's trajectory in its own colour, start and goal markers.
//!
//! φ∘T is sampled on a grid over the workspace's bounding box with NaN outside the workspace
//! (by `locate`), so level sets end at the boundaries instead of running along them. Obstacles
//! are labelled with their index as reports name them (`obstacles[4]`); the legend, below the
//! plot, says what the contours are. [`workspace_figure_on_grid`] also draws a grid map's
//! occupied cells, over the grid's whole extent (the outer walls sit at its border).

use super::draw;
use super::error::FigureError;
use super::levels::{DEFAULT_LEVEL_COUNT, navigation_levels};
use crate::C64;
use crate::conformal::ConformalMap;
use crate::mission::RobotRun;
use crate::navigation::PulledBack;
use crate::occupancy::OccupancyGrid;
use crate::plot::{
    Bounds, Color, ContourStyle, Figure, LegendKey, LegendPosition, ScalarGrid, Stroke,
};
use crate::transform::{Location, Transformation};

/// Settings of the workspace and sphere-world figures.
#[derive(Clone, Debug, PartialEq)]
pub struct NavigationFigureParams {
    /// Figure width in pixels. Default 640.
    pub width_px: u32,
    /// Grid nodes along the longer side of the sampled rectangle. Default 400.
    pub grid: usize,
    /// Contour levels of φ. Default [`navigation_levels`]`(`[`DEFAULT_LEVEL_COUNT`]`)`.
    pub levels: Vec<f64>,
    /// Where the legend goes. Default [`LegendPosition::Below`]: outside the axes, covering
    /// nothing.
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
            legend: LegendPosition::Below,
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
    build(nav, runs, params, None)
}

/// [`workspace_figure`] for a workspace traced from `grid`: the figure spans the grid's whole
/// extent and shows its occupied and unknown cells under the obstacle labels and trajectories.
pub fn workspace_figure_on_grid(
    nav: &PulledBack<'_, ConformalMap>,
    runs: &[RobotRun],
    params: &NavigationFigureParams,
    grid: &OccupancyGrid,
) -> Result<Figure, FigureError> {
    build(nav, runs, params, Some(grid))
}

fn build(
    nav: &PulledBack<'_, ConformalMap>,
    runs: &[RobotRun],
    params: &NavigationFigureParams,
    grid: Option<&OccupancyGrid>,
) -> Result<Figure, FigureError> {
    let map = nav.map();
    let region = map.region();
    let bb = region.bounding_box();
    let (mut lo, mut hi) = (bb.min, bb.max);
    if let Some(grid) = grid {
        let (a, b) = super::cells::known_extent(grid);
        for c in [a, b] {
            lo = C64::new(lo.re.min(c.re), lo.im.min(c.im));
            hi = C64::new(hi.re.max(c.re), hi.im.max(c.im));
        }
    }
    let size = hi - lo;
    let pad = 0.03 * size.re.max(size.im);
    let bounds = Bounds::new(lo - C64::new(pad, pad), hi + C64::new(pad, pad))?;
    let (nx, ny) = grid_size(&bounds, params.grid);
    let phi = nav.sphere_function();
    let field = ScalarGrid::sample(&bounds, nx, ny, |z| match map.locate(z) {
        Location::Inside => phi.value(map.eval_unchecked(z).w),
        _ => f64::NAN,
    });
    let mut fig = figure(bounds, params);
    draw::workspace_exterior(&mut fig, region);
    let style = ContourStyle::default();
    fig.contours(&field, &params.levels, style);
    draw::workspace_obstacles(&mut fig, region);
    if let Some(grid) = grid {
        super::cells::blocked_cells(&mut fig, grid);
    }
    for i in 0..region.obstacle_count() {
        draw::obstacle_label(&mut fig, region.interior_point(i), i);
    }
    let identity = |points: &[C64]| points.to_vec();
    draw::runs(
        &mut fig,
        runs,
        &params.colors,
        region.diameter() / 500.0,
        &identity,
        nav.goal(),
    );
    fig.legend_entry(
        "level sets of φ∘T (violet low → yellow high)",
        LegendKey::Line(contour_key(&params.levels, style)),
    );
    Ok(fig)
}

/// The legend key of the contours: the colour of the middle level.
pub(crate) fn contour_key(levels: &[f64], style: ContourStyle) -> Stroke {
    let finite: Vec<f64> = levels.iter().copied().filter(|l| l.is_finite()).collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &l| {
            (a.min(l), b.max(l))
        });
    let mid = finite.get(finite.len() / 2).copied().unwrap_or(0.5);
    Stroke::new(style.colors.color(mid, lo, hi), style.width.max(1.0))
}
