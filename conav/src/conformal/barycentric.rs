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
#[derive(Clone, Debug)]
pub struct Barycentric {
    nodes: Vec<C64>,
    weights: Vec<C64>,
    values: Vec<C64>,
    derivs: Vec<C64>,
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
        Barycentric {
            nodes,
            weights,
            values,
            derivs,
        }
    }

    pub fn nodes(&self) -> &[C64] {
        &self.nodes
    }

    /// (F(z), F′(z)) for z inside the domain or on its boundary.
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        let mut den = C64::new(0.0, 0.0);
        let mut num_f = C64::new(0.0, 0.0);
        let mut num_d = C64::new(0.0, 0.0);
        for j in 0..self.nodes.len() {
            let d = self.nodes[j] - z;
            let d2 = d.norm_sqr();
            if d2 == 0.0 {
                return (self.values[j], self.derivs[j]);
            }
            // w/(η − z) = w·conj(d)/|d|²
            let q = self.weights[j] * d.conj() / d2;
            den += q;
            num_f += q * self.values[j];
            num_d += q * self.derivs[j];
        }
        (num_f / den, num_d / den)
    }
}
