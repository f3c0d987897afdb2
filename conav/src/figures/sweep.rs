//! The first sweep of the Koebe iteration (paper Fig. 1): the workspace, then the images of all
//! boundaries after each step of sweep 1 — obstacles[0]'s exterior onto the exterior of a disk,
//! …, obstacles[M−1]'s, and finally the interior of the outer boundary onto the unit disk.
//!
//! [`FirstSweep`] is an observer for [`ConformalMap::compute`]: it keeps the boundary-node
//! images of every step of sweep 1 (of the last build, if the solver refined its node counts
//! and started again). Node images are drawn as smooth curves by trigonometric interpolation
//! (FFT zero padding): they are samples of smooth periodic functions of the parameter.

use super::draw;
use super::error::FigureError;
use super::set::FigureSet;
use crate::C64;
use crate::conformal::{ConformalMap, KoebeParams, Progress};
use crate::geometry::Region;
use crate::plot::{Bounds, Color, Figure, Fill, Stroke};
use crate::transform::BoundaryRole;
use rustfft::FftPlanner;

/// The boundary images after one step of sweep 1.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepStep {
    /// The boundary this step mapped onto a circle.
    pub mapped: BoundaryRole,
    /// The current images of every boundary's nodes, outer first.
    pub boundaries: Vec<Vec<C64>>,
}

/// Records sweep 1 of a map build; pass `&mut |p| recorder.observe(&p)` as the observer.
#[derive(Clone, Debug, Default)]
pub struct FirstSweep {
    steps: Vec<SweepStep>,
}

/// Settings of the first-sweep panel.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepParams {
    /// Width of each small figure in pixels. Default 340 (room for a title naming an
    /// inverted ellipse).
    pub width_px: u32,
    /// Figures per row. Default 3.
    pub columns: usize,
    /// Curves are interpolated to at least this many points. Default 2048.
    pub points: usize,
    /// Title above the panel. Default "First sweep of the Koebe iteration".
    pub title: Option<String>,
}

impl Default for SweepParams {
    fn default() -> Self {
        SweepParams {
            width_px: 340,
            columns: 3,
            points: 2048,
            title: Some("First sweep of the Koebe iteration".to_string()),
        }
    }
}

/// The edge of the boundary just mapped onto a circle.
const MAPPED_EDGE: Stroke = Stroke::new(Color::rgb(0xd6, 0x27, 0x28), 1.6);

impl FirstSweep {
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one progress report of the iteration; keeps the steps of sweep 1.
    pub fn observe(&mut self, progress: &Progress<'_>) {
        if let Progress::Step {
            sweep: 1,
            mapped,
            boundaries,
        } = progress
        {
            // The first step of a sweep maps obstacle 0 (or the outer boundary when there are
            // no obstacles): seeing it again means a new build after a node refinement.
            let first = if boundaries.len() > 1 {
                BoundaryRole::Obstacle(0)
            } else {
                BoundaryRole::Outer
            };
            if *mapped == first {
                self.steps.clear();
            }
            self.steps.push(SweepStep {
                mapped: *mapped,
                boundaries: boundaries.to_vec(),
            });
        }
    }

    /// The recorded steps, in order.
    pub fn steps(&self) -> &[SweepStep] {
        &self.steps
    }

    /// The panel: `region` (the workspace the map was built on) and one figure per step.
    pub fn figures(&self, region: &Region, params: &SweepParams) -> Result<FigureSet, FigureError> {
        if self.steps.is_empty() {
            return Err(FigureError::NoSweep);
        }
        let original: Vec<Vec<C64>> = region
            .roles()
            .map(|role| draw::boundary_points(region, role))
            .collect();
        let mut figures = vec![step_figure(
            &original,
            None,
            "0: workspace".to_string(),
            params,
        )?];
        for (k, step) in self.steps.iter().enumerate() {
            let curves: Vec<Vec<C64>> = step
                .boundaries
                .iter()
                .map(|z| upsample(z, params.points))
                .collect();
            let title = match step.mapped {
                BoundaryRole::Outer => format!("{}: outer boundary → unit disk", k + 1),
                BoundaryRole::Obstacle(i) => {
                    format!("{}: {} → disk", k + 1, shape_name(region, step.mapped, i))
                }
            };
            figures.push(step_figure(&curves, Some(step.mapped), title, params)?);
        }
        Ok(FigureSet {
            figures,
            columns: params.columns.max(1),
            title: params.title.clone(),
        })
    }
}

