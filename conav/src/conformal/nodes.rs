//! How many nodes each boundary gets: from the curve's own resolution and its distance to the
//! neighbouring boundaries, so that a user never has to tune it.
//!
//! * Resolution: the smallest power of two n at which the Fourier coefficients of η sampled at
//!   n points have decayed to [`CURVE_TAIL`] (relative) in the top quarter of the band.
//! * Crowding: the node spacing max|η′|·2π/n at most [`GAP_FRACTION`] of the smallest gap to
//!   another boundary (close boundaries need spacing below the gap, MATH-NOTES).
//!
//! The driver ([`super::koebe`]) checks the result a posteriori and refines where the final
//! boundary correspondence is not resolved.

use std::f64::consts::PI;

use super::spectral::Spectral;
use crate::C64;
use crate::geometry::Curve;

/// Fewest nodes on any boundary (maps of smooth curves near other boundaries rarely resolve
/// with fewer, and starting lower costs an extra resolution probe).
pub const MIN_NODES: usize = 128;
/// Most nodes on any boundary: a dense solve of this size takes about a second.
pub const MAX_NODES: usize = 4096;
/// Relative Fourier tail at which a sampled curve counts as resolved (rounding noise alone
/// gives ~1e-16·√n, so a stricter bound would double n for nothing).
pub const CURVE_TAIL: f64 = 1e-14;
/// Node spacing as a fraction of the gap to the nearest other boundary.
pub const GAP_FRACTION: f64 = 0.5;
/// Samples per curve for estimating gaps.
const GAP_SAMPLES: usize = 512;

/// How the number of nodes per boundary is chosen.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum NodeCount {
    /// From the geometry, refined a posteriori (the default).
    #[default]
    Auto,
    /// The same count on every boundary (expert override; no refinement).
    Fixed(usize),
    /// One count per boundary, outer first (expert override; no refinement).
    PerBoundary(Vec<usize>),
}

/// Samples of a curve at `n` equispaced parameters.
pub fn sample(curve: &dyn Curve, n: usize) -> (Vec<C64>, Vec<C64>) {
    (0..n)
        .map(|j| {
            let t = 2.0 * PI * j as f64 / n as f64;
            (curve.point(t), curve.deriv(t))
        })
        .unzip()
}

/// Relative size of the top quarter of the spectrum of `values` (a resolution indicator).
pub fn spectral_tail(values: &[C64]) -> f64 {
    let sp = Spectral::new(values.len());
    let decay = sp.coefficient_decay(values);
    let peak = decay.iter().copied().fold(0.0, f64::max);
    if peak == 0.0 {
        return 0.0;
    }
    let from = (3 * decay.len()) / 4;
    decay[from..].iter().copied().fold(0.0, f64::max) / peak
}

/// A larger node count for samples whose spectral tail is above `tol`: four times the count
/// while the tail is above √tol (far from resolved), else twice. (Extrapolating the decay seen
/// at low counts overshoots: aliasing inflates the top coefficients, and the dense solve is
/// cubic in n, so one more cheap resolution probe costs less than a too-large count.)
pub fn refined_count(values: &[C64], tol: f64) -> usize {
    let n = values.len();
    let factor = if spectral_tail(values) > tol.sqrt() {
        4
    } else {
        2
    };
    (factor * n).min(MAX_NODES)
}

/// Nodes needed to resolve the curve itself.
pub fn resolution_nodes(curve: &dyn Curve) -> usize {
    let mut n = MIN_NODES / 2;
    while n < MAX_NODES {
        let (z, _) = sample(curve, n);
        if spectral_tail(&z) < CURVE_TAIL {
            break;
        }
        n *= 2;
    }
    n.clamp(MIN_NODES, MAX_NODES)
}

/// Automatic node counts for a set of boundaries (outer first).
pub fn auto_nodes(curves: &[&dyn Curve]) -> Vec<usize> {
    let samples: Vec<(Vec<C64>, f64)> = curves
        .iter()
        .map(|c| {
            let (z, dz) = sample(*c, GAP_SAMPLES);
            let speed = dz.iter().map(|d| d.norm()).fold(0.0, f64::max);
            (z, speed)
        })
        .collect();
    let boxes: Vec<[f64; 4]> = samples.iter().map(|(z, _)| bbox(z)).collect();
    curves
        .iter()
        .enumerate()
        .map(|(b, c)| {
            let mut gap = f64::INFINITY;
            for (o, (zo, _)) in samples.iter().enumerate() {
                if o != b && box_distance(&boxes[b], &boxes[o]) < gap {
                    gap = gap.min(min_distance(&samples[b].0, zo));
                }
            }
            let spacing_nodes = if gap.is_finite() {
                (2.0 * PI * samples[b].1 / (GAP_FRACTION * gap)).ceil() as usize
            } else {
                0
            };
            resolution_nodes(*c)
                .max(spacing_nodes.next_power_of_two())
                .clamp(MIN_NODES, MAX_NODES)
        })
        .collect()
}

fn bbox(z: &[C64]) -> [f64; 4] {
    z.iter().fold(
        [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p.re),
                b[1].max(p.re),
                b[2].min(p.im),
                b[3].max(p.im),
            ]
        },
    )
}

/// A lower bound for the distance between points of two boxes (0 when they overlap).
fn box_distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let dx = (b[0] - a[1]).max(a[0] - b[1]).max(0.0);
    let dy = (b[2] - a[3]).max(a[2] - b[3]).max(0.0);
    dx.hypot(dy)
}

fn min_distance(a: &[C64], b: &[C64]) -> f64 {
    let mut best = f64::INFINITY;
    for p in a {
        for q in b {
            best = best.min((p - q).norm_sqr());
        }
    }
    best.sqrt()
}
