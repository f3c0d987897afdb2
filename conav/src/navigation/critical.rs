//! A numerical check that an exponent k leaves no spurious critical points.
//!
//! Koditschek–Rimon guarantee a navigation function only for k above an unknown threshold, and
//! the threshold depends on the scene and the goal (MATH-NOTES: k = 4 fails on a letter-C sphere
//! world with an off-centre goal, k = 6 passes). The check:
//!
//! 1. Newton's method on ∇φ = 0 (analytic Hessian) from every free point of an n × n grid over
//!    [−1, 1]²; it converges to minima, saddles and maxima alike.
//! 2. Normalised descent (step along −∇φ/|∇φ|, halved when φ does not decrease) from a coarser
//!    grid of starts, each end point polished by Newton: finds every minimum with a basin wider
//!    than the grid spacing, which Newton from seeds might miss.
//! 3. Deduplication and classification by the Hessian eigenvalues.
//!
//! Success means: the only minimum is the goal, no maximum, no degenerate point, and the Morse
//! relation #min − #saddle + #max = 1 − M of the sphere world (Euler characteristic of a disk
//! with M holes) holds, i.e. the search found a consistent set (one saddle per obstacle).

use super::choice::SphereField;
use super::error::NavigationError;
use super::function::NavigationFunction;
use crate::C64;
use crate::transform::SphereWorld;

/// Settings of [`check_critical_points`].
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalPointParams {
    /// Newton seeds: an n × n grid over [−1, 1]² (free points only). Default 48.
    pub newton_grid: usize,
    /// Descent starts: an n × n grid over [−1, 1]² (free points only). Default 25, as in MATH-NOTES.
    pub descent_grid: usize,
    /// Seeds and critical points closer than this to a sphere-world boundary are ignored (the
    /// analytic formula has spurious zeros outside the free space). Default 1e-4.
    pub min_clearance: f64,
    /// Newton stops when its step is shorter than this. Default 1e-13.
    pub newton_tol: f64,
    /// Newton iteration cap per seed. Default 60.
    pub max_newton_iterations: usize,
    /// Points closer than this are one critical point. Default 1e-7.
    pub merge_radius: f64,
    /// A Hessian eigenvalue smaller than this times the larger one in magnitude makes the point
    /// degenerate. Default 1e-9.
    pub degeneracy_tol: f64,
    /// Longest descent step. Default 0.02.
    pub descent_max_step: f64,
    /// Descent ends when its step falls below this. Default 1e-9.
    pub descent_min_step: f64,
    /// Descent step cap per start. Default 20 000.
    pub max_descent_steps: usize,
}

impl Default for CriticalPointParams {
    fn default() -> Self {
        CriticalPointParams {
            newton_grid: 48,
            descent_grid: 25,
            min_clearance: 1e-4,
            newton_tol: 1e-13,
            max_newton_iterations: 60,
            merge_radius: 1e-7,
            degeneracy_tol: 1e-9,
            descent_max_step: 0.02,
            descent_min_step: 1e-9,
            max_descent_steps: 20_000,
        }
    }
}

/// Morse type of a critical point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CriticalKind {
    Minimum,
    Saddle,
    Maximum,
    /// A Hessian eigenvalue is (relatively) zero: φ is not Morse there.
    Degenerate,
}

/// One critical point of φ in the sphere world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalPoint {
    pub w: C64,
    pub kind: CriticalKind,
    pub phi: f64,
    /// Hessian eigenvalues, increasing.
    pub eigenvalues: [f64; 2],
}

/// Where the descent runs ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct DescentSummary {
    pub starts: usize,
    /// Ended at the goal.
    pub to_goal: usize,
    /// Ended at a minimum other than the goal.
    pub to_spurious_minimum: usize,
    /// Ended on a saddle (a start on a stable manifold, e.g. on a symmetry axis).
    pub to_saddle: usize,
    /// Newton could not polish the end point into a critical point.
    pub unresolved: usize,
}

