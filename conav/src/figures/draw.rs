//! Pieces every figure shares: boundaries sampled densely, the sphere world's circles, robot
//! trajectories with start and goal markers, and legend texts.

use super::trajectory::densify;
use crate::C64;
use crate::geometry::Region;
use crate::mission::RobotRun;
use crate::plot::{
    Color, Figure, Fill, LegendKey, Marker, MarkerStyle, Placement, Stroke, TextStyle, palette,
};
use crate::scene::{RobotModel, RobotSpec};
use crate::transform::{BoundaryRole, SphereWorld};
use std::f64::consts::TAU;

/// Most points used to draw one boundary (the plot simplifies below a pixel anyway).
const MAX_BOUNDARY_POINTS: usize = 8192;
/// Points on a drawn circle.
pub(crate) const CIRCLE_POINTS: usize = 720;

/// The goal marker: a gold star.
pub(crate) const GOAL_STYLE: MarkerStyle = MarkerStyle::new(Color::rgb(0xff, 0xc4, 0x00), 13.0);
/// Size of start markers.
const START_SIZE: f64 = 8.0;

/// The boundary in `role` at as many equispaced parameter values as resolve it.
pub(crate) fn boundary_points(region: &Region, role: BoundaryRole) -> Vec<C64> {
    let n = region.shape(role).sample_count().min(MAX_BOUNDARY_POINTS);
    let curve = region.boundary(role);
    (0..n)
        .map(|j| curve.point(TAU * j as f64 / n as f64))
        .collect()
}

/// The outer boundary with its exterior shaded (draw first).
pub(crate) fn workspace_exterior(fig: &mut Figure, region: &Region) {
    fig.fill_outside(
        &boundary_points(region, BoundaryRole::Outer),
        Fill::EXTERIOR,
    );
}

/// Every obstacle filled (draw over the level sets).
pub(crate) fn workspace_obstacles(fig: &mut Figure, region: &Region) {
    for i in 0..region.obstacle_count() {
        fig.filled_closed_curve(
            &boundary_points(region, BoundaryRole::Obstacle(i)),
            Fill::OBSTACLE,
        );
    }
}

/// Size of the obstacle labels.
const LABEL_SIZE: f64 = 8.5;

/// Writes `obstacles[i]` centred at `at` (a point inside obstacle i) in black on a
/// translucent white box, readable over light obstacles and dark grid cells alike.
pub(crate) fn obstacle_label(fig: &mut Figure, at: C64, i: usize) {
    let text = format!("obstacles[{i}]");
    let per_px = 1.0 / pixels_per_unit(fig);
    let half = C64::new(
        0.5 * (crate::plot::font::text_width(&text, LABEL_SIZE) + 4.0),
        0.65 * LABEL_SIZE,
    ) * per_px;
    let corners = [
        at - half,
        at + C64::new(half.re, -half.im),
        at + half,
        at + C64::new(-half.re, half.im),
    ];
    fig.filled_closed_curve(&corners, Fill::solid(Color::WHITE.with_alpha(0.75)));
    fig.label(
        at,
        text,
        TextStyle::new(Color::BLACK, LABEL_SIZE, Placement::Center),
    );
}

/// Output pixels per world unit of `fig` (one scale for both axes).
fn pixels_per_unit(fig: &Figure) -> f64 {
    let (x0, _) = fig.to_pixel(C64::new(0.0, 0.0));
    let (x1, _) = fig.to_pixel(C64::new(1.0, 0.0));
    (x1 - x0).abs()
}

/// A disk drawn smaller than this radius (output pixels) is circled at this radius and its
/// label put beside it.
pub(crate) const MIN_DRAWN_RADIUS_PX: f64 = 5.0;
/// The ring around a disk too small to see.
const TINY_RING: Stroke = Stroke::new(Color::BLACK, 1.2);

