//! A polar grid around the map centre z_c in the workspace and its image under T in the sphere
//! world: circles |z − z_c| = r and rays arg(z − z_c) = θ, densely sampled and clipped to the
//! free space (crossings located by bisection on `locate`), so the image shows how T bends a
//! grid: circles stay orthogonal to rays (T is conformal) and T(z_c) = 0.

use super::draw;
use super::error::FigureError;
use super::set::FigureSet;
use crate::C64;
use crate::conformal::ConformalMap;
use crate::plot::{Bounds, Color, Figure, Marker, MarkerStyle, Stroke, palette};
use crate::transform::{BoundaryRole, Location, Transformation};
use std::f64::consts::TAU;

/// Settings of the polar-grid panel.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarGridParams {
    /// Circles at radii R·j/n, j = 1..=n, R the farthest distance from z_c to the outer
    /// boundary. Default 12.
    pub circles: usize,
    /// Rays at angles 2πj/n. Default 24.
    pub rays: usize,
    /// Sample spacing along circles and rays, as a fraction of the workspace diameter.
    /// Default 1/1500.
    pub spacing: f64,
    /// Width of each figure in pixels. Default 480.
    pub width_px: u32,
    /// Title above the panel. Default "Polar grid around the map centre (where T = 0) and its image under T".
    pub title: Option<String>,
}

impl Default for PolarGridParams {
    fn default() -> Self {
        PolarGridParams {
            circles: 12,
            rays: 24,
            spacing: 1.0 / 1500.0,
            width_px: 480,
            title: Some(
                "Polar grid around the map centre (where T = 0) and its image under T".to_string(),
            ),
        }
    }
}

/// Bisection steps locating a crossing of the boundary (2⁻⁴⁰ of a sample spacing).
const BISECTIONS: usize = 40;

/// The workspace panel and the sphere-world panel of the polar grid of `map`.
pub fn polar_grid(map: &ConformalMap, params: &PolarGridParams) -> Result<FigureSet, FigureError> {
    let region = map.region();
    let zc = map.report().center;
    let outer = draw::boundary_points(region, BoundaryRole::Outer);
    let reach = outer.iter().map(|p| (p - zc).norm()).fold(0.0, f64::max);
    let h = params.spacing * region.diameter();
    let inside = |z: C64| map.locate(z) == Location::Inside;

    let circles: Vec<Vec<C64>> = (1..=params.circles)
        .map(|j| {
            let r = reach * j as f64 / params.circles as f64;
            let n = ((TAU * r / h).ceil() as usize).max(16);
            let points: Vec<C64> = (0..=n)
                .map(|k| zc + C64::from_polar(r, TAU * k as f64 / n as f64))
                .collect();
            clip(&points, &inside)
        })
        .collect();
    let rays: Vec<Vec<C64>> = (0..params.rays)
        .map(|j| {
            let dir = C64::from_polar(1.0, TAU * j as f64 / params.rays as f64);
            let n = ((reach / h).ceil() as usize).max(16);
            let points: Vec<C64> = (0..=n)
                .map(|k| zc + dir * (reach * k as f64 / n as f64))
                .collect();
            clip(&points, &inside)
        })
        .collect();
    let image = |lines: &[Vec<C64>]| -> Vec<Vec<C64>> {
        lines
            .iter()
            .map(|line| super::trajectory::mapped_trajectory(map, line))
            .collect()
    };
    let (circle_stroke, ray_stroke) = (Stroke::new(palette(0), 0.9), Stroke::new(palette(1), 0.9));
    let center_style = MarkerStyle::new(Color::BLACK, 6.0);

    let bb = region.bounding_box();
    let pad = 0.03 * bb.size().re.max(bb.size().im);
    let bounds = Bounds::new(bb.min - C64::new(pad, pad), bb.max + C64::new(pad, pad))?;
    let mut workspace = Figure::new(bounds, params.width_px).title("workspace");
    draw::workspace_exterior(&mut workspace, region);
    draw_lines(&mut workspace, &circles, circle_stroke, &rays, ray_stroke);
    draw::workspace_obstacles(&mut workspace, region);
    workspace.marker(zc, Marker::Disk, center_style);

    let mut sphere = Figure::new(Bounds::square(C64::new(0.0, 0.0), 1.06)?, params.width_px)
        .title("sphere world")
        .axis_labels("Re w", "Im w");
    draw::sphere_exterior(&mut sphere);
    draw_lines(
        &mut sphere,
        &image(&circles),
        circle_stroke,
        &image(&rays),
        ray_stroke,
    );
    draw::sphere_obstacles(&mut sphere, map.sphere_world());
    sphere.marker(C64::new(0.0, 0.0), Marker::Disk, center_style);

    Ok(FigureSet {
        figures: vec![workspace, sphere],
        columns: 2,
        title: params.title.clone(),
    })
}

fn draw_lines(fig: &mut Figure, circles: &[Vec<C64>], cs: Stroke, rays: &[Vec<C64>], rs: Stroke) {
    for line in circles {
        fig.polyline(line, cs);
    }
    for line in rays {
        fig.polyline(line, rs);
    }
}

/// The parts of the sampled curve `points` inside the free space, separated by NaN, each part
/// extended to the boundary crossing (by bisection between the last point inside and the
/// first outside).
fn clip(points: &[C64], inside: &dyn Fn(C64) -> bool) -> Vec<C64> {
    let nan = C64::new(f64::NAN, f64::NAN);
    let crossing = |mut a: C64, mut b: C64| {
        // a inside, b not: keep a inside.
        for _ in 0..BISECTIONS {
            let m = 0.5 * (a + b);
            if inside(m) {
                a = m;
            } else {
                b = m;
            }
        }
        a
    };
    let flags: Vec<bool> = points.iter().map(|&z| inside(z)).collect();
    let mut out = Vec::with_capacity(points.len());
    for (k, (&z, &ok)) in points.iter().zip(&flags).enumerate() {
        if k > 0 && ok != flags[k - 1] {
            if ok {
                out.push(nan);
                out.push(crossing(z, points[k - 1]));
            } else {
                out.push(crossing(points[k - 1], z));
            }
        }
        if ok {
            out.push(z);
        }
    }
    out
}
