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

use super::cauchy::{Kernel, detect, dispatch};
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
    // h/(2π)·cot((s_i − s_j)/2) depends only on (i − j) mod n; stored reversed and doubled,
    // so that row i reads it at n − i + j, increasing with j.
    let scale = h / (2.0 * PI);
    let cot: Vec<f64> = (0..2 * n)
        .map(|v| match (2 * n - v) % n {
            0 => 0.0,
            d => scale / (PI * d as f64 / n as f64).tan(),
        })
        .collect();
    // g_j = h/π · η′_j / A_j, so that h·K(s_i, s_j) = A_i·g_j/(η_j − η_i).
    let g: Vec<C64> = deta.iter().zip(a).map(|(d, a)| d / a * (h / PI)).collect();
    let row = Row {
        eta_re: eta.iter().map(|z| z.re).collect(),
        eta_im: eta.iter().map(|z| z.im).collect(),
        g_re: g.iter().map(|z| z.re).collect(),
        g_im: g.iter().map(|z| z.im).collect(),
        eta,
        a,
        cot,
        kernel: detect(),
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

/// What one row of the discretised kernels needs: nodes and g by components (the row loop
/// is laid out for SIMD), the reversed cot table, the instruction set to use.
struct Row<'a> {
    eta: &'a [C64],
    a: &'a [C64],
    eta_re: Vec<f64>,
    eta_im: Vec<f64>,
    g_re: Vec<f64>,
    g_im: Vec<f64>,
    /// h/(2π)·cot((s_i − s_j)/2) at index n − i + j.
    cot: Vec<f64>,
    kernel: Kernel,
}

impl Row<'_> {
    /// Writes row i of I − N into `out` (diagonal from the row sum N·1 = −1) and returns
    /// (M₁ f)_i (diagonal from M₁·1 = 0).
    fn assemble(&self, i: usize, out: &mut [f64], f: &[f64]) -> f64 {
        let n = self.eta.len();
        let (z, a) = (self.eta[i], self.a[i]);
        let cot = &self.cot[n - i..2 * n - i];
        let mut sums = Sums::default();
        // Columns j < i, then j > i: the diagonal is left out of the loops.
        for range in [0..i, i + 1..n] {
            let span = Span {
                eta_re: &self.eta_re[range.clone()],
                eta_im: &self.eta_im[range.clone()],
                g_re: &self.g_re[range.clone()],
                g_im: &self.g_im[range.clone()],
                cot: &cot[range.clone()],
                f: &f[range.clone()],
            };
            let out = &mut out[range];
            let part = dispatch!(self.kernel, row_span(
                span: &Span<'_> = &span, out: &mut [f64] = out, z: C64 = z, a: C64 = a
            ) -> Sums);
            sums.n += part.n;
            sums.m1 += part.m1;
            sums.m1_f += part.m1_f;
        }
        // N_ii = −1 − Σ_{j≠i} N_ij, so (I − N)_ii = 2 + Σ_{j≠i} N_ij; M₁_ii = −Σ_{j≠i} M₁_ij.
        out[i] = 2.0 + sums.n;
        sums.m1_f - sums.m1 * f[i]
    }

    /// (M₁ f)_i, recomputing row i.
    fn m1_dot(&self, i: usize, f: &[f64]) -> f64 {
        let mut scratch = vec![0.0; f.len()];
        self.assemble(i, &mut scratch, f)
    }
}

/// One contiguous run of columns of a row.
struct Span<'a> {
    eta_re: &'a [f64],
    eta_im: &'a [f64],
    g_re: &'a [f64],
    g_im: &'a [f64],
    cot: &'a [f64],
    f: &'a [f64],
}

/// Σ N_ij, Σ M₁_ij and Σ M₁_ij f_j over a run of columns.
#[derive(Clone, Copy, Default)]
struct Sums {
    n: f64,
    m1: f64,
    m1_f: f64,
}

/// Columns per step of [`row_span`]: independent partial sums the compiler keeps in vectors.
const ROW_LANES: usize = 8;

