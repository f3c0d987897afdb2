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

use super::grading::{self, Graded, Reparametrisation};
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
pub const GAP_SAMPLES: usize = 512;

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
/// cubic in n, so one more cheap resolution probe costs less than a too-large count.) At most
/// `cap` (itself at most [`MAX_NODES`]).
pub fn refined_count(values: &[C64], tol: f64, cap: usize) -> usize {
    let n = values.len();
    let factor = if spectral_tail(values) > tol.sqrt() {
        4
    } else {
        2
    };
    (factor * n).min(cap.min(MAX_NODES))
}

/// Nodes needed to resolve the curve itself.
pub fn resolution_nodes(curve: &dyn Curve) -> usize {
    resolution_nodes_below(curve, MAX_NODES)
}

/// [`resolution_nodes`], searched only below `limit` (a power of two): `limit` if the curve
/// is not resolved by fewer nodes.
fn resolution_nodes_below(curve: &dyn Curve, limit: usize) -> usize {
    let mut n = MIN_NODES / 2;
    while n < limit {
        let (z, _) = sample(curve, n);
        if spectral_tail(&z) < CURVE_TAIL {
            break;
        }
        n *= 2;
    }
    n.clamp(MIN_NODES, limit.max(MIN_NODES))
}

/// Automatic node counts for a set of boundaries (outer first), all equispaced.
pub fn auto_nodes(curves: &[&dyn Curve]) -> Vec<usize> {
    auto_plan_with(curves, Grading::Off).counts
}

/// Whether [`auto_plan_with`] may grade node placement.
///
/// The default is off: measured on the shipped polygon, grid and atlas scenes (rounded 160-gons, the office,
/// three rooms), the graded count was never below the equispaced one — Gaussian-smoothed
/// polylines need the resolution of their rounding width wherever they turn at all, and grid
/// contours are refined for their maps' boundary correspondence, not for the curve — while the
/// attempt cost 1–7 % of a build (`benches/grading.rs`). [`Grading::GRADED`] turns it on.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Grading {
    /// Equispaced parameter nodes on every boundary.
    #[default]
    Off,
    /// A graded parametrisation where it needs fewer nodes than equispaced ones, with the
    /// taper width N / `divisor` and the bending density's power `exponent` (see
    /// [`grading::BANDWIDTH_DIVISOR`], [`grading::EXPONENT`]).
    Where { divisor: f64, exponent: f64 },
}

impl Grading {
    /// Grading with the constants of [`grading`] ([`grading::BANDWIDTH_DIVISOR`],
    /// [`grading::EXPONENT`]).
    pub const GRADED: Grading = Grading::Where {
        divisor: grading::BANDWIDTH_DIVISOR,
        exponent: grading::EXPONENT,
    };
}

/// Node counts per boundary (outer first) and, where it pays, the graded parametrisation
/// t = τ(u) whose equispaced u-nodes the boundary gets.
#[derive(Clone, Debug, PartialEq)]
pub struct NodePlan {
    pub counts: Vec<usize>,
    pub gradings: Vec<Option<Reparametrisation>>,
}

/// [`auto_plan_with`] with the default [`Grading`].
pub fn auto_plan(curves: &[&dyn Curve]) -> NodePlan {
    auto_plan_with(curves, Grading::default())
}