/// Labels every disk of `world` with its obstacle index; disks drawn smaller than
/// [`MIN_DRAWN_RADIUS_PX`] get a black ring at that radius, the label beside it and a legend note
/// with the true radius (draw after the trajectories and markers, so nothing hides them).
pub(crate) fn sphere_labels(fig: &mut Figure, world: &SphereWorld) {
    let px_per_unit = pixels_per_unit(fig);
    for (i, d) in world.obstacles.iter().enumerate() {
        let drawn_px = d.radius * px_per_unit;
        if drawn_px >= 3.0 * MIN_DRAWN_RADIUS_PX {
            obstacle_label(fig, d.center, i);
            continue;
        }
        if drawn_px < MIN_DRAWN_RADIUS_PX {
            let ring = MIN_DRAWN_RADIUS_PX / px_per_unit;
            fig.closed_curve(&circle(d.center, ring, CIRCLE_POINTS), TINY_RING);
            fig.legend_entry(
                format!(
                    "obstacles[{i}]: radius {:.2e}, circled (too small to see)",
                    d.radius
                ),
                LegendKey::Line(TINY_RING),
            );
        }
        // Beside the disk (or its ring), clear of it, on the side towards the centre.
        let gap = d.radius.max(MIN_DRAWN_RADIUS_PX / px_per_unit);
        let (side, placement) = if d.center.re > 0.0 {
            (-gap, Placement::Left)
        } else {
            (gap, Placement::Right)
        };
        fig.label(
            d.center + C64::new(side, 0.0),
            format!("obstacles[{i}]"),
            TextStyle::new(Color::BLACK, LABEL_SIZE, placement).with_offset(3.0),
        );
    }
}

/// `n` points on the circle |w − c| = r.
pub(crate) fn circle(c: C64, r: f64, n: usize) -> Vec<C64> {
    (0..n)
        .map(|j| c + C64::from_polar(r, TAU * j as f64 / n as f64))
        .collect()
}

/// The unit circle with its exterior shaded (draw first).
pub(crate) fn sphere_exterior(fig: &mut Figure) {
    fig.fill_outside(
        &circle(C64::new(0.0, 0.0), 1.0, CIRCLE_POINTS),
        Fill::EXTERIOR,
    );
}

/// The sphere world's disks filled.
pub(crate) fn sphere_obstacles(fig: &mut Figure, world: &SphereWorld) {
    for d in &world.obstacles {
        fig.filled_closed_curve(&circle(d.center, d.radius, CIRCLE_POINTS), Fill::OBSTACLE);
    }
}

/// A number as a label shows it: shortest round-trip form, Unicode minus.
pub(crate) fn number(x: f64) -> String {
    format!("{x}").replace('-', "−")
}

/// A point as "(x, y)", each coordinate to at most three decimals (a start typed in a scene
/// shows as typed; a computed one, such as an atlas stage's hand-over point, is rounded).
pub(crate) fn point(z: C64) -> String {
    let short = |x: f64| number((x * 1000.0).round() / 1000.0 + 0.0);
    format!("({}, {})", short(z.re), short(z.im))
}

/// A legend text for a robot: its model and the parameters that distinguish it ("kinematic",
/// "dynamic λ = 3.2", "kinematic, speed 0.5", gain K and mass m when not 1), and with
/// `with_start` its start ("kinematic from (1, 0.6)").
pub fn robot_label(robot: &RobotSpec, with_start: bool) -> String {
    let mut label = match robot.model {
        RobotModel::Kinematic => "kinematic".to_string(),
        RobotModel::Dynamic => format!("dynamic λ = {}", number(robot.damping)),
        RobotModel::Unicycle => match robot.unicycle {
            Some(u) => {
                let mut s = format!(
                    "unicycle v ≤ {}, ω ≤ {}",
                    number(u.max_speed),
                    number(u.max_turn_rate)
                );
                if u.reverse {
                    s += ", reversing";
                }
                if let Some(h) = u.final_heading {
                    s += &format!(", final θ {}", number((h * 1000.0).round() / 1000.0));
                }
                s
            }
            None => "unicycle".to_string(),
        },
    };
    if robot.model == RobotModel::Dynamic && robot.mass != 1.0 {
        label += &format!(", m = {}", number(robot.mass));
    }
    if let Some(speed) = robot.speed {
        label += &format!(", speed {}", number(speed));
    }
    if robot.gain != 1.0 {
        label += &format!(", K = {}", number(robot.gain));
    }
    if with_start {
        label += &format!(" from {}", point(robot.start));
    }
    label
}

