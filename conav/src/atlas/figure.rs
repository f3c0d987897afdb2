//! The figure of an atlas: the map's walls, every chart's outline (one colour per chart, its
//! number at its centre), the doors, and runs with their switching balls and hand-overs.

use super::build::Atlas;
use super::route::Route;
use super::run::AtlasRun;
use crate::C64;
use crate::plot::{
    Bounds, Color, ContourStyle, Figure, LevelColors, Marker, MarkerStyle, Placement, PlotError,
    ScalarGrid, Stroke, TextStyle, palette,
};
use std::f64::consts::TAU;

/// Samples per chart boundary in the figure.
const OUTLINE_POINTS: usize = 720;

/// The atlas on its map, with `runs` (each with its route) drawn over it.
pub fn atlas_figure(
    atlas: &Atlas,
    runs: &[(&Route, &AtlasRun)],
    width_px: u32,
) -> Result<Figure, PlotError> {
    let grid = &atlas.grid;
    // The known cells only: a SLAM map's image is mostly unknown space around the building.
    let (lo, hi) = crate::figures::cells::known_extent(grid);
    let bounds = Bounds::around([lo, hi], grid.resolution())?;
    let mut fig = Figure::new(bounds, width_px).title(format!(
        "atlas: {} charts, {} doors",
        atlas.charts.len(),
        atlas.decomposition.doors.len()
    ));
    // Walls: the 1/2 level of the blocked indicator, sampled at the cell size.
    let cells = |x: f64| (x / grid.resolution()).ceil() as usize;
    let walls = ScalarGrid::sample(
        &bounds,
        cells(bounds.width()).min(2000),
        cells(bounds.height()).min(2000),
        |z| match grid.cell_at(z) {
            Some(c) if !grid.cell(c).is_blocked() => 0.0,
            _ => 1.0,
        },
    );
    fig.contours(
        &walls,
        &[0.5],
        ContourStyle::new(0.8, LevelColors::Uniform(Color::BLACK)),
    );
    for (i, chart) in atlas.charts.iter().enumerate() {
        let region = chart.region();
        for role in region.roles() {
            let curve = region.boundary(role);
            let points: Vec<C64> = (0..OUTLINE_POINTS)
                .map(|j| curve.point(TAU * j as f64 / OUTLINE_POINTS as f64))
                .collect();
            fig.closed_curve(&points, Stroke::new(palette(i), 1.3));
        }
        fig.label(
            chart.center,
            format!("{i}"),
            TextStyle::new(palette(i), 13.0, Placement::Center),
        );
    }
    for door in &atlas.decomposition.doors {
        fig.marker(
            door.midpoint,
            Marker::Cross,
            MarkerStyle::new(Color::DARK_GREY, 7.0),
        );
    }
    for (k, (route, run)) in runs.iter().enumerate() {
        let path: Vec<C64> = run.samples.iter().map(|s| s.z).collect();
        fig.polyline(&path, Stroke::new(Color::BLACK, 1.6));
        for stage in &route.stages[..route.stages.len() - 1] {
            let ball: Vec<C64> = (0..64)
                .map(|j| stage.goal + C64::from_polar(stage.ball, TAU * j as f64 / 64.0))
                .collect();
            fig.closed_curve(&ball, Stroke::new(palette(stage.chart), 1.0));
        }
        for s in &run.switches {
            fig.marker(s.at, Marker::Disk, MarkerStyle::new(palette(s.to), 5.0));
        }
        fig.marker(
            route.start,
            Marker::Circle,
            MarkerStyle::new(Color::BLACK, 9.0),
        );
        if k == 0 {
            fig.marker(
                route.goal,
                Marker::Star,
                MarkerStyle::new(Color::BLACK, 12.0),
            );
        }
    }
    Ok(fig)
}
