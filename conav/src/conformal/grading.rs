//! Graded node placement: a smooth, strictly increasing reparametrisation t = τ(u) of a
//! boundary curve γ, so that nodes equispaced in u crowd where the boundary needs them.
//!
//! ```text
//! τ(u) = u + a₀ + Σ_{k=1}^{K} (a_k cos ku + b_k sin ku),   τ′ > 0,   τ(u + 2π) = τ(u) + 2π
//! η(u) = γ(τ(u)),  η′ = γ′(τ) τ′,  η″ = γ″(τ) τ′² + γ′(τ) τ″     (chain rule, exact)
//! ```
//!
//! τ is a trigonometric polynomial plus u, so η is as smooth as γ (entire for a
//! [`crate::geometry::SmoothCurve`]) and the trapezoidal rule stays spectrally accurate on it.
//!
//! The node density ρ(t) (nodes per unit t, up to a constant) comes from the curve itself:
//!
//! * Bending: b(t) = |γ″/γ′| = |d/dt log γ′|, the rate at which direction and speed change,
//!   low-pass filtered by the Poisson kernel of width w (Fourier modes × e^{−w|k|}; a positive
//!   kernel, so the filtered b stays positive). A rounded corner of turn θ becomes
//!   ≈ θw/(π(d² + w²)) at parameter distance d, and ρ_b = √(b_w/w) ≈ √(θ/π)/√(d² + w²): node
//!   spacing proportional to the distance to the corner's complex singularity, as spectral
//!   accuracy wants (the trapezoidal rule's error is e^{−2π·(strip width)/h}).
//! * Crowding: ρ_g = |γ′|/gap(t), with gap(t) the distance from γ(t) to the nearest other
//!   boundary (spacing below the gap, MATH-NOTES).
//! * A floor of [`MAX_RATIO`]⁻¹ of the largest value, so that no stretch is left bare.
//!
//! ρ = √(ρ_b² + ρ_g²) floored; u(t) = 2π∫₀ᵗρ/∫ρ (spectrally), τ = u⁻¹ on a grid, and τ − u
//! low-passed by a Gaussian taper down to 1e-16 at degree K (so η's spectrum gains nothing above
//! K). How many nodes η needs is then decided by the same resolution test as for γ
//! ([`super::nodes`]).

use std::f64::consts::TAU;

use rustfft::FftPlanner;

use crate::C64;
use crate::geometry::Curve;

/// Largest ratio of the densest to the sparsest node spacing.
pub const MAX_RATIO: f64 = 32.0;
/// The taper's width k_w (τ's effective bandwidth) as a fraction of the samples N the density
/// is built from: k_w = N / `BANDWIDTH_DIVISOR`, degree K = 8.6 k_w (where e^{−k²/2k_w²} = 1e-16)
/// and Poisson width w = 1/k_w. (Measured: see the `grading` test and bench.)
pub const BANDWIDTH_DIVISOR: f64 = 128.0;
/// The power p of the bending density ρ_b = (w·b_w)^p / w (p = ½: spacing ∝ distance to a
/// corner's singularity; smaller p weighs small turns more, as their need depends on the turn
/// only logarithmically).
pub const EXPONENT: f64 = 0.5;
/// Smallest τ′ accepted (τ′ is 1 on average; the densest nodes have τ′ ≈ 1/ratio).
pub const MIN_SLOPE: f64 = 0.5 / MAX_RATIO;

/// Terms between exact restarts of the e^{iku} recurrence.
const RESTART: usize = 32;

