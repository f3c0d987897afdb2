//! The harmonic navigation function φ_H = exp(−2g) on a sphere world, g the Dirichlet Green's
//! function with its pole at the goal (see `reference/NAVIGATION-NOTES.md` §2).
//!
//! ```text
//! φ_H(w) = |w − w₀|² e^{−2H(w)},   g = −log|w − w₀| + H,   H harmonic, H = log|w − w₀| on ∂D,
//! ∇φ_H  = 2 e^{−2H} [ (w − w₀) − |w − w₀|² conj(H′) ],     Hess φ_H(w₀) = 2 e^{−2H(w₀)} I.
//! ```
//!
//! Written with |w − w₀|² instead of e^{2 log|w−w₀|}, φ_H and its derivatives are smooth and
//! exact at the goal (φ_H = 0 there, no logarithm of zero). Properties: φ_H = 1 on every
//! boundary, a non-degenerate minimum at the goal, no other minimum and no maximum (maximum
//! principle), exactly M saddles for M obstacles, and no parameter to tune.
//!
//! Why this computation (and not the generalized Neumann kernel on the workspace boundary):
//! g is conformally invariant, g_Ω(x, x₀) = g_D(T(x), T(x₀)), and the sphere world D has exact
//! circles, where a Laurent series about each circle is the natural basis (see [`super::green`]):
//! no quadrature of a boundary, and one evaluation of g, ∇g is a short Horner sum per circle —
//! a few hundred flops, far below the cost of T itself — where a Cauchy-sum evaluation on the
//! workspace boundary would cost as much as T. The truncation N is chosen per sphere world by
//! doubling from [`START_TERMS`] until the Dirichlet residual at the midpoints between the
//! collocation nodes is below [`RESIDUAL_TOL`]; the factored system is shared ([`Arc`]) by
//! every goal on the same map, so a goal change is one right-hand side and one LU solve.
//!
//! Exterior policy (as for Koditschek–Rimon): outside the closed free space φ_H = 1 and the
//! gradient is the one at the nearest boundary point, so −∇φ_H points back into the free space.

use super::error::NavigationError;
use super::function::{NavJet, NavValue, Sym2, validate_world};
use super::green::{GreenBasis, GreenCoefficients};
use crate::C64;
use crate::transform::{BoundaryRole, Disk, SphereWorld};
use std::sync::Arc;

/// The first truncation tried: N Fourier modes per circle.
pub const START_TERMS: usize = 16;
/// The largest truncation tried.
pub const MAX_TERMS: usize = 256;
/// The largest collocation system tried, (M + 1)(2N + 1) unknowns.
pub const MAX_UNKNOWNS: usize = 6000;
/// Target of the Dirichlet residual max |g| on the boundaries.
pub const RESIDUAL_TOL: f64 = 1e-13;
/// A residual above this is an error: the function would not be a navigation function.
pub const RESIDUAL_LIMIT: f64 = 1e-8;

/// φ_H on a sphere world for one goal.
///
/// H = log|1 − w̄₀w| + Σₖ log|(w − w₀*ₖ)/(1 − conj(w₀*ₖ) w)| + h: the goal's reflections in the
/// circles, each obstacle's one taken with its own reflection in the unit circle so that it
/// vanishes there (an obstacle close to the unit circle would otherwise put a near-singularity
/// on the outer circle's data: measured on the office, residual 1.6e-2 at N = 256).
#[derive(Clone, Debug)]
pub struct HarmonicFunction {
    world: SphereWorld,
    basis: Arc<GreenBasis>,
    goal: C64,
    /// w₀*ₖ, the goal reflected in each obstacle circle.
    images: Vec<C64>,
    coefs: GreenCoefficients,
    residual: f64,
    /// H(w₀).
    goal_h: f64,
}

impl HarmonicFunction {
    /// φ_H of `world` for `goal` (a sphere-world point in the open free space).
    pub fn new(world: &SphereWorld, goal: C64) -> Result<Self, NavigationError> {
        validate_world(world)?;
        let disks: Vec<(C64, f64)> = world
            .obstacles
            .iter()
            .map(|d| (d.center, d.radius))
            .collect();
        check_goal(world, goal)?;
        let mut terms = START_TERMS;
        loop {
            let basis = Arc::new(GreenBasis::new(&disks, terms));
            let f = Self::solve(world.clone(), basis, goal)?;
            let next = 2 * terms;
            if f.residual <= RESIDUAL_TOL
                || next > MAX_TERMS
                || (disks.len() + 1) * (2 * next + 1) > MAX_UNKNOWNS
            {
                return f.accepted();
            }
            terms = next;
        }
    }

