//! The Koditschek–Rimon navigation function on a sphere world, with its gradient and Hessian.
//!
//! ```text
//! φ(q) = γ / (γᵏ + β)^{1/k},   γ = |q − q_d|²,   β = Π_{i=0..M} β_i,
//! β_0 = 1 − |q|²  (outer unit circle),   β_i = |q − q_i|² − ρ_i²  (obstacle disks),
//! ∇φ  = (γᵏ + β)^{−(k+1)/k} · ( β ∇γ − (γ/k) ∇β ),   ∇γ = 2(q − q_d).
//! ```
//!
//! This is the standard squared-distance form (Koditschek & Rimon 1990; Rimon & Koditschek 1992);
//! the reference paper prints an unsquared distance and a wrong sign in its gradient (Remark 2),
//! see `reference/MATH-NOTES.md`. β, ∇β and the Hessian of β are accumulated factor by factor with
//! the product rule (no division by β_i), so they stay exact where a β_i vanishes.
//!
//! Boundary and exterior policy: every β_i is clamped at 0, so φ = 1 exactly on every boundary
//! and everywhere outside the free space, and −∇φ points back into the free space there. The goal
//! is checked to be in the open free space, so γᵏ + β > 0 for every finite q and nothing is NaN.
//! Gradients and Hessians are the analytic ones in the open free space.

use super::error::{NavigationError, ObstacleDefect};
use crate::C64;
use crate::transform::{BoundaryRole, Disk, SphereWorld};

/// The exponent used when none is given (the reference paper's choice). Check it per scene and
/// goal with [`super::check_critical_points`]: it is not universal.
pub const DEFAULT_EXPONENT: u32 = 6;

/// Largest accepted exponent: γᵏ stays far from overflow (γ ≤ 4 in the unit disk, 4¹⁰⁰ ≈ 1.6e60).
pub const MAX_EXPONENT: u32 = 100;

/// A symmetric 2×2 matrix (Hessians), entries `xx`, `xy` (= `yx`), `yy`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sym2 {
    pub xx: f64,
    pub xy: f64,
    pub yy: f64,
}

impl Sym2 {
    /// Eigenvalues in increasing order.
    pub fn eigenvalues(&self) -> [f64; 2] {
        let mean = 0.5 * (self.xx + self.yy);
        let radius = (0.5 * (self.xx - self.yy)).hypot(self.xy);
        [mean - radius, mean + radius]
    }

    /// Determinant.
    pub fn det(&self) -> f64 {
        self.xx * self.yy - self.xy * self.xy
    }

    /// The matrix applied to the vector `v` (as x + iy).
    pub fn apply(&self, v: C64) -> C64 {
        C64::new(
            self.xx * v.re + self.xy * v.im,
            self.xy * v.re + self.yy * v.im,
        )
    }

    /// Solution s of `self · s = v`, or `None` if the matrix is singular.
    pub fn solve(&self, v: C64) -> Option<C64> {
        let det = self.det();
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        Some(C64::new(
            (self.yy * v.re - self.xy * v.im) / det,
            (self.xx * v.im - self.xy * v.re) / det,
        ))
    }

    pub(crate) fn scaled(self, s: f64) -> Sym2 {
        Sym2 {
            xx: s * self.xx,
            xy: s * self.xy,
            yy: s * self.yy,
        }
    }

    pub(crate) fn add(self, o: Sym2) -> Sym2 {
        Sym2 {
            xx: self.xx + o.xx,
            xy: self.xy + o.xy,
            yy: self.yy + o.yy,
        }
    }

    /// a bᵀ + b aᵀ.
    pub(crate) fn sym_outer(a: C64, b: C64) -> Sym2 {
        Sym2 {
            xx: 2.0 * a.re * b.re,
            xy: a.re * b.im + a.im * b.re,
            yy: 2.0 * a.im * b.im,
        }
    }

    /// a aᵀ.
    pub(crate) fn outer(a: C64) -> Sym2 {
        Sym2 {
            xx: a.re * a.re,
            xy: a.re * a.im,
            yy: a.im * a.im,
        }
    }

    pub(crate) fn identity(s: f64) -> Sym2 {
        Sym2 {
            xx: s,
            xy: 0.0,
            yy: s,
        }
    }
}

/// φ and ∇φ at one point (gradient as the complex number ∂φ/∂x + i ∂φ/∂y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavValue {
    pub phi: f64,
    pub grad: C64,
}

/// φ, ∇φ and the Hessian at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavJet {
    pub phi: f64,
    pub grad: C64,
    pub hessian: Sym2,
}

/// A Koditschek–Rimon navigation function on a sphere world, for one goal and exponent.
///
/// Cheap to build (it copies the disks); changing the goal is [`NavigationFunction::set_goal`].
#[derive(Clone, Debug, PartialEq)]
pub struct NavigationFunction {
    /// Obstacle centres and squared radii.
    centers: Vec<C64>,
    radii_sq: Vec<f64>,
    radii: Vec<f64>,
    goal: C64,
    k: u32,
    /// β(q_d)^{1/k}: φ ≈ |q − q_d|² / β(q_d)^{1/k} near the goal.
    goal_beta_root: f64,
}