/// The colour of `robots[i]`: `colors[i]` if given, else the palette's i-th colour.
pub(crate) fn robot_color(colors: &[Color], i: usize) -> Color {
    colors.get(i).copied().unwrap_or_else(|| palette(i))
}

/// Arrows a unicycle's heading along its path: one at the start and then one every `spacing`
/// of path length (heading interpolated between samples), each 0.3·`spacing` long; none for
/// point robots. Each arrow is a polyline tail → tip → barb, tip → barb.
pub(crate) fn heading_arrows(run: &RobotRun, spacing: f64) -> Vec<Vec<C64>> {
    let (samples, poses) = (&run.record.samples, &run.record.poses);
    if poses.len() != samples.len() || samples.is_empty() || spacing.is_nan() || spacing <= 0.0 {
        return Vec::new();
    }
    let length = 0.3 * spacing;
    let arrow = |at: C64, theta: f64| {
        let dir = C64::from_polar(length, theta);
        let tip = at + 0.5 * dir;
        let barb = |turn: f64| tip - 0.4 * dir * C64::from_polar(1.0, turn);
        vec![at - 0.5 * dir, tip, barb(0.45), tip, barb(-0.45)]
    };
    let mut out = vec![arrow(samples[0].x, poses[0].theta)];
    let mut next = spacing;
    let mut walked = 0.0;
    for j in 1..samples.len() {
        let (a, b) = (samples[j - 1].x, samples[j].x);
        let step = (b - a).norm();
        while walked + step >= next && step > 0.0 {
            let s = (next - walked) / step;
            let theta = poses[j - 1].theta + s * (poses[j].theta - poses[j - 1].theta);
            out.push(arrow(a + s * (b - a), theta));
            next += spacing;
        }
        walked += step;
    }
    out
}

/// Draws each run's trajectory (densified with pieces ≤ `max_length`, then carried through
/// `carry`), a start marker per distinct start (the robot's colour, dark grey where several
/// robots share it), the goal marker at `goal`, and the legend.
pub(crate) fn runs(
    fig: &mut Figure,
    runs: &[RobotRun],
    colors: &[Color],
    max_length: f64,
    carry: &dyn Fn(&[C64]) -> Vec<C64>,
    goal: C64,
) {
    let distinct_starts = runs.iter().any(|r| r.robot.start != runs[0].robot.start);
    for (k, run) in runs.iter().enumerate() {
        let stroke = Stroke::new(robot_color(colors, k), 1.6);
        let path = carry(&densify(&run.record.samples, max_length));
        fig.polyline(&path, stroke).legend_entry(
            robot_label(&run.robot, distinct_starts),
            LegendKey::Line(stroke),
        );
        for arrow in heading_arrows(run, 25.0 * max_length) {
            fig.polyline(&carry(&arrow), Stroke::new(robot_color(colors, k), 1.2));
        }
    }
    for (k, run) in runs.iter().enumerate() {
        let shared = runs
            .iter()
            .filter(|r| r.robot.start == run.robot.start)
            .count()
            > 1;
        let first = runs.iter().position(|r| r.robot.start == run.robot.start) == Some(k);
        if !first {
            continue;
        }
        let color = if shared {
            Color::DARK_GREY
        } else {
            robot_color(colors, k)
        };
        let at = carry(&[run.robot.start])[0];
        fig.marker(at, Marker::Circle, MarkerStyle::new(color, START_SIZE));
    }
    fig.marker(goal, Marker::Star, GOAL_STYLE);
    if !runs.is_empty() {
        fig.legend_entry(
            "start",
            LegendKey::Marker(
                Marker::Circle,
                MarkerStyle::new(Color::DARK_GREY, START_SIZE),
            ),
        );
    }
    fig.legend_entry("goal", LegendKey::Marker(Marker::Star, GOAL_STYLE));
}