    /// Moves the goal: one solve with the factored system (refined if the residual is larger
    /// than [`RESIDUAL_TOL`] and a larger system is allowed). On error the goal is kept.
    pub fn set_goal(&mut self, goal: C64) -> Result<(), NavigationError> {
        check_goal(&self.world, goal)?;
        let f = Self::solve(self.world.clone(), self.basis.clone(), goal)?;
        *self = if f.residual <= RESIDUAL_TOL {
            f
        } else {
            Self::new(&self.world, goal)?
        };
        Ok(())
    }

    fn accepted(self) -> Result<Self, NavigationError> {
        if self.residual <= RESIDUAL_LIMIT {
            Ok(self)
        } else {
            Err(NavigationError::GreenNotConverged {
                residual: self.residual,
                terms: self.basis.terms(),
            })
        }
    }

    fn solve(
        world: SphereWorld,
        basis: Arc<GreenBasis>,
        goal: C64,
    ) -> Result<Self, NavigationError> {
        let images: Vec<C64> = world
            .obstacles
            .iter()
            .map(|d| d.center + d.radius * d.radius / (goal - d.center).conj())
            .collect();
        let reflections = |w: C64| -> f64 {
            let mut prod = (1.0 - goal.conj() * w).norm_sqr();
            for &p in &images {
                prod *= (w - p).norm_sqr() / (1.0 - p.conj() * w).norm_sqr();
            }
            0.5 * prod.ln()
        };
        let (coefs, residual) = basis.solve(|w| 0.5 * (w - goal).norm_sqr().ln() - reflections(w));
        if !residual.is_finite() {
            return Err(NavigationError::GreenNotConverged {
                residual,
                terms: basis.terms(),
            });
        }
        let goal_h = reflections(goal) + coefs.value(goal);
        Ok(HarmonicFunction {
            world,
            basis,
            goal,
            images,
            coefs,
            residual,
            goal_h,
        })
    }

    /// The goal w₀.
    pub fn goal(&self) -> C64 {
        self.goal
    }

    /// Number of obstacles M.
    pub fn obstacle_count(&self) -> usize {
        self.world.obstacles.len()
    }

    /// The sphere world.
    pub fn sphere_world(&self) -> &SphereWorld {
        &self.world
    }

    /// max |g| at the midpoints between collocation nodes (g = 0 there exactly).
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// N, the Fourier modes per circle of the collocation system.
    pub fn terms(&self) -> usize {
        self.basis.terms()
    }

    /// Series terms kept after dropping negligible tails: the most a query sums (one next to
    /// every circle); elsewhere a query sums only what its radius buckets need.
    pub fn term_count(&self) -> usize {
        self.coefs.term_count()
    }

    /// The harmonic measure of each obstacle seen from the goal (the probability that Brownian
    /// motion from the goal first hits that obstacle); the outer boundary has 1 − their sum.
    pub fn harmonic_measures(&self) -> Vec<f64> {
        self.coefs.logs.iter().map(|a| 1.0 + a).collect()
    }

    /// The Hessian of φ_H at the goal is this number times the identity: 2 e^{−2H(w₀)}.
    pub fn goal_curvature(&self) -> f64 {
        2.0 * (-2.0 * self.goal_h).exp()
    }

