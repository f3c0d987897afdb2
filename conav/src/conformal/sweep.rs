//! One build of the Koebe iteration at fixed node counts: the carried state, the sweeps, the
//! resolution probe, the final rotation and the circle fits. The driver that chooses node
//! counts, refines and reports lives in [`super::koebe`].

use rayon::prelude::*;

use super::compact::{BoundaryData, CompactMap};
use super::koebe::{
    ComposedMap, Domain, KoebeError, KoebeParams, KoebeReport, Progress, Termination,
};
use super::neumann::LuCache;
use super::nodes;
use super::simply::SimpleMap;
use super::spectral::Spectral;
use crate::C64;
use crate::geometry::Curve;
use crate::transform::{BoundaryRole, Disk};

pub(super) fn role(b: usize) -> BoundaryRole {
    if b == 0 {
        BoundaryRole::Outer
    } else {
        BoundaryRole::Obstacle(b - 1)
    }
}

/// The carried state: current images of every boundary's nodes and their s-derivatives,
/// of each obstacle's interior point, and of z_c with the derivative of the composition there.
struct State {
    z: Vec<Vec<C64>>,
    dz: Vec<Vec<C64>>,
    points: Vec<C64>,
    center: C64,
    center_deriv: C64,
}

impl State {
    /// Applies `map` (which took boundary `mapped` onto the unit circle) to everything.
    fn apply(&mut self, map: &SimpleMap, mapped: usize) {
        for b in 0..self.z.len() {
            if b == mapped {
                self.z[b].copy_from_slice(map.boundary_values());
                self.dz[b].copy_from_slice(map.boundary_ds());
                continue;
            }
            self.z[b]
                .par_iter_mut()
                .zip(self.dz[b].par_iter_mut())
                .with_min_len(64)
                .for_each(|(z, dz)| {
                    let (w, d) = map.eval(*z);
                    *z = w;
                    *dz *= d;
                });
        }
        for (i, p) in self.points.iter_mut().enumerate() {
            // The mapped obstacle's point goes to the centre of its new unit circle; keeping the
            // old point would leave it outside the curve (MATH-NOTES pitfall).
            *p = if i + 1 == mapped {
                C64::new(0.0, 0.0)
            } else {
                map.eval(*p).0
            };
        }
        let (w, d) = map.eval(self.center);
        self.center = if mapped == 0 { C64::new(0.0, 0.0) } else { w };
        self.center_deriv *= d;
    }
}

/// The outcome of one build at fixed node counts.
pub(super) enum Built {
    Map(Box<ComposedMap>),
    /// The resolution probe found under-resolved boundaries: rebuild with these counts.
    Refine(Vec<usize>),
}

/// The change per sweep below which the boundary images are close enough to their final
/// shape for the resolution probe to judge the node counts.
const PROBE_CHANGE: f64 = 1e-4;

