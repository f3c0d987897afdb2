//! The generalized Neumann kernel and the Riemann–Hilbert problem it solves.
//!
//! For a boundary Γ with nodes η_j = η(s_j), s_j = 2πj/n, and a function A on Γ:
//!
//! ```text
//! K(s, t) = (1/π) · A(s)/A(t) · η′(t)/(η(t) − η(s))
//! N = Im K,   M = Re K = −(1/2π)·cot((s − t)/2) + M₁
//! ```
//!
//! Riemann–Hilbert problem: find f holomorphic in the domain, υ real and a constant c with
//! `A f = μ + c + iυ` on Γ for a given real μ. Then `(I − N) υ = −M μ` and
//! `c = [M υ − (I − N) μ] / 2` (a constant function; its spread is a free accuracy check).
//! See MATH-NOTES.md ("Simply connected maps") for the derivation and the paper's misprints.
//!
//! Discretisation: Nyström with the trapezoidal rule; the cot part of M is applied spectrally
//! ([`Spectral::conjugate_neg`]). The diagonals of N and M₁ are set from the exact row sums
//! `N·1 = −1`, `M₁·1 = 0` (singularity subtraction), so no second derivative of the boundary is
//! needed: a carried (already mapped) boundary is never differentiated twice, which keeps the
//! Koebe iteration stable.

use std::f64::consts::PI;

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Col, Mat, MatRef};
use rayon::prelude::*;

use super::spectral::Spectral;
use crate::C64;

/// Solution of one Riemann–Hilbert problem on a discretised boundary.
#[derive(Clone, Debug)]
pub struct RhSolution {
    /// υ at the nodes.
    pub upsilon: Vec<f64>,
    /// The constant c (mean of the computed constant function).
    pub c: f64,
    /// max − min of the computed constant function: small when the solve is accurate.
    pub c_spread: f64,
}

/// Solves `A f = μ + c + iυ` on the boundary with nodes `eta`, derivatives `deta` (with
/// respect to s), values `a` of A and data `mu`, all of length `sp.len()`.
///
/// Returns `None` if the computed solution is not finite (degenerate input).
pub fn solve_riemann_hilbert(
    eta: &[C64],
    deta: &[C64],
    a: &[C64],
    mu: &[f64],
    sp: &Spectral,
    cache: &mut LuCache,
) -> Option<RhSolution> {
    let n = sp.len();
    assert!(
        eta.len() == n && deta.len() == n && a.len() == n && mu.len() == n,
        "lengths: eta {}, deta {}, a {}, mu {}, plan {n}",
        eta.len(),
        deta.len(),
        a.len(),
        mu.len()
    );
    let h = 2.0 * PI / n as f64;
    // cot((s_i − s_j)/2) depends only on (i − j) mod n.
    let cot: Vec<f64> = (0..n)
        .map(|d| {
            if d == 0 {
                0.0
            } else {
                1.0 / (PI * d as f64 / n as f64).tan()
            }
        })
        .collect();
    // g_j = h/π · η′_j / A_j, so that h·K(s_i, s_j) = A_i·g_j/(η_j − η_i).
    let g: Vec<C64> = deta.iter().zip(a).map(|(d, a)| d / a * (h / PI)).collect();
    let row = Row {
        eta,
        a,
        g: &g,
        cot: &cot,
        h,
    };

    // Row i of I − N is stored as column i (the transpose, column-major), so rows are
    // assembled independently in parallel; the same pass accumulates (M₁μ)_i, so M₁ is never
    // stored.
    let mut at = vec![0.0f64; n * n];
    let mut m1_mu = vec![0.0f64; n];
    at.par_chunks_mut(n)
        .zip(m1_mu.par_iter_mut())
        .enumerate()
        .for_each(|(i, (col, m1_mu_i))| {
            *m1_mu_i = row.assemble(i, col, mu);
        });
    let at = MatRef::from_column_major_slice(&at, n, n);

    let mut rhs = sp.conjugate_neg(mu);
    for (r, m) in rhs.iter_mut().zip(&m1_mu) {
        *r = -(*r + m);
    }
    let upsilon = cache.solve(at, &rhs);

    // c = [M υ − (I − N) μ] / 2 is a constant function: evaluate it on a sample of rows (M₁
    // rows recomputed on the fly); the mean is c, the spread an accuracy check.
    let conj_ups = sp.conjugate_neg(&upsilon);
    let samples = C_SAMPLES.min(n);
    let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for k in 0..samples {
        let i = k * n / samples;
        let a_mu: f64 = at.col(i).iter().zip(mu).map(|(x, m)| x * m).sum();
        let cv = 0.5 * (conj_ups[i] + row.m1_dot(i, &upsilon) - a_mu);
        lo = lo.min(cv);
        hi = hi.max(cv);
        sum += cv;
    }
    let c = sum / samples as f64;
    let finite = c.is_finite() && upsilon.iter().all(|u| u.is_finite());
    finite.then_some(RhSolution {
        upsilon,
        c,
        c_spread: hi - lo,
    })
}

