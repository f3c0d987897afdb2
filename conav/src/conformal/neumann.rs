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

use faer::Mat;
use faer::linalg::solvers::Solve;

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

    // Column-major assembly of I − N (for the solve) and M₁ (for applying M).
    let mut i_minus_n = Mat::<f64>::zeros(n, n);
    let mut m1 = Mat::<f64>::zeros(n, n);
    let mut n_rowsum = vec![0.0; n];
    let mut m1_rowsum = vec![0.0; n];
    for j in 0..n {
        let g = deta[j] / a[j] * (h / PI);
        let eta_j = eta[j];
        let col_n = i_minus_n
            .col_mut(j)
            .try_as_col_major_mut()
            .expect("contiguous column");
        let col_n = col_n.as_slice_mut();
        let col_m = m1
            .col_mut(j)
            .try_as_col_major_mut()
            .expect("contiguous column");
        let col_m = col_m.as_slice_mut();
        for i in 0..n {
            if i == j {
                continue;
            }
            let q = a[i] * g / (eta_j - eta[i]);
            let nij = q.im;
            let mij = q.re + cot[(i + n - j) % n] * (h / (2.0 * PI));
            col_n[i] = -nij;
            col_m[i] = mij;
            n_rowsum[i] += nij;
            m1_rowsum[i] += mij;
        }
    }
    for i in 0..n {
        // N_ii = −1 − Σ_{j≠i} N_ij, so (I − N)_ii = 2 + Σ_{j≠i} N_ij.
        i_minus_n[(i, i)] = 2.0 + n_rowsum[i];
        m1[(i, i)] = -m1_rowsum[i];
    }

    let apply_m = |f: &[f64]| -> Vec<f64> {
        let mut out = sp.conjugate_neg(f);
        mat_vec_add(&m1, f, &mut out);
        out
    };

    let m_mu = apply_m(mu);
    let rhs = Mat::<f64>::from_fn(n, 1, |i, _| -m_mu[i]);
    let lu = i_minus_n.partial_piv_lu();
    let sol = lu.solve(&rhs);
    let upsilon: Vec<f64> = (0..n).map(|i| sol[(i, 0)]).collect();

    // c = [M υ − (I − N) μ] / 2
    let mut c_vec = apply_m(&upsilon);
    let mut a_mu = vec![0.0; n];
    mat_vec_add(&i_minus_n, mu, &mut a_mu);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut sum = 0.0;
    for (cv, am) in c_vec.iter_mut().zip(&a_mu) {
        *cv = 0.5 * (*cv - am);
        lo = lo.min(*cv);
        hi = hi.max(*cv);
        sum += *cv;
    }
    let c = sum / n as f64;
    let finite = c.is_finite() && upsilon.iter().all(|u| u.is_finite());
    finite.then_some(RhSolution {
        upsilon,
        c,
        c_spread: hi - lo,
    })
}

/// out += A·x for a dense column-major matrix.
fn mat_vec_add(a: &Mat<f64>, x: &[f64], out: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        let col = a.col(j).try_as_col_major().expect("contiguous column");
        for (o, &aij) in out.iter_mut().zip(col.as_slice()) {
            *o += aij * xj;
        }
    }
}