    /// The smallest signed clearance of `q` from a boundary, and that boundary.
    pub fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        self.world
            .clearances(q)
            .fold((BoundaryRole::Outer, f64::INFINITY), |best, c| {
                if c.1 < best.1 { c } else { best }
            })
    }

    /// H(w) and H′(w).
    #[inline]
    fn regular(&self, w: C64) -> (f64, C64) {
        let (h, dh) = self.coefs.value_d1(w);
        let a = 1.0 - self.goal.conj() * w;
        let mut prod = a.norm_sqr();
        let mut d = dh - self.goal.conj() / a;
        for &p in &self.images {
            let e = w - p;
            let m = 1.0 - p.conj() * w;
            prod *= e.norm_sqr() / m.norm_sqr();
            d += e.inv() + p.conj() / m;
        }
        (h + 0.5 * prod.ln(), d)
    }

    /// H, H′, H″.
    fn regular_d2(&self, w: C64) -> (f64, C64, C64) {
        let (h, dh, ddh) = self.coefs.value_d2(w);
        let a = 1.0 - self.goal.conj() * w;
        let mut prod = a.norm_sqr();
        let q = self.goal.conj() / a;
        let (mut d, mut dd) = (dh - q, ddh - q * q);
        for &p in &self.images {
            let e = w - p;
            let m = 1.0 - p.conj() * w;
            prod *= e.norm_sqr() / m.norm_sqr();
            let (inv, q) = (e.inv(), p.conj() / m);
            d += inv + q;
            dd += q * q - inv * inv;
        }
        (h + 0.5 * prod.ln(), d, dd)
    }

    /// The nearest point of the closed free space (q itself when it is free).
    fn clamp(&self, q: C64) -> Option<C64> {
        let (role, c) = self.min_clearance(q);
        if c >= 0.0 {
            return None;
        }
        let (center, radius) = match role {
            BoundaryRole::Outer => (C64::new(0.0, 0.0), 1.0),
            BoundaryRole::Obstacle(i) => {
                let Disk { center, radius } = self.world.obstacles[i];
                (center, radius)
            }
        };
        let d = q - center;
        let n = d.norm();
        Some(if n > 0.0 {
            center + d * (radius / n)
        } else {
            center + radius
        })
    }

    /// The Green's function g(w) (+∞ at the goal, 0 on the boundaries).
    pub fn green(&self, w: C64) -> f64 {
        -0.5 * (w - self.goal).norm_sqr().ln() + self.regular(w).0
    }

    /// Φ′(w) = −1/(w − w₀) + H′(w), so that ∇g = conj(Φ′).
    pub fn green_derivative(&self, w: C64) -> C64 {
        -(w - self.goal).inv() + self.regular(w).1
    }

    /// φ_H(q) alone.
    pub fn value(&self, q: C64) -> f64 {
        if self.clamp(q).is_some() {
            return 1.0;
        }
        let (h, _) = self.regular(q);
        (q - self.goal).norm_sqr() * (-2.0 * h).exp()
    }

    /// φ_H(q) and ∇φ_H(q): the hot path of every controller.
    #[inline]
    pub fn eval(&self, q: C64) -> NavValue {
        if let Some(p) = self.clamp(q) {
            return NavValue {
                phi: 1.0,
                grad: self.eval_free(p).0.grad,
            };
        }
        self.eval_free(q).0
    }

    /// φ_H(q), ∇φ_H(q) and 1 − φ_H(q) = −expm1(−2g) computed without cancellation (0 on and
    /// outside the boundaries).
    #[inline]
    pub fn eval_complement(&self, q: C64) -> (NavValue, f64) {
        if let Some(p) = self.clamp(q) {
            let value = NavValue {
                phi: 1.0,
                grad: self.eval_free(p).0.grad,
            };
            return (value, 0.0);
        }
        let (value, h, r2) = self.eval_free(q);
        // −2g = ln|w − w₀|² − 2H (−∞ at the goal, where the complement is 1).
        (value, -(r2.ln() - 2.0 * h).exp_m1())
    }

    /// φ_H, ∇φ_H, H and |w − w₀|² at a free point.
    #[inline]
    fn eval_free(&self, q: C64) -> (NavValue, f64, f64) {
        let (h, dh) = self.regular(q);
        let d = q - self.goal;
        let psi = (-2.0 * h).exp();
        let r2 = d.norm_sqr();
        let value = NavValue {
            phi: r2 * psi,
            grad: 2.0 * psi * (d - r2 * dh.conj()),
        };
        (value, h, r2)
    }

    /// φ_H, ∇φ_H and the Hessian (φ = qψ, q = |w − w₀|², ψ = e^{−2H}):
    ///
    /// ```text
    /// Hess H = [[Re H″, −Im H″], [−Im H″, −Re H″]],   ∇ψ = −2ψ ∇H,
    /// Hess ψ = ψ (4 ∇H ∇Hᵀ − 2 Hess H),   Hess φ = 2ψ I + ∇q ∇ψᵀ + ∇ψ ∇qᵀ + q Hess ψ.
    /// ```
    pub fn jet(&self, q: C64) -> NavJet {
        let p = self.clamp(q).unwrap_or(q);
        let (h, dh, ddh) = self.regular_d2(p);
        let d = p - self.goal;
        let psi = (-2.0 * h).exp();
        let r2 = d.norm_sqr();
        let grad_h = dh.conj();
        let hess_h = Sym2 {
            xx: ddh.re,
            xy: -ddh.im,
            yy: -ddh.re,
        };
        let grad_psi = -2.0 * psi * grad_h;
        let hess_psi = Sym2::outer(grad_h)
            .scaled(4.0)
            .add(hess_h.scaled(-2.0))
            .scaled(psi);
        let hessian = Sym2::identity(2.0 * psi)
            .add(Sym2::sym_outer(2.0 * d, grad_psi))
            .add(hess_psi.scaled(r2));
        NavJet {
            phi: if p == q { r2 * psi } else { 1.0 },
            grad: 2.0 * psi * (d - r2 * dh.conj()),
            hessian,
        }
    }
}

fn check_goal(world: &SphereWorld, goal: C64) -> Result<(), NavigationError> {
    let (boundary, clearance) =
        world
            .clearances(goal)
            .fold((BoundaryRole::Outer, f64::INFINITY), |best, c| {
                if c.1.is_nan() || c.1 < best.1 {
                    c
                } else {
                    best
                }
            });
    if clearance.is_nan() || clearance <= 0.0 {
        return Err(NavigationError::GoalNotInFreeSpace {
            goal,
            boundary,
            clearance,
        });
    }
    Ok(())
}