impl NavigationFunction {
    /// The navigation function of `world` for the goal `goal` (a sphere-world point in the open
    /// free space) and exponent `k` (1..=[`MAX_EXPONENT`]; [`DEFAULT_EXPONENT`] is 6).
    pub fn new(world: &SphereWorld, goal: C64, k: u32) -> Result<Self, NavigationError> {
        validate_world(world)?;
        let mut nav = NavigationFunction {
            centers: world.obstacles.iter().map(|d| d.center).collect(),
            radii_sq: world
                .obstacles
                .iter()
                .map(|d| d.radius * d.radius)
                .collect(),
            radii: world.obstacles.iter().map(|d| d.radius).collect(),
            goal,
            k: DEFAULT_EXPONENT,
            goal_beta_root: 1.0,
        };
        nav.set_exponent(k)?;
        nav.set_goal(goal)?;
        Ok(nav)
    }

    /// Moves the goal (a sphere-world point in the open free space).
    pub fn set_goal(&mut self, goal: C64) -> Result<(), NavigationError> {
        let (boundary, clearance) = self.min_clearance(goal);
        if clearance.is_nan() || clearance <= 0.0 {
            return Err(NavigationError::GoalNotInFreeSpace {
                goal,
                boundary,
                clearance,
            });
        }
        self.goal = goal;
        self.goal_beta_root = self.beta(goal).powf(1.0 / self.k as f64);
        Ok(())
    }

    /// Changes the exponent k (1..=[`MAX_EXPONENT`]).
    pub fn set_exponent(&mut self, k: u32) -> Result<(), NavigationError> {
        if !(1..=MAX_EXPONENT).contains(&k) {
            return Err(NavigationError::InvalidExponent { k });
        }
        self.k = k;
        self.goal_beta_root = self.beta(self.goal).powf(1.0 / k as f64);
        Ok(())
    }

    /// The goal q_d.
    pub fn goal(&self) -> C64 {
        self.goal
    }

    /// The exponent k.
    pub fn exponent(&self) -> u32 {
        self.k
    }

    /// Number of obstacles M.
    pub fn obstacle_count(&self) -> usize {
        self.centers.len()
    }

    /// The sphere world this function lives on.
    pub fn sphere_world(&self) -> SphereWorld {
        SphereWorld {
            obstacles: self
                .centers
                .iter()
                .zip(&self.radii)
                .map(|(&center, &radius)| Disk { center, radius })
                .collect(),
        }
    }

    /// The Hessian of φ at the goal is this number times the identity: 2 / β(q_d)^{1/k}.
    pub fn goal_curvature(&self) -> f64 {
        2.0 / self.goal_beta_root
    }

    /// The smallest signed clearance of `q` from a sphere-world boundary, and that boundary.
    pub fn min_clearance(&self, q: C64) -> (BoundaryRole, f64) {
        let mut best = (BoundaryRole::Outer, 1.0 - q.norm());
        for (i, (&c, &r)) in self.centers.iter().zip(&self.radii).enumerate() {
            let d = (q - c).norm() - r;
            if d < best.1 {
                best = (BoundaryRole::Obstacle(i), d);
            }
        }
        best
    }

    /// The obstacle function β(q) = Π β_i (clamped factors).
    pub fn beta(&self, q: C64) -> f64 {
        let mut beta = (1.0 - q.norm_sqr()).max(0.0);
        for (&c, &r2) in self.centers.iter().zip(&self.radii_sq) {
            beta *= ((q - c).norm_sqr() - r2).max(0.0);
        }
        beta
    }

    /// φ(q) alone.
    pub fn value(&self, q: C64) -> f64 {
        let gamma = (q - self.goal).norm_sqr();
        let beta = self.beta(q);
        if beta <= 0.0 {
            return 1.0;
        }
        let s = gamma.powi(self.k as i32) + beta;
        gamma * s.powf(-1.0 / self.k as f64)
    }

    /// φ(q) and ∇φ(q): the hot path of every controller.
    #[inline]
    pub fn eval(&self, q: C64) -> NavValue {
        self.eval_parts(q).0
    }

    /// φ(q), ∇φ(q) and 1 − φ(q) computed without cancellation: where β/s < 1/2 (φ > 2^{−1/k},
    /// up to within ulps of 1: far from the goal on a large map 1 − φ can be 1e-9, where 1 − φ
    /// from φ keeps 7 digits) as 1 − (1 − β/s)^{1/k} = −expm1(ln1p(−β/s)/k); elsewhere 1 − φ
    /// has all its digits (and ln1p of a number near −1 would not).
    #[inline]
    pub fn eval_complement(&self, q: C64) -> (NavValue, f64) {
        let (value, beta, s) = self.eval_parts(q);
        let ratio = beta / s;
        let complement = if beta <= 0.0 {
            0.0
        } else if ratio < 0.5 {
            -((-ratio).ln_1p() / self.k as f64).exp_m1()
        } else {
            1.0 - value.phi
        };
        (value, complement)
    }