/// One build at fixed node counts. With `probe`, the resolution of every boundary
/// correspondence is checked once the change falls below [`PROBE_CHANGE`], and the build is
/// abandoned early if some boundary needs more nodes (so little work is wasted at low counts).
pub(super) fn iterate(
    domain: &Domain<'_>,
    curves: &[&dyn Curve],
    counts: &[usize],
    params: &KoebeParams,
    probe: bool,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<Built, KoebeError> {
    let mut probed = !probe;
    let m = domain.obstacles.len();
    let (z0, dz0): (Vec<Vec<C64>>, Vec<Vec<C64>>) = curves
        .iter()
        .zip(counts)
        .map(|(c, &n)| nodes::sample(*c, n))
        .unzip();
    let tangents = dz0.clone();
    let plans: Vec<Spectral> = counts.iter().map(|&n| Spectral::new(n)).collect();
    let mut caches: Vec<LuCache> = counts.iter().map(|_| LuCache::default()).collect();
    let mut state = State {
        z: z0.clone(),
        dz: dz0,
        points: domain.obstacle_points.clone(),
        center: domain.center,
        center_deriv: C64::new(1.0, 0.0),
    };
    let mut maps = Vec::new();
    let mut history = Vec::new();
    let mut c_spread: f64 = 0.0;
    let mut best = f64::INFINITY;
    let mut since_best = 0;
    let mut termination = Termination::MaxSweeps;
    for sweep in 1..=params.max_sweeps {
        let previous = state.z.clone();
        for step in (1..=m).chain(std::iter::once(0)) {
            let map = if step == 0 {
                SimpleMap::interior_with(
                    &state.z[0],
                    &state.dz[0],
                    state.center,
                    &plans[0],
                    &mut caches[0],
                )
            } else {
                SimpleMap::exterior_with(
                    &state.z[step],
                    &state.dz[step],
                    state.points[step - 1],
                    &plans[step],
                    &mut caches[step],
                )
            }
            .ok_or(KoebeError::SolveFailed {
                boundary: role(step),
                sweep,
            })?;
            c_spread = c_spread.max(map.c_spread());
            state.apply(&map, step);
            maps.push(map);
            observer(Progress::Step {
                sweep,
                mapped: role(step),
                boundaries: &state.z,
            });
        }
        let change = state
            .z
            .iter()
            .zip(&previous)
            .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).norm()))
            .fold(0.0, f64::max);
        let change = if change.is_finite() { change } else { f64::NAN };
        history.push(change);
        observer(Progress::Sweep { sweep, change });
        if change.is_nan() || change > 1e3 * best.max(params.tolerance) {
            termination = Termination::Diverged;
            break;
        }
        if change < params.tolerance {
            termination = Termination::Converged;
            break;
        }
        if !probed && change < PROBE_CHANGE {
            probed = true;
            let refined: Vec<usize> = state
                .z
                .iter()
                .zip(counts)
                .map(|(z, &n)| {
                    let disk = fit_circle(z).0;
                    let u: Vec<C64> = z.iter().map(|w| (w - disk.center) / disk.radius).collect();
                    if nodes::spectral_tail(&u) > params.tolerance && n < params.max_nodes {
                        nodes::refined_count(&u, params.tolerance, params.max_nodes)
                    } else {
                        n
                    }
                })
                .collect();
            if refined != counts {
                return Ok(Built::Refine(refined));
            }
        }
        if change < 0.5 * best {
            best = change;
            since_best = 0;
        } else {
            best = best.min(change);
            since_best += 1;
            if since_best >= params.stagnation_sweeps {
                termination = Termination::Stagnated;
                break;
            }
        }
    }

    // Final rotation so that T′(z_c) is real and positive.
    let rotation = if state.center_deriv.norm() > 0.0 {
        state.center_deriv.conj() / state.center_deriv.norm()
    } else {
        C64::new(1.0, 0.0)
    };
    let images: Vec<Vec<C64>> = state
        .z
        .iter()
        .map(|z| z.iter().map(|w| rotation * w).collect())
        .collect();
    let derivs: Vec<Vec<C64>> = state
        .dz
        .iter()
        .zip(&tangents)
        .map(|(dz, t)| dz.iter().zip(t).map(|(d, t)| rotation * d / t).collect())
        .collect();
    let fits: Vec<(Disk, f64)> = images.iter().map(|z| fit_circle(z)).collect();
    let resolution: Vec<f64> = images
        .iter()
        .zip(&fits)
        .map(|(z, (disk, _))| {
            let u: Vec<C64> = z.iter().map(|w| (w - disk.center) / disk.radius).collect();
            nodes::spectral_tail(&u)
        })
        .collect();
    let report = KoebeReport {
        termination,
        sweeps: history.len(),
        history,
        nodes: counts.to_vec(),
        center: domain.center,
        circles: fits[1..].iter().map(|(d, _)| *d).collect(),
        circularity: fits.iter().map(|(_, e)| *e).collect(),
        c_spread,
        resolution,
        refinements: 0,
        factorizations: caches.iter().map(|c| c.factorizations).sum(),
        refined_solves: caches.iter().map(|c| c.reuses).sum(),
        build_seconds: 0.0,
    };
    // Every node; the trapezoidal weights h_b·η′ with h_b = 2π/n_b are formed by CompactMap
    // (boundaries with different node counts must be weighted by their own spacing). No
    // quadtrees yet: ConformalMap resamples this evaluator, which builds them.
    let compact = CompactMap::without_cells(
        BoundaryData {
            nodes: &z0,
            tangents: &tangents,
            images: &images,
            derivs: &derivs,
        },
        &vec![1; m + 1],
    );
    Ok(Built::Map(Box::new(ComposedMap {
        maps,
        compact,
        rotation,
        boundary_nodes: z0,
        boundary_tangents: tangents,
        boundary_images: images,
        boundary_derivs: derivs,
        gradings: Vec::new(),
        report,
    })))
}

/// Least-squares circle through points (Kåsa's algebraic fit, exact for points on a circle),
/// with the largest radial deviation of the points from it.
pub fn fit_circle(z: &[C64]) -> (Disk, f64) {
    let n = z.len() as f64;
    let mean = z.iter().sum::<C64>() / n;
    // Minimise Σ (|p|² + D x + E y + F)² over D, E, F for p = z − mean.
    let (mut sxx, mut sxy, mut syy, mut sx, mut sy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut sxr, mut syr, mut sr) = (0.0, 0.0, 0.0);
    for p in z.iter().map(|w| w - mean) {
        let r = p.norm_sqr();
        sxx += p.re * p.re;
        sxy += p.re * p.im;
        syy += p.im * p.im;
        sx += p.re;
        sy += p.im;
        sxr += p.re * r;
        syr += p.im * r;
        sr += r;
    }
    let a = [[sxx, sxy, sx], [sxy, syy, sy], [sx, sy, n]];
    let rhs = [-sxr, -syr, -sr];
    let [d, e, f] = solve3(a, rhs);
    let center = mean + C64::new(-d / 2.0, -e / 2.0);
    let radius = (d * d / 4.0 + e * e / 4.0 - f).sqrt();
    let defect = z
        .iter()
        .map(|w| ((w - center).norm() - radius).abs())
        .fold(0.0, f64::max);
    (Disk { center, radius }, defect)
}

/// Solves a 3×3 system by Cramer's rule (well conditioned here: centred data).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        *o = det(m) / d;
    }
    out
}