/// Result of [`check_critical_points`].
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalPointReport {
    /// The Koditschek–Rimon exponent k; 0 for the harmonic function (it has none).
    pub exponent: u32,
    /// The goal q_d.
    pub goal: C64,
    /// All minima found, the goal first when it was found (it always is a critical point).
    pub minima: Vec<CriticalPoint>,
    pub saddles: Vec<CriticalPoint>,
    pub maxima: Vec<CriticalPoint>,
    pub degenerate: Vec<CriticalPoint>,
    pub descent: DescentSummary,
    /// #min − #saddle + #max = 1 − M.
    pub morse_consistent: bool,
    /// The goal is the unique minimum, no maxima or degenerate points, Morse-consistent, and every
    /// descent end point was resolved.
    pub ok: bool,
}

impl CriticalPointReport {
    /// Minima other than the goal.
    pub fn spurious_minima(&self) -> impl Iterator<Item = &CriticalPoint> {
        let goal = self.goal;
        self.minima
            .iter()
            .filter(move |p| (p.w - goal).norm() > 1e-9)
    }
}

/// Searches the critical points of `nav` and classifies them (see the module documentation).
pub fn check_critical_points<F: SphereField + ?Sized>(
    nav: &F,
    params: &CriticalPointParams,
) -> CriticalPointReport {
    let goal = nav.goal();
    let mut found: Vec<CriticalPoint> = Vec::new();
    let add = |p: CriticalPoint, found: &mut Vec<CriticalPoint>| {
        if !found
            .iter()
            .any(|q| (q.w - p.w).norm() <= params.merge_radius)
        {
            found.push(p);
        }
    };
    add(classify(nav, goal, params), &mut found);

    for seed in grid(nav, params.newton_grid, params.min_clearance) {
        if let Some(q) = newton(nav, seed, params) {
            add(classify(nav, q, params), &mut found);
        }
    }

    let mut descent = DescentSummary::default();
    for start in grid(nav, params.descent_grid, params.min_clearance) {
        descent.starts += 1;
        let end = descend(nav, start, params);
        match newton(nav, end, params) {
            None => descent.unresolved += 1,
            Some(q) => {
                let p = classify(nav, q, params);
                if (q - goal).norm() <= params.merge_radius {
                    descent.to_goal += 1;
                } else {
                    match p.kind {
                        CriticalKind::Minimum => descent.to_spurious_minimum += 1,
                        CriticalKind::Saddle => descent.to_saddle += 1,
                        _ => descent.unresolved += 1,
                    }
                }
                add(p, &mut found);
            }
        }
    }

    let pick =
        |kind| -> Vec<CriticalPoint> { found.iter().copied().filter(|p| p.kind == kind).collect() };
    let minima = pick(CriticalKind::Minimum);
    let saddles = pick(CriticalKind::Saddle);
    let maxima = pick(CriticalKind::Maximum);
    let degenerate = pick(CriticalKind::Degenerate);
    let m = nav.obstacle_count() as i64;
    let morse_consistent =
        minima.len() as i64 - saddles.len() as i64 + maxima.len() as i64 == 1 - m;
    let goal_unique_minimum =
        minima.len() == 1 && (minima[0].w - goal).norm() <= params.merge_radius;
    let ok = goal_unique_minimum
        && maxima.is_empty()
        && degenerate.is_empty()
        && morse_consistent
        && descent.unresolved == 0
        && descent.to_spurious_minimum == 0;
    CriticalPointReport {
        exponent: nav.exponent(),
        goal,
        minima,
        saddles,
        maxima,
        degenerate,
        descent,
        morse_consistent,
        ok,
    }
}

/// The outcome of [`choose_exponent`]: the smallest passing k (if any) and every report made.
#[derive(Clone, Debug, PartialEq)]
pub struct ExponentChoice {
    pub exponent: Option<u32>,
    /// Reports for the candidates tried, in increasing k.
    pub reports: Vec<CriticalPointReport>,
}