/// t = τ(u) = u + a₀ + Σ_{k=1}^{K} (a_k cos ku + b_k sin ku), strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct Reparametrisation {
    shift: f64,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Reparametrisation {
    /// The identity τ(u) = u.
    pub fn identity() -> Self {
        Reparametrisation {
            shift: 0.0,
            cos: Vec::new(),
            sin: Vec::new(),
        }
    }

    /// τ from its coefficients: a₀ and (a_k, b_k) for k = 1..=K. `None` unless every
    /// coefficient is finite and τ′ ≥ [`MIN_SLOPE`] (checked on 16K + 64 points, where a
    /// trigonometric polynomial of degree K cannot dip far between samples).
    pub fn from_coefficients(shift: f64, cos: Vec<f64>, sin: Vec<f64>) -> Option<Self> {
        assert_eq!(
            cos.len(),
            sin.len(),
            "cos and sin coefficients differ in length"
        );
        let finite = shift.is_finite() && cos.iter().chain(&sin).all(|c| c.is_finite());
        let tau = Reparametrisation { shift, cos, sin };
        (finite && tau.min_slope() >= MIN_SLOPE).then_some(tau)
    }

    /// The degree K.
    pub fn degree(&self) -> usize {
        self.cos.len()
    }

    /// (τ, τ′, τ″) at u.
    pub fn eval(&self, u: f64) -> [f64; 3] {
        let step = C64::cis(u);
        let mut e = C64::new(1.0, 0.0);
        let mut out = [u + self.shift, 1.0, 0.0];
        for (i, (a, b)) in self.cos.iter().zip(&self.sin).enumerate() {
            let k = i + 1;
            e = if k % RESTART == 0 {
                C64::cis(k as f64 * u)
            } else {
                e * step
            };
            let (c, s) = (e.re, e.im);
            let kf = k as f64;
            let value = a * c + b * s;
            out[0] += value;
            out[1] += kf * (b * c - a * s);
            out[2] -= kf * kf * value;
        }
        out
    }

    /// The smallest τ′ on 16K + 64 equispaced points.
    pub fn min_slope(&self) -> f64 {
        let n = 16 * self.degree() + 64;
        (0..n)
            .map(|j| self.eval(TAU * j as f64 / n as f64)[1])
            .fold(f64::INFINITY, f64::min)
    }

    /// The τ whose nodes u_j = 2πj/n have density proportional to `density` (positive samples
    /// at t_j = 2πj/N, N even ≥ 16), low-passed to degree 8.6·k_w with taper width
    /// `bandwidth` = k_w. `None` if the result is not strictly increasing enough.
    pub fn from_density(density: &[f64], bandwidth: f64) -> Option<Self> {
        let n = density.len();
        assert!(
            n >= 16 && n.is_multiple_of(2),
            "a density needs an even number ≥ 16 of samples, got {n}"
        );
        if !density.iter().all(|r| r.is_finite() && *r > 0.0) {
            return None;
        }
        let mut planner = FftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(n);
        // u(t) = t + Σ_{k≠0} (ρ̂_k/ρ̂_0)(e^{ikt} − 1)/(ik).
        let mut spectrum: Vec<C64> = density.iter().map(|&r| C64::new(r, 0.0)).collect();
        forward.process(&mut spectrum);
        let mean = spectrum[0].re;
        let mut integral = vec![C64::new(0.0, 0.0); n];
        for (j, c) in spectrum.iter().enumerate() {
            let k = wave_number(j, n);
            if k != 0 && 2 * j != n {
                integral[j] = c / (C64::new(0.0, k as f64) * mean);
            }
        }
        let at_zero: C64 = integral.iter().sum();
        inverse.process(&mut integral);
        let u: Vec<f64> = (0..n)
            .map(|j| TAU * j as f64 / n as f64 + (integral[j] - at_zero).re)
            .collect();
        if u.windows(2).any(|w| w[1] <= w[0]) || u[n - 1] >= TAU {
            return None;
        }
        // τ at u_i = 2πi/n by linear interpolation of the inverse of the monotone u(t_j).
        let mut offset = vec![C64::new(0.0, 0.0); n];
        let mut j = 0;
        for (i, o) in offset.iter_mut().enumerate() {
            let ui = TAU * i as f64 / n as f64;
            while j + 1 < n && u[j + 1] <= ui {
                j += 1;
            }
            let (u0, t0) = (u[j], TAU * j as f64 / n as f64);
            let (u1, t1) = if j + 1 < n {
                (u[j + 1], TAU * (j + 1) as f64 / n as f64)
            } else {
                (TAU, TAU)
            };
            let t = t0 + (t1 - t0) * (ui - u0) / (u1 - u0);
            *o = C64::new(t - ui, 0.0);
        }
        forward.process(&mut offset);
        let degree = ((8.6 * bandwidth).ceil() as usize).clamp(1, n / 2 - 1);
        let scale = 1.0 / n as f64;
        let mut cos = Vec::with_capacity(degree);
        let mut sin = Vec::with_capacity(degree);
        for (k, p) in offset.iter().enumerate().skip(1).take(degree) {
            let kf = k as f64;
            let taper = (-0.5 * (kf / bandwidth).powi(2)).exp();
            let c = p * (scale * taper);
            // p̂_k e^{iku} + conj(p̂_k) e^{−iku} = 2 Re p̂_k cos ku − 2 Im p̂_k sin ku.
            cos.push(2.0 * c.re);
            sin.push(-2.0 * c.im);
        }
        Self::from_coefficients(offset[0].re * scale, cos, sin)
    }
}

fn wave_number(j: usize, n: usize) -> i64 {
    if 2 * j <= n {
        j as i64
    } else {
        j as i64 - n as i64
    }
}