/// Automatic node counts for a set of boundaries (outer first).
///
/// Equispaced: the larger of the resolution count and the count whose spacing
/// max|γ′|·2π/n is [`GAP_FRACTION`] of the smallest gap. Graded (tried only on boundaries
/// whose own resolution needs more than [`MIN_NODES`], so curves resolved by the minimum —
/// the formula shapes of the paper's scenes — keep their equispaced nodes): the density of
/// [`grading::density`] from samples at the resolution count, and for η = γ∘τ the larger of
/// its resolution count and the count whose local spacing |η′(u)|·2π/n is [`GAP_FRACTION`] of
/// the gap at η(u); kept only if smaller than the equispaced count.
pub fn auto_plan_with(curves: &[&dyn Curve], grading: Grading) -> NodePlan {
    let samples: Vec<(Vec<C64>, f64)> = curves
        .iter()
        .map(|c| {
            let (z, dz) = sample(*c, GAP_SAMPLES);
            let speed = dz.iter().map(|d| d.norm()).fold(0.0, f64::max);
            (z, speed)
        })
        .collect();
    let boxes: Vec<[f64; 4]> = samples.iter().map(|(z, _)| bbox(z)).collect();
    let plans: Vec<(usize, Option<Reparametrisation>)> = curves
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
            let resolution = resolution_nodes(*c);
            let equispaced = resolution
                .max(spacing_nodes.next_power_of_two())
                .clamp(MIN_NODES, MAX_NODES);
            let Grading::Where { divisor, exponent } = grading else {
                return (equispaced, None);
            };
            if equispaced <= MIN_NODES {
                return (equispaced, None);
            }
            let gaps = point_gaps(b, &samples, &boxes);
            match graded(*c, resolution, equispaced, &gaps, divisor, exponent) {
                Some((n, tau)) if n < equispaced => (n, Some(tau)),
                _ => (equispaced, None),
            }
        })
        .collect();
    let (counts, gradings) = plans.into_iter().unzip();
    NodePlan { counts, gradings }
}

/// The graded parametrisation of `curve` and the nodes it needs (`None` if the density gives
/// no strictly increasing τ), from the density sampled at
/// `resolution` points; `gaps` at the [`GAP_SAMPLES`] equispaced parameters. Counts of `limit`
/// or more are not searched (`limit` is returned: no gain).
pub fn graded(
    curve: &dyn Curve,
    resolution: usize,
    limit: usize,
    gaps: &[f64],
    divisor: f64,
    exponent: f64,
) -> Option<(usize, Reparametrisation)> {
    let gap_at = |t: f64| periodic_linear(gaps, t);
    let at_samples: Vec<f64> = (0..resolution)
        .map(|j| gap_at(2.0 * PI * j as f64 / resolution as f64))
        .collect();
    let bandwidth = resolution as f64 / divisor;
    let rho = grading::density(curve, resolution, &at_samples, bandwidth, exponent);
    let tau = Reparametrisation::from_density(&rho, bandwidth)?;
    let eta = Graded { curve, tau: &tau };
    let spacing_nodes = (0..GAP_SAMPLES)
        .map(|j| {
            let u = 2.0 * PI * j as f64 / GAP_SAMPLES as f64;
            let [t, dt, _] = tau.eval(u);
            2.0 * PI * curve.deriv(t).norm() * dt / (GAP_FRACTION * gap_at(t))
        })
        .fold(0.0, f64::max);
    let spacing_nodes = if spacing_nodes.is_finite() {
        (spacing_nodes.ceil() as usize).next_power_of_two()
    } else {
        0
    };
    if spacing_nodes >= limit {
        return None;
    }
    let n = resolution_nodes_below(&eta, limit)
        .max(spacing_nodes)
        .clamp(MIN_NODES, MAX_NODES);
    Some((n, tau))
}

/// The distance from each of boundary `b`'s samples to the nearest sample of another boundary
/// (infinite when alone).
fn point_gaps(b: usize, samples: &[(Vec<C64>, f64)], boxes: &[[f64; 4]]) -> Vec<f64> {
    samples[b]
        .0
        .iter()
        .map(|p| {
            let mut best = f64::INFINITY;
            for (o, (zo, _)) in samples.iter().enumerate() {
                if o == b || point_box_distance(*p, &boxes[o]) >= best {
                    continue;
                }
                for q in zo {
                    best = best.min((p - q).norm());
                }
            }
            best
        })
        .collect()
}

/// Linear interpolation of periodic samples v_j = v(2πj/n) at t.
fn periodic_linear(v: &[f64], t: f64) -> f64 {
    let n = v.len();
    let x = t.rem_euclid(2.0 * PI) / (2.0 * PI) * n as f64;
    let j = (x.floor() as usize).min(n - 1);
    let f = x - j as f64;
    let (a, b) = (v[j], v[(j + 1) % n]);
    if a.is_infinite() || b.is_infinite() {
        return a.min(b);
    }
    a + (b - a) * f
}

fn point_box_distance(p: C64, b: &[f64; 4]) -> f64 {
    let dx = (b[0] - p.re).max(p.re - b[1]).max(0.0);
    let dy = (b[2] - p.im).max(p.im - b[3]).max(0.0);
    dx.hypot(dy)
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