/// Builds the map of `region` normalised at `center` while recording its first sweep, and
/// returns the map with the panel.
pub fn first_sweep(
    region: &Region,
    center: Option<C64>,
    koebe: &KoebeParams,
    params: &SweepParams,
) -> Result<(ConformalMap, FigureSet), FigureError> {
    let mut recorder = FirstSweep::new();
    let map = ConformalMap::compute(region, center, koebe, &mut |p| recorder.observe(&p))?;
    let figures = recorder.figures(region, params)?;
    Ok((map, figures))
}

/// "obstacles[1] (inverted ellipse)".
fn shape_name(region: &Region, role: BoundaryRole, i: usize) -> String {
    let kind = match region.shape(role).kind() {
        "letter_c" => "letter C".to_string(),
        other => other.replace('_', " "),
    };
    // Counted from 0, as the reports name obstacles.
    format!("obstacles[{i}] ({kind})")
}

/// One small figure: the domain between the outer curve and the obstacle curves, the curve
/// just mapped onto a circle edged in red.
fn step_figure(
    curves: &[Vec<C64>],
    mapped: Option<BoundaryRole>,
    title: String,
    params: &SweepParams,
) -> Result<Figure, FigureError> {
    let bounds = Bounds::around(curves.iter().flatten().copied(), 0.04)?;
    // The workspace is the z-plane; after a step the boundaries lie in an intermediate plane.
    let (x, y) = if mapped.is_none() {
        ("x", "y")
    } else {
        ("Re", "Im")
    };
    let mut fig = Figure::new(bounds, params.width_px)
        .title(title)
        .axis_labels(x, y)
        .tick_spacing(45.0);
    let edge = |role| {
        if mapped == Some(role) {
            MAPPED_EDGE
        } else {
            Stroke::OUTLINE
        }
    };
    fig.fill_outside(
        &curves[0],
        Fill::EXTERIOR.with_edge(edge(BoundaryRole::Outer)),
    );
    for (i, c) in curves[1..].iter().enumerate() {
        fig.filled_closed_curve(c, Fill::OBSTACLE.with_edge(edge(BoundaryRole::Obstacle(i))));
    }
    Ok(fig)
}

/// Trigonometric interpolation of periodic samples to at least `n_out` points (the smallest
/// multiple of the input length that is not below it), by zero padding the spectrum; the
/// Nyquist coefficient of an even length is split between ±n/2.
fn upsample(values: &[C64], n_out: usize) -> Vec<C64> {
    let n = values.len();
    if n == 0 || n_out <= n {
        return values.to_vec();
    }
    let big = n * n_out.div_ceil(n);
    let mut planner = FftPlanner::<f64>::new();
    let mut spectrum = values.to_vec();
    planner.plan_fft_forward(n).process(&mut spectrum);
    let mut padded = vec![C64::new(0.0, 0.0); big];
    let half = n / 2;
    for k in 0..n {
        let c = spectrum[k] / n as f64;
        if n.is_multiple_of(2) && k == half {
            padded[half] += 0.5 * c;
            padded[big - half] += 0.5 * c;
        } else if k < half || (n % 2 == 1 && k == half) {
            padded[k] = c;
        } else {
            padded[big - (n - k)] = c;
        }
    }
    planner.plan_fft_inverse(big).process(&mut padded);
    padded
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upsampling_reproduces_a_trigonometric_polynomial() {
        let f = |t: f64| C64::from_polar(1.0, t) * 0.7 + C64::from_polar(0.2, -3.0 * t);
        for n in [16usize, 17] {
            let samples: Vec<C64> = (0..n)
                .map(|j| f(std::f64::consts::TAU * j as f64 / n as f64))
                .collect();
            let dense = upsample(&samples, 100);
            let m = dense.len();
            assert!(m >= 100 && m.is_multiple_of(n), "length {m} for n = {n}");
            let err = dense
                .iter()
                .enumerate()
                .map(|(j, z)| (z - f(std::f64::consts::TAU * j as f64 / m as f64)).norm())
                .fold(0.0, f64::max);
            assert!(err < 1e-13, "n = {n}: error {err:.2e}");
        }
    }
}