    /// φ, ∇φ, β and s = γᵏ + β.
    #[inline(always)]
    fn eval_parts(&self, q: C64) -> (NavValue, f64, f64) {
        // β and ∇β by the product rule, one factor at a time.
        let mut beta = (1.0 - q.norm_sqr()).max(0.0);
        let mut grad_beta = -2.0 * q;
        for (&c, &r2) in self.centers.iter().zip(&self.radii_sq) {
            let d = q - c;
            let b = (d.norm_sqr() - r2).max(0.0);
            grad_beta = grad_beta * b + 2.0 * beta * d;
            beta *= b;
        }
        let k = self.k as f64;
        let dq = q - self.goal;
        let gamma = dq.norm_sqr();
        let s = gamma.powi(self.k as i32) + beta;
        let a = s.powf(-1.0 / k); // s^{−1/k}
        // β = 0 only on or outside a boundary, where φ = γ/γ: make that exactly 1.
        let phi = if beta > 0.0 { gamma * a } else { 1.0 };
        let grad = (a / s) * (2.0 * beta * dq - (gamma / k) * grad_beta);
        (NavValue { phi, grad }, beta, s)
    }

    /// φ(q), ∇φ(q) and the Hessian (analytic; meant for the open free space).
    ///
    /// ```text
    /// s = γᵏ + β,  a = s^{−1/k},  ∇s = kγ^{k−1}∇γ + ∇β,
    /// Hs = 2kγ^{k−1} I + k(k−1)γ^{k−2} ∇γ∇γᵀ + Hβ,
    /// Hφ = 2a I − (a/(ks)) (∇γ∇sᵀ + ∇s∇γᵀ) + γ ( −(a/(ks)) Hs + a(k+1)/(k²s²) ∇s∇sᵀ ).
    /// ```
    pub fn jet(&self, q: C64) -> NavJet {
        // Product rule for β, ∇β, Hβ: (P, G, H) ← (P b, G b + P g, H b + G gᵀ + g Gᵀ + P Hb).
        let mut beta = (1.0 - q.norm_sqr()).max(0.0);
        let mut grad_beta = -2.0 * q;
        let mut hess_beta = Sym2::identity(-2.0);
        for (&c, &r2) in self.centers.iter().zip(&self.radii_sq) {
            let d = q - c;
            let b = (d.norm_sqr() - r2).max(0.0);
            let g = 2.0 * d;
            hess_beta = hess_beta
                .scaled(b)
                .add(Sym2::sym_outer(grad_beta, g))
                .add(Sym2::identity(2.0 * beta));
            grad_beta = grad_beta * b + beta * g;
            beta *= b;
        }
        let k = self.k as f64;
        let dq = q - self.goal;
        let grad_gamma = 2.0 * dq;
        let gamma = dq.norm_sqr();
        let gamma_km1 = gamma.powi(self.k as i32 - 1);
        let s = gamma_km1 * gamma + beta;
        let a = s.powf(-1.0 / k);
        let phi = if beta > 0.0 { gamma * a } else { 1.0 };
        let grad = (a / s) * (beta * grad_gamma - (gamma / k) * grad_beta);

        let grad_s = k * gamma_km1 * grad_gamma + grad_beta;
        let mut hess_s = Sym2::identity(2.0 * k * gamma_km1).add(hess_beta);
        if self.k >= 2 {
            let gamma_km2 = gamma.powi(self.k as i32 - 2);
            hess_s = hess_s.add(Sym2::outer(grad_gamma).scaled(k * (k - 1.0) * gamma_km2));
        }
        let c1 = a / (k * s);
        let hess_a = hess_s
            .scaled(-c1)
            .add(Sym2::outer(grad_s).scaled(a * (k + 1.0) / (k * k * s * s)));
        let hessian = Sym2::identity(2.0 * a)
            .add(Sym2::sym_outer(grad_gamma, grad_s).scaled(-c1))
            .add(hess_a.scaled(gamma));
        NavJet { phi, grad, hessian }
    }
}

pub(crate) fn validate_world(world: &SphereWorld) -> Result<(), NavigationError> {
    let bad = |i: usize, d: &Disk, defect| NavigationError::InvalidObstacle {
        obstacle: i,
        center: d.center,
        radius: d.radius,
        defect,
    };
    for (i, d) in world.obstacles.iter().enumerate() {
        if !(d.radius > 0.0 && d.radius.is_finite()) {
            return Err(bad(i, d, ObstacleDefect::NonPositiveRadius));
        }
        let reach = d.center.norm() + d.radius;
        if reach.is_nan() || reach >= 1.0 {
            return Err(bad(i, d, ObstacleDefect::NotInsideUnitDisk));
        }
        for (j, e) in world.obstacles.iter().enumerate().take(i) {
            let gap = (d.center - e.center).norm() - (d.radius + e.radius);
            if gap.is_nan() || gap <= 0.0 {
                return Err(bad(i, d, ObstacleDefect::Overlaps(j)));
            }
        }
    }
    Ok(())
}
