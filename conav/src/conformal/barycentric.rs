//! Barycentric Cauchy formulas: values of a holomorphic function inside a bounded domain
//! from its values at the boundary nodes.
//!
//! ```text
//! F(z) ≈ Σ_j w_j F_j/(η_j − z) / Σ_j w_j/(η_j − z),   w_j = η′(s_j)
//! ```
//!
//! Unlike the plain trapezoidal Cauchy integral (O(1) error within a node spacing of Γ), the
//! quotient form stays accurate close to the boundary, because the quadrature errors of
//! numerator and denominator cancel (MATH-NOTES: 1e-15 down to 1e-8 from Γ). The same
//! denominator serves the derivative, interpolated from the boundary values of F′.

use crate::C64;

/// A holomorphic function and its derivative, interpolated from boundary nodes.
///
/// Stored as separate real arrays (structure of arrays) so the inner loop vectorises.
#[derive(Clone, Debug)]
pub struct Barycentric {
    x: Vec<f64>,
    y: Vec<f64>,
    wr: Vec<f64>,
    wi: Vec<f64>,
    fr: Vec<f64>,
    fi: Vec<f64>,
    dr: Vec<f64>,
    di: Vec<f64>,
}

impl Barycentric {
    /// `nodes` η_j, `weights` η′(s_j) (any common scale), boundary `values` F(η_j) and
    /// `derivs` F′(η_j), all of one length.
    pub fn new(nodes: Vec<C64>, weights: Vec<C64>, values: Vec<C64>, derivs: Vec<C64>) -> Self {
        let n = nodes.len();
        assert!(
            weights.len() == n && values.len() == n && derivs.len() == n,
            "lengths: nodes {n}, weights {}, values {}, derivs {}",
            weights.len(),
            values.len(),
            derivs.len()
        );
        let re = |v: &[C64]| v.iter().map(|c| c.re).collect::<Vec<f64>>();
        let im = |v: &[C64]| v.iter().map(|c| c.im).collect::<Vec<f64>>();
        Barycentric {
            x: re(&nodes),
            y: im(&nodes),
            wr: re(&weights),
            wi: im(&weights),
            fr: re(&values),
            fi: im(&values),
            dr: re(&derivs),
            di: im(&derivs),
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The nodes η_j.
    pub fn nodes(&self) -> impl Iterator<Item = C64> + '_ {
        self.x.iter().zip(&self.y).map(|(&x, &y)| C64::new(x, y))
    }

    /// (F(z), F′(z)) for z inside the domain or on its boundary.
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU supports the features `eval_avx2` is compiled for.
                return unsafe { self.eval_avx2(z) };
            }
        }
        self.eval_portable(z)
    }

    /// The same sums with explicit 4-wide AVX2 + FMA vectors (chosen at run time: the
    /// compiler does not vectorise the portable loop, whose division dominates).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn eval_avx2(&self, z: C64) -> (C64, C64) {
        use std::arch::x86_64::*;
        let n = self.x.len();
        let chunks = n / 4;
        // SAFETY (all loads): every array has length n and c·4 + 3 < n for c < chunks.
        unsafe {
            let zr = _mm256_set1_pd(z.re);
            let zi = _mm256_set1_pd(z.im);
            let one = _mm256_set1_pd(1.0);
            let mut acc = [_mm256_setzero_pd(); 6];
            let load = |v: &[f64], c: usize| _mm256_loadu_pd(v.as_ptr().add(4 * c));
            for c in 0..chunks {
                let ex = _mm256_sub_pd(load(&self.x, c), zr);
                let ey = _mm256_sub_pd(load(&self.y, c), zi);
                let inv = _mm256_div_pd(one, _mm256_fmadd_pd(ex, ex, _mm256_mul_pd(ey, ey)));
                let (wr, wi) = (load(&self.wr, c), load(&self.wi, c));
                let qr = _mm256_mul_pd(_mm256_fmadd_pd(wr, ex, _mm256_mul_pd(wi, ey)), inv);
                let qi = _mm256_mul_pd(_mm256_fmsub_pd(wi, ex, _mm256_mul_pd(wr, ey)), inv);
                let (fr, fi) = (load(&self.fr, c), load(&self.fi, c));
                let (dr, di) = (load(&self.dr, c), load(&self.di, c));
                acc[0] = _mm256_add_pd(acc[0], qr);
                acc[1] = _mm256_add_pd(acc[1], qi);
                acc[2] = _mm256_add_pd(acc[2], _mm256_fmsub_pd(qr, fr, _mm256_mul_pd(qi, fi)));
                acc[3] = _mm256_add_pd(acc[3], _mm256_fmadd_pd(qr, fi, _mm256_mul_pd(qi, fr)));
                acc[4] = _mm256_add_pd(acc[4], _mm256_fmsub_pd(qr, dr, _mm256_mul_pd(qi, di)));
                acc[5] = _mm256_add_pd(acc[5], _mm256_fmadd_pd(qr, di, _mm256_mul_pd(qi, dr)));
            }
            let mut sums = [0.0f64; 6];
            for (s, a) in sums.iter_mut().zip(acc) {
                let mut lanes = [0.0f64; 4];
                _mm256_storeu_pd(lanes.as_mut_ptr(), a);
                *s = lanes.iter().sum();
            }
            for j in 4 * chunks..n {
                for (s, v) in sums.iter_mut().zip(self.term(j, z)) {
                    *s += v;
                }
            }
            self.finish(z, sums)
        }
    }

    #[inline(always)]
    fn eval_portable(&self, z: C64) -> (C64, C64) {
        // Six sums in LANES independent partial accumulators over fixed-size chunks:
        // floating-point addition is not associative, so one accumulator would force a serial
        // loop; fixed-size lanes let the compiler use SIMD registers.
        const LANES: usize = 4;
        let n = self.x.len();
        let chunks = n / LANES;
        let lane = |v: &[f64], c: usize| -> [f64; LANES] {
            v[c * LANES..(c + 1) * LANES]
                .try_into()
                .expect("chunk of LANES")
        };
        let mut acc = [[0.0f64; LANES]; 6];
        for c in 0..chunks {
            let (x, y) = (lane(&self.x, c), lane(&self.y, c));
            let (wr, wi) = (lane(&self.wr, c), lane(&self.wi, c));
            let (fr, fi) = (lane(&self.fr, c), lane(&self.fi, c));
            let (dr, di) = (lane(&self.dr, c), lane(&self.di, c));
            for l in 0..LANES {
                let ex = x[l] - z.re;
                let ey = y[l] - z.im;
                let inv = 1.0 / (ex * ex + ey * ey);
                let qr = (wr[l] * ex + wi[l] * ey) * inv;
                let qi = (wi[l] * ex - wr[l] * ey) * inv;
                acc[0][l] += qr;
                acc[1][l] += qi;
                acc[2][l] += qr * fr[l] - qi * fi[l];
                acc[3][l] += qr * fi[l] + qi * fr[l];
                acc[4][l] += qr * dr[l] - qi * di[l];
                acc[5][l] += qr * di[l] + qi * dr[l];
            }
        }
        for j in chunks * LANES..n {
            let t = self.term(j, z);
            for (a, v) in acc.iter_mut().zip(t) {
                a[0] += v;
            }
        }
        self.finish(z, acc.map(|a| a.iter().sum::<f64>()))
    }

    /// The quotients from the six sums (den, F·den, F′·den as re/im pairs).
    #[inline(always)]
    fn finish(&self, z: C64, sums: [f64; 6]) -> (C64, C64) {
        let den = C64::new(sums[0], sums[1]);
        if !(den.re.is_finite() && den.im.is_finite()) {
            // z is a node (or so close that a weight overflowed): return that node's values.
            return self.at_nearest_node(z);
        }
        (
            C64::new(sums[2], sums[3]) / den,
            C64::new(sums[4], sums[5]) / den,
        )
    }

    /// The six real terms of node j: q = w/(η − z) = w·conj(d)/|d|² (d = η − z), q·F, q·F′.
    #[inline(always)]
    fn term(&self, j: usize, z: C64) -> [f64; 6] {
        let ex = self.x[j] - z.re;
        let ey = self.y[j] - z.im;
        let inv = 1.0 / (ex * ex + ey * ey);
        let qr = (self.wr[j] * ex + self.wi[j] * ey) * inv;
        let qi = (self.wi[j] * ex - self.wr[j] * ey) * inv;
        [
            qr,
            qi,
            qr * self.fr[j] - qi * self.fi[j],
            qr * self.fi[j] + qi * self.fr[j],
            qr * self.dr[j] - qi * self.di[j],
            qr * self.di[j] + qi * self.dr[j],
        ]
    }

    #[cold]
    fn at_nearest_node(&self, z: C64) -> (C64, C64) {
        let j = (0..self.x.len())
            .min_by(|&a, &b| {
                let da = (self.x[a] - z.re).hypot(self.y[a] - z.im);
                let db = (self.x[b] - z.re).hypot(self.y[b] - z.im);
                da.total_cmp(&db)
            })
            .expect("non-empty node set");
        (
            C64::new(self.fr[j], self.fi[j]),
            C64::new(self.dr[j], self.di[j]),
        )
    }
}