/// Tries the candidate exponents in increasing order and stops at the first whose critical-point
/// check passes.
pub fn choose_exponent(
    world: &SphereWorld,
    goal: C64,
    candidates: &[u32],
    params: &CriticalPointParams,
) -> Result<ExponentChoice, NavigationError> {
    let mut ks = candidates.to_vec();
    ks.sort_unstable();
    ks.dedup();
    let mut reports = Vec::new();
    for k in ks {
        let nav = NavigationFunction::new(world, goal, k)?;
        let report = check_critical_points(&nav, params);
        let ok = report.ok;
        reports.push(report);
        if ok {
            return Ok(ExponentChoice {
                exponent: Some(k),
                reports,
            });
        }
    }
    Ok(ExponentChoice {
        exponent: None,
        reports,
    })
}

fn grid<F: SphereField + ?Sized>(
    nav: &F,
    n: usize,
    min_clearance: f64,
) -> impl Iterator<Item = C64> + '_ {
    let h = 2.0 / n as f64;
    (0..n * n)
        .map(move |idx| {
            let (i, j) = (idx % n, idx / n);
            C64::new(-1.0 + (i as f64 + 0.5) * h, -1.0 + (j as f64 + 0.5) * h)
        })
        .filter(move |&q| nav.min_clearance(q).1 > min_clearance)
}

/// Damped Newton on ∇φ = 0: steps are capped at half the clearance so iterates stay free.
fn newton<F: SphereField + ?Sized>(
    nav: &F,
    start: C64,
    params: &CriticalPointParams,
) -> Option<C64> {
    let mut q = start;
    for _ in 0..params.max_newton_iterations {
        let jet = nav.jet(q);
        let mut step = jet.hessian.solve(jet.grad)?;
        let full = step.norm();
        if !full.is_finite() {
            return None;
        }
        let cap = 0.5 * nav.min_clearance(q).1;
        if full > cap {
            step *= cap / full;
        }
        q -= step;
        if nav.min_clearance(q).1 <= params.min_clearance {
            return None;
        }
        if full <= params.newton_tol {
            return Some(q);
        }
    }
    None
}

/// Normalised descent with step halving; returns the end point.
fn descend<F: SphereField + ?Sized>(nav: &F, start: C64, params: &CriticalPointParams) -> C64 {
    let mut q = start;
    let mut value = nav.eval(q);
    let mut alpha = params.descent_max_step;
    for _ in 0..params.max_descent_steps {
        let g = value.grad.norm();
        if g == 0.0 || alpha < params.descent_min_step {
            break;
        }
        let step = alpha.min(0.5 * nav.min_clearance(q).1);
        let trial = q - value.grad * (step / g);
        let trial_value = nav.eval(trial);
        if trial_value.phi < value.phi && nav.min_clearance(trial).1 > 0.0 {
            q = trial;
            value = trial_value;
            alpha = (2.0 * alpha).min(params.descent_max_step);
        } else {
            alpha *= 0.5;
        }
    }
    q
}

fn classify<F: SphereField + ?Sized>(
    nav: &F,
    q: C64,
    params: &CriticalPointParams,
) -> CriticalPoint {
    let jet = nav.jet(q);
    let eigenvalues = jet.hessian.eigenvalues();
    let [l1, l2] = eigenvalues;
    let scale = l1.abs().max(l2.abs());
    let kind =
        if l1.abs() <= params.degeneracy_tol * scale || l2.abs() <= params.degeneracy_tol * scale {
            CriticalKind::Degenerate
        } else if l1 > 0.0 {
            CriticalKind::Minimum
        } else if l2 < 0.0 {
            CriticalKind::Maximum
        } else {
            CriticalKind::Saddle
        };
    CriticalPoint {
        w: q,
        kind,
        phi: jet.phi,
        eigenvalues,
    }
}
