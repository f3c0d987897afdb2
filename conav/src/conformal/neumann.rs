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
use faer::{Col, MatRef};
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
/// Factors are made in single precision and every solve is finished by iterative refinement
/// with double-precision residuals (mixed-precision refinement: the answer is the double
/// solution to rounding as long as cond(A)·ε₃₂ ≪ 1, and the factorisation costs about half).
/// A matrix for which single-precision factors do not reach rounding is factored in double,
/// and so is every later matrix of the same boundary.
///
/// In the Koebe iteration a boundary's matrix changes from one sweep to the next by about the
/// change of the iteration, so after the first sweeps the previous factors are an excellent
/// approximate inverse: refinement with them (residuals with the new matrix) reaches the new
/// solution to rounding in a few O(n²) steps instead of an O(n³) factorisation. When the
/// refinement does not contract fast enough, the matrix is factored afresh.
#[derive(Default)]
pub struct LuCache {
    lu: Option<Factors>,
    /// Single-precision factors failed on this boundary: factor in double from now on.
    double: bool,
    /// Fresh factorisations done.
    pub factorizations: usize,
    /// Solves answered by refinement with kept factors.
    pub reuses: usize,
}

/// LU factors of Aᵀ, in the precision they were made.
enum Factors {
    Single(PartialPivLu<f32>),
    Double(PartialPivLu<f64>),
}

impl Factors {
    /// An approximate solution of A d = r.
    fn solve(&self, r: &Col<f64>) -> Col<f64> {
        match self {
            Factors::Double(lu) => lu.solve_transpose(r),
            Factors::Single(lu) => {
                // Scaled so that small residuals keep their digits in single precision.
                let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if scale == 0.0 || !scale.is_finite() {
                    return r.clone();
                }
                let r32 = Col::<f32>::from_fn(r.nrows(), |i| (r[i] / scale) as f32);
                let d32 = lu.solve_transpose(&r32);
                Col::<f64>::from_fn(r.nrows(), |i| d32[i] as f64 * scale)
            }
        }
    }
}

impl std::fmt::Debug for LuCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LuCache")
            .field("factored", &self.lu.is_some())
            .field("double", &self.double)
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
        let system = System::new(at, b);
        if let Some(lu) = &self.lu
            && let Some(x) = system.refine(lu)
        {
            self.reuses += 1;
            return x;
        }
        self.factorizations += 1;
        if !self.double {
            let single = Factors::Single(at.map(|&v| v as f32).partial_piv_lu());
            if let Some(x) = system.refine(&single) {
                self.lu = Some(single);
                return x;
            }
            self.double = true;
        }
        let double = Factors::Double(at.partial_piv_lu());
        // Fresh double factors: refinement only confirms the direct solution, which stands
        // when refinement cannot improve it (a matrix near singular).
        let x = system
            .refine(&double)
            .unwrap_or_else(|| double.solve(&system.b).iter().copied().collect());
        self.lu = Some(double);
        x
    }
}

/// A x = b with `at` = Aᵀ (column-major), and ‖A‖∞ for the refinement's stopping rule.
struct System<'a> {
    at: MatRef<'a, f64>,
    b: Col<f64>,
    norm: f64,
}

impl<'a> System<'a> {
    fn new(at: MatRef<'a, f64>, b: &[f64]) -> Self {
        // Row i of A is column i of Aᵀ.
        let norm = (0..at.ncols())
            .map(|i| at.col(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        System {
            at,
            b: Col::<f64>::from_fn(b.len(), |i| b[i]),
            norm,
        }
    }

    /// Iterative refinement with approximate factors `lu` (of this or an earlier Aᵀ), until
    /// x is backward stable — ‖b − A x‖∞ ≤ 16 ε ‖A‖∞ ‖x‖∞, as good as a direct solve — or
    /// the corrections reach rounding; `None` if that does not happen quickly.
    fn refine(&self, lu: &Factors) -> Option<Vec<f64>> {
        let max_abs = |v: &Col<f64>| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut x = lu.solve(&self.b);
        let scale = max_abs(&x).max(f64::MIN_POSITIVE);
        let mut previous = f64::INFINITY;
        for _ in 0..MAX_REFINEMENTS {
            // r = b − A x with A = atᵀ (a dense matrix-vector product).
            let r = &self.b - self.at.transpose() * &x;
            if max_abs(&r) <= 16.0 * f64::EPSILON * self.norm * max_abs(&x) {
                return Some(x.iter().copied().collect());
            }
            let d = lu.solve(&r);
            let size = max_abs(&d);
            x += &d;
            if size <= 4.0 * f64::EPSILON * scale {
                return Some(x.iter().copied().collect());
            }
            if size > REFINE_CONTRACTION * previous || !size.is_finite() {
                return None;
            }
            previous = size;
        }
        None
    }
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

    /// Aᵀ (column-major) of A = H·diag(σ)·H with H = I − 2vvᵀ/vᵀv, whose condition number is
    /// σ₀/σₙ₋₁, and the b of the solution x_i = 1 + i/n.
    fn conditioned(sigma: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = sigma.len();
        let v: Vec<f64> = (0..n).map(|i| 1.0 + (i as f64 * 0.7).sin()).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let h = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
        let a = |i: usize, j: usize| (0..n).map(|k| h(i, k) * sigma[k] * h(k, j)).sum::<f64>();
        let at: Vec<f64> = (0..n * n).map(|k| a(k / n, k % n)).collect();
        let x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 / n as f64).collect();
        let b = (0..n)
            .map(|i| (0..n).map(|j| a(i, j) * x[j]).sum())
            .collect();
        (at, b, x)
    }

    #[test]
    fn single_precision_factors_give_double_solutions_and_give_way_when_too_coarse() {
        let n = 40;
        let worst = |got: &[f64], x: &[f64]| {
            got.iter()
                .zip(x)
                .map(|(g, x)| (g - x).abs())
                .fold(0.0, f64::max)
        };
        // cond 10: single-precision factors, refined to double rounding.
        let sigma: Vec<f64> = (0..n).map(|k| 10f64.powf(-(k as f64) / n as f64)).collect();
        let (at, b, x) = conditioned(&sigma);
        let mut cache = LuCache::default();
        let got = cache.solve(MatRef::from_column_major_slice(&at, n, n), &b);
        assert!(matches!(cache.lu, Some(Factors::Single(_))) && !cache.double);
        let err = worst(&got, &x);
        assert!(err < 1e-14, "single factors refined: error {err:e}");
        // cond 1e10: single precision cannot reach rounding, double can (to cond·ε).
        let sigma: Vec<f64> = (0..n)
            .map(|k| 10f64.powf(-10.0 * k as f64 / (n - 1) as f64))
            .collect();
        let (at, b, x) = conditioned(&sigma);
        let mut cache = LuCache::default();
        let got = cache.solve(MatRef::from_column_major_slice(&at, n, n), &b);
        assert!(matches!(cache.lu, Some(Factors::Double(_))) && cache.double);
        assert_eq!(cache.factorizations, 1);
        let err = worst(&got, &x);
        assert!(err < 1e-4, "double factors: error {err:e}");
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
