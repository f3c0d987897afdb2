//! T″: the second derivative of a map from the same boundary data as T and T′, exact in the
//! sense that T′ is — one more barycentric Cauchy sum, whose values are T′ and whose
//! derivatives are T″ on the boundary.
//!
//! ```text
//! boundary values:  T″(η(s)) = (d/ds T′(η(s))) / η′(s)      (spectral derivative in s)
//! interior:         T″(z) ≈ Σ w_j T″_j c_j / Σ w_j c_j,   c_j = 1/(η_j − z)
//! ```
//!
//! T′∘η is a smooth periodic function of s, resolved on the nodes the compact evaluator keeps
//! (resampling checks its spectrum, [`super::compact`]), so its spectral derivative is accurate
//! to rounding times the resolved band (~n·1e-16 relative); the barycentric quotient then keeps
//! that accuracy up to the boundary, as for T′. Differentiating the carried boundary data twice
//! is what destabilises the Koebe iteration (MATH-NOTES), but here it is done once, at the end,
//! on the final data, and never fed back.
//!
//! The sum has its own quadtree ([`super::cells`]), built on first use (a few tens of
//! milliseconds), so maps that never need T″ pay nothing and the T, T′ hot path is unchanged.
//! Callers that evaluate T″ from many rayon tasks should build it first
//! ([`super::ConformalMap::prepare_second_derivative`]; `Mission` does): the build itself runs
//! on rayon, and tasks waiting for it could otherwise be the ones it needs.

use super::cauchy::{CauchySum, Part};
use super::spectral::Spectral;
use crate::C64;

/// The sum of (T′, T″) over the nodes of `forward`, a sum of (T, T′) whose boundaries each hold
/// equispaced parameter nodes with weights η′(s_j)·2π/n (the compact evaluator's layout).
pub fn second_derivative_sum(forward: &CauchySum) -> CauchySum {
    let parts = forward.parts();
    let columns: Vec<[Vec<C64>; 3]> = parts
        .iter()
        .map(|[nodes, weights, _, derivs]| {
            let n = nodes.len();
            let second = if n >= 2 {
                boundary_second(weights, derivs)
            } else {
                vec![C64::new(0.0, 0.0); n]
            };
            [weights.clone(), derivs.clone(), second]
        })
        .collect();
    let parts: Vec<Part<'_>> = parts
        .iter()
        .zip(&columns)
        .map(|(p, [weights, derivs, second])| Part {
            nodes: &p[0],
            weights,
            values: derivs,
            derivs: second,
        })
        .collect();
    CauchySum::grouped(&parts).with_cells()
}

/// T″ at the nodes of one boundary from T′ there: (dT′/ds)/η′ with η′ = w/h, h = 2π/n.
fn boundary_second(weights: &[C64], derivs: &[C64]) -> Vec<C64> {
    let n = derivs.len();
    let h = std::f64::consts::TAU / n as f64;
    let sp = Spectral::new(n);
    let re: Vec<f64> = derivs.iter().map(|d| d.re).collect();
    let im: Vec<f64> = derivs.iter().map(|d| d.im).collect();
    let (dre, dim) = (sp.derivative(&re), sp.derivative(&im));
    (0..n)
        .map(|j| C64::new(dre[j], dim[j]) * h / weights[j])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F(z) = z³ + 1/(z − p) on an ellipse around p's complement: F″ from F′'s boundary values
    /// matches 6z + 2/(z − p)³ inside, up to the boundary.
    #[test]
    fn second_derivative_from_boundary_values() {
        let p = C64::new(2.5, 0.3);
        let n = 256;
        let h = std::f64::consts::TAU / n as f64;
        let (mut nodes, mut weights, mut values, mut derivs) = (vec![], vec![], vec![], vec![]);
        for j in 0..n {
            let t = h * j as f64;
            let z = C64::new(1.5 * t.cos(), 1.1 * t.sin());
            nodes.push(z);
            weights.push(C64::new(-1.5 * t.sin(), 1.1 * t.cos()) * h);
            values.push(z * z * z + 1.0 / (z - p));
            derivs.push(3.0 * z * z - 1.0 / ((z - p) * (z - p)));
        }
        let forward = CauchySum::new(&nodes, &weights, &values, &derivs);
        let second = second_derivative_sum(&forward);
        let mut worst = 0.0f64;
        for k in 0..200 {
            let r = 1.0 - (k % 10) as f64 * 0.1 - 1e-6;
            let t = 0.37 * k as f64;
            let z = C64::new(1.5 * r * t.cos(), 1.1 * r * t.sin());
            let exact = 6.0 * z + 2.0 / ((z - p) * (z - p) * (z - p));
            let (d1, d2) = second.eval(z);
            let exact1 = 3.0 * z * z - 1.0 / ((z - p) * (z - p));
            worst = worst.max((d2 - exact).norm() / exact.norm().max(1.0));
            assert!((d1 - exact1).norm() < 1e-12, "T′ at {z}: {d1} vs {exact1}");
        }
        assert!(worst < 1e-11, "T″ relative error {worst:.2e}");
    }
}
