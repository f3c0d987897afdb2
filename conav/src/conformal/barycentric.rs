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
        let n = self.x.len();
        let (x, y) = (&self.x[..n], &self.y[..n]);
        let (wr, wi) = (&self.wr[..n], &self.wi[..n]);
        let (fr, fi) = (&self.fr[..n], &self.fi[..n]);
        let (dr, di) = (&self.dr[..n], &self.di[..n]);
        let (mut den_r, mut den_i) = (0.0, 0.0);
        let (mut f_r, mut f_i) = (0.0, 0.0);
        let (mut d_r, mut d_i) = (0.0, 0.0);
        for j in 0..n {
            // q = w/(η − z) = w·conj(d)/|d|², d = η − z
            let ex = x[j] - z.re;
            let ey = y[j] - z.im;
            let inv = 1.0 / (ex * ex + ey * ey);
            let qr = (wr[j] * ex + wi[j] * ey) * inv;
            let qi = (wi[j] * ex - wr[j] * ey) * inv;
            den_r += qr;
            den_i += qi;
            f_r += qr * fr[j] - qi * fi[j];
            f_i += qr * fi[j] + qi * fr[j];
            d_r += qr * dr[j] - qi * di[j];
            d_i += qr * di[j] + qi * dr[j];
        }
        let den = C64::new(den_r, den_i);
        if !(den.re.is_finite() && den.im.is_finite()) {
            // z is a node (or so close that a weight overflowed): return that node's values.
            return self.at_nearest_node(z);
        }
        (C64::new(f_r, f_i) / den, C64::new(d_r, d_i) / den)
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