/// The node density of the module documentation for `curve` from `n` equispaced samples (n a
/// power of two that resolves the curve), with `gap(t_j)` the distance to the nearest other
/// boundary (infinite when alone). Returns ρ at t_j = 2πj/n.
pub fn density(
    curve: &dyn Curve,
    n: usize,
    gap: &[f64],
    bandwidth: f64,
    exponent: f64,
) -> Vec<f64> {
    assert_eq!(gap.len(), n, "one gap per sample");
    let samples: Vec<(C64, C64)> = (0..n)
        .map(|j| {
            let t = TAU * j as f64 / n as f64;
            (curve.deriv(t), curve.deriv2(t))
        })
        .collect();
    let w = 1.0 / bandwidth;
    let mut bending: Vec<C64> = samples
        .iter()
        .map(|(d, d2)| C64::new((d2 / d).norm(), 0.0))
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(n).process(&mut bending);
    for (j, c) in bending.iter_mut().enumerate() {
        let k = wave_number(j, n).unsigned_abs() as f64;
        *c *= (-w * k).exp() / n as f64;
    }
    planner.plan_fft_inverse(n).process(&mut bending);
    let raw: Vec<f64> = bending
        .iter()
        .zip(&samples)
        .zip(gap)
        .map(|((b, (d, _)), g)| {
            let rho_b = (b.re.max(0.0) * w).powf(exponent) / w;
            let rho_g = if g.is_finite() { d.norm() / g } else { 0.0 };
            rho_b.hypot(rho_g)
        })
        .collect();
    let peak = raw.iter().copied().fold(0.0, f64::max);
    raw.iter().map(|r| r.max(peak / MAX_RATIO)).collect()
}

/// The curve η(u) = γ(τ(u)) with its derivatives by the chain rule.
#[derive(Clone, Copy, Debug)]
pub struct Graded<'a> {
    pub curve: &'a dyn Curve,
    pub tau: &'a Reparametrisation,
}

impl Curve for Graded<'_> {
    fn point(&self, u: f64) -> C64 {
        self.curve.point(self.tau.eval(u)[0])
    }
    fn deriv(&self, u: f64) -> C64 {
        let [t, dt, _] = self.tau.eval(u);
        self.curve.deriv(t) * dt
    }
    fn deriv2(&self, u: f64) -> C64 {
        let [t, dt, d2t] = self.tau.eval(u);
        self.curve.deriv2(t) * (dt * dt) + self.curve.deriv(t) * d2t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Ellipse;

    #[test]
    fn chain_rule_matches_differences() {
        let tau = Reparametrisation::from_coefficients(0.1, vec![0.2, 0.05], vec![-0.1, 0.02])
            .expect("monotone");
        let ellipse = Ellipse::new(C64::new(0.0, 0.0), [2.0, 1.0], 0.3).unwrap();
        let eta = Graded {
            curve: &ellipse,
            tau: &tau,
        };
        let h = 1e-5;
        for j in 0..20 {
            let u = TAU * j as f64 / 20.0;
            let d = (eta.point(u + h) - eta.point(u - h)) / (2.0 * h);
            let d2 = (eta.deriv(u + h) - eta.deriv(u - h)) / (2.0 * h);
            assert!((d - eta.deriv(u)).norm() < 1e-9, "η′ at u={u}");
            assert!((d2 - eta.deriv2(u)).norm() < 1e-8, "η″ at u={u}");
        }
        let [t0, ..] = tau.eval(0.4);
        let [t1, ..] = tau.eval(0.4 + TAU);
        assert!((t1 - t0 - TAU).abs() < 1e-14, "τ(u + 2π) = τ(u) + 2π");
    }

    #[test]
    fn decreasing_maps_are_refused() {
        assert!(Reparametrisation::from_coefficients(0.0, vec![1.2], vec![0.0]).is_none());
        assert!(Reparametrisation::from_coefficients(f64::NAN, vec![], vec![]).is_none());
    }

    #[test]
    fn density_is_followed() {
        // ρ(t) = 1 + 0.5 cos t: node u_j sits where ∫ρ reaches the fraction j/n.
        let n = 256;
        let rho: Vec<f64> = (0..n)
            .map(|j| 1.0 + 0.5 * (TAU * j as f64 / n as f64).cos())
            .collect();
        let tau = Reparametrisation::from_density(&rho, 64.0).expect("monotone");
        for j in 0..16 {
            let u = TAU * j as f64 / 16.0;
            let t = tau.eval(u)[0];
            // u(t) = t + 0.5 sin t.
            assert!(
                (t + 0.5 * t.sin() - u).abs() < 1e-3, // linear inversion on 256 samples, taper
                "u(τ(u)) = u at u={u}: t={t}"
            );
        }
    }
}