/// Writes −N_ij = −Im(A_i g_j/(η_j − z)) for the columns of `span` into `out` and returns
/// the sums of N_ij, of M₁_ij = Re(A_i g_j/(η_j − z)) + cot_ij and of M₁_ij f_j.
#[inline(always)]
fn row_span(span: &Span<'_>, out: &mut [f64], z: C64, a: C64) -> Sums {
    let len = out.len();
    let (er, ei, gr, gi) = (
        &span.eta_re[..len],
        &span.eta_im[..len],
        &span.g_re[..len],
        &span.g_im[..len],
    );
    let (cot, f) = (&span.cot[..len], &span.f[..len]);
    let mut acc = [[0.0f64; ROW_LANES]; 3];
    // One column j into partial sum `lane` (a macro, so that the loop body is inlined).
    macro_rules! column {
        ($j:expr, $lane:expr) => {{
            let (j, lane) = ($j, $lane);
            // A_i g_j / d with d = η_j − z, as A_i g_j conj(d) / |d|².
            let (dr, di) = (er[j] - z.re, ei[j] - z.im);
            let (pr, pi) = (a.re * gr[j] - a.im * gi[j], a.re * gi[j] + a.im * gr[j]);
            let inv = 1.0 / (dr * dr + di * di);
            let qr = (pr * dr + pi * di) * inv;
            let qi = (pi * dr - pr * di) * inv;
            let m = qr + cot[j];
            out[j] = -qi;
            acc[0][lane] += qi;
            acc[1][lane] += m;
            acc[2][lane] += m * f[j];
        }};
    }
    let full = len - len % ROW_LANES;
    for base in (0..full).step_by(ROW_LANES) {
        for lane in 0..ROW_LANES {
            column!(base + lane, lane);
        }
    }
    for j in full..len {
        column!(j, 0);
    }
    let total = |v: &[f64; ROW_LANES]| v.iter().sum::<f64>();
    Sums {
        n: total(&acc[0]),
        m1: total(&acc[1]),
        m1_f: total(&acc[2]),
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
    fn assembled_rows_are_the_kernel_entries() {
        // n = 37: runs of every length mod 8 on both sides of the diagonal.
        let n = 37;
        let (eta, deta) = ellipse(n, 0.7);
        let a: Vec<C64> = eta.iter().map(|z| z - C64::new(0.1, 0.05)).collect();
        let f: Vec<f64> = (0..n).map(|j| (j as f64 * 0.3).sin()).collect();
        let h = 2.0 * PI / n as f64;
        let g: Vec<C64> = deta.iter().zip(&a).map(|(d, a)| d / a * (h / PI)).collect();
        let scale = h / (2.0 * PI);
        let row = Row {
            eta_re: eta.iter().map(|z| z.re).collect(),
            eta_im: eta.iter().map(|z| z.im).collect(),
            g_re: g.iter().map(|z| z.re).collect(),
            g_im: g.iter().map(|z| z.im).collect(),
            eta: &eta,
            a: &a,
            cot: (0..2 * n)
                .map(|v| match (2 * n - v) % n {
                    0 => 0.0,
                    d => scale / (PI * d as f64 / n as f64).tan(),
                })
                .collect(),
            kernel: detect(),
        };
        let mut out = vec![0.0; n];
        for i in 0..n {
            let m1_f = row.assemble(i, &mut out, &f);
            let (mut n_sum, mut m1_sum, mut m1_dot) = (0.0, 0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                let q = a[i] * g[j] / (eta[j] - eta[i]);
                let d = (i + n - j) % n;
                let m = q.re + scale / (PI * d as f64 / n as f64).tan();
                assert!((out[j] + q.im).abs() <= 1e-15 * q.norm(), "N[{i}][{j}]");
                n_sum += q.im;
                m1_sum += m;
                m1_dot += m * f[j];
            }
            assert!((out[i] - 2.0 - n_sum).abs() < 1e-14, "diagonal {i}");
            assert!(
                (m1_f - (m1_dot - m1_sum * f[i])).abs() < 1e-14,
                "M1 f row {i}"
            );
        }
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