/// A factorisation of I − N kept from an earlier solve on the same boundary.
///
/// In the Koebe iteration a boundary's matrix changes from one sweep to the next by about the
/// change of the iteration, so after the first sweeps the previous LU factors are an excellent
/// approximate inverse: iterative refinement with them (residuals with the new matrix) reaches
/// the new solution to rounding in a few O(n²) steps instead of an O(n³) factorisation. When
/// the refinement does not contract fast enough, the matrix is factored afresh.
#[derive(Default)]
pub struct LuCache {
    lu: Option<PartialPivLu<f64>>,
    /// Fresh factorisations done.
    pub factorizations: usize,
    /// Solves answered by refinement with kept factors.
    pub reuses: usize,
}

impl std::fmt::Debug for LuCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LuCache")
            .field("factored", &self.lu.is_some())
            .field("factorizations", &self.factorizations)
            .field("reuses", &self.reuses)
            .finish()
    }
}

/// Refinement steps tried with kept factors before factoring afresh.
const MAX_REFINEMENTS: usize = 8;
/// Each refinement step must shrink the correction at least this much.
const REFINE_CONTRACTION: f64 = 0.25;

impl LuCache {
    /// Solves A x = b where `at` holds Aᵀ (column-major).
    fn solve(&mut self, at: MatRef<'_, f64>, b: &[f64]) -> Vec<f64> {
        let n = b.len();
        if let Some(lu) = &self.lu
            && let Some(x) = refine(lu, at, b)
        {
            self.reuses += 1;
            return x;
        }
        let lu = at.partial_piv_lu();
        let mut sol = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        lu.solve_transpose_in_place(sol.as_mut());
        self.lu = Some(lu);
        self.factorizations += 1;
        (0..n).map(|i| sol[(i, 0)]).collect()
    }
}

/// Iterative refinement of A x = b with approximate factors `lu` (of an earlier Aᵀ); `None`
/// if it does not converge to rounding quickly.
fn refine(lu: &PartialPivLu<f64>, at: MatRef<'_, f64>, b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let b = Col::<f64>::from_fn(n, |i| b[i]);
    let mut x = lu.solve_transpose(&b);
    let scale = x
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let mut previous = f64::INFINITY;
    for _ in 0..MAX_REFINEMENTS {
        // r = b − A x with A = atᵀ (a dense matrix-vector product).
        let r = &b - at.transpose() * &x;
        let d = lu.solve_transpose(&r);
        let size = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        x += &d;
        if size <= 4.0 * f64::EPSILON * scale {
            return Some(x.iter().copied().collect());
        }
        if size > REFINE_CONTRACTION * previous {
            return None;
        }
        previous = size;
    }
    None
}

/// Rows at which the constant c is evaluated.
const C_SAMPLES: usize = 16;

/// What one row of the discretised kernels needs.
struct Row<'a> {
    eta: &'a [C64],
    a: &'a [C64],
    g: &'a [C64],
    cot: &'a [f64],
    h: f64,
}

impl Row<'_> {
    /// h·K(s_i, s_j) for j ≠ i.
    #[inline(always)]
    fn kernel(&self, i: usize, j: usize) -> C64 {
        self.a[i] * self.g[j] / (self.eta[j] - self.eta[i])
    }

    /// h·M₁(s_i, s_j) for j ≠ i: the real part with the cot singularity removed.
    #[inline(always)]
    fn m1(&self, i: usize, j: usize, q: C64) -> f64 {
        let n = self.eta.len();
        q.re + self.cot[(i + n - j) % n] * (self.h / (2.0 * PI))
    }

    /// Writes row i of I − N into `out` (diagonal from the row sum N·1 = −1) and returns
    /// (M₁ f)_i (diagonal from M₁·1 = 0).
    fn assemble(&self, i: usize, out: &mut [f64], f: &[f64]) -> f64 {
        let (mut n_sum, mut m1_sum, mut m1_f) = (0.0, 0.0, 0.0);
        for j in 0..out.len() {
            if j == i {
                continue;
            }
            let q = self.kernel(i, j);
            let m = self.m1(i, j, q);
            out[j] = -q.im;
            n_sum += q.im;
            m1_sum += m;
            m1_f += m * f[j];
        }
        // N_ii = −1 − Σ_{j≠i} N_ij, so (I − N)_ii = 2 + Σ_{j≠i} N_ij; M₁_ii = −Σ_{j≠i} M₁_ij.
        out[i] = 2.0 + n_sum;
        m1_f - m1_sum * f[i]
    }

    /// (M₁ f)_i, recomputing row i.
    fn m1_dot(&self, i: usize, f: &[f64]) -> f64 {
        let (mut m1_sum, mut m1_f) = (0.0, 0.0);
        for (j, &fj) in f.iter().enumerate() {
            if j != i {
                let m = self.m1(i, j, self.kernel(i, j));
                m1_sum += m;
                m1_f += m * fj;
            }
        }
        m1_f - m1_sum * f[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ellipse's nodes and derivatives with respect to s.
    fn ellipse(n: usize, b: f64) -> (Vec<C64>, Vec<C64>) {
        (0..n)
            .map(|j| {
                let s = 2.0 * PI * j as f64 / n as f64;
                (
                    C64::new(2.0 * s.cos(), b * s.sin()),
                    C64::new(-2.0 * s.sin(), b * s.cos()),
                )
            })
            .unzip()
    }

    #[test]
    fn kept_factors_answer_a_changed_matrix_and_useless_ones_are_replaced() {
        let n = 256;
        let sp = Spectral::new(n);
        let solve = |b: f64, cache: &mut LuCache| {
            let (eta, deta) = ellipse(n, b);
            let mu: Vec<f64> = eta.iter().map(|a| -a.norm().ln()).collect();
            solve_riemann_hilbert(&eta, &deta, &eta, &mu, &sp, cache).expect("solves")
        };
        let mut kept = LuCache::default();
        solve(1.0, &mut kept);
        // A 2 % change of the ellipse: answered with the kept factors, equal to a fresh solve.
        let reused = solve(1.02, &mut kept);
        assert_eq!((kept.factorizations, kept.reuses), (1, 1));
        let fresh = solve(1.02, &mut LuCache::default());
        let err = reused
            .upsilon
            .iter()
            .zip(&fresh.upsilon)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            err < 1e-13,
            "kept factors: υ differs from a fresh solve by {err:e}"
        );
        assert!((reused.c - fresh.c).abs() < 1e-13);
        // Factors of a very different curve do not reach rounding: factored afresh.
        solve(0.01, &mut kept);
        assert_eq!(kept.factorizations, 2);
    }
}
