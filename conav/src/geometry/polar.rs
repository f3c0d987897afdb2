//! Polar curve: γ(t) = center + r(t)·e^{it} with a positive radius given as a Fourier series,
//! r(t) = a₀ + Σ_k (a_k cos kt + b_k sin kt). Counter-clockwise and star-shaped about `center`.
//!
//! Positivity of r is checked on a grid fine enough that the Taylor bound
//! r ≥ min_grid r − max|r″|·h²/8 between grid points proves r > 0 everywhere.

use super::Curve;
use super::error::{ShapeError, check_finite, check_point};
use crate::C64;

/// One term a·cos(k t) + b·sin(k t) of a real Fourier series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadiusTerm {
    /// The frequency k ≥ 0.
    pub k: u32,
    /// The cosine coefficient a_k (for k = 0, the constant a₀).
    pub a: f64,
    /// The sine coefficient b_k (must be 0 for k = 0).
    pub b: f64,
}

/// The star-shaped curve γ(t) = center + r(t)·e^{it},
/// r(t) = a₀ + Σ_k (a_k cos kt + b_k sin kt) > 0. The paper's "plum" is r = 0.2 + 0.03 cos 5t.
#[derive(Clone, Debug, PartialEq)]
pub struct Polar {
    center: C64,
    a0: f64,
    /// (k, a_k, b_k) for k ≥ 1.
    terms: Vec<(f64, f64, f64)>,
    max_frequency: u32,
}

impl Polar {
    /// A polar curve.
    ///
    /// * `center` — the pole, a finite point; the curve is star-shaped about it.
    /// * `radius` — the terms of r(t), each frequency at most once, coefficients finite; r(t)
    ///   must be positive for every t.
    pub fn new(center: C64, radius: &[RadiusTerm]) -> Result<Self, ShapeError> {
        let center = check_point("polar", "center", center)?;
        let mut a0 = 0.0;
        let mut terms = Vec::new();
        let mut seen = std::collections::BTreeSet::new();
        for (i, term) in radius.iter().enumerate() {
            check_finite("polar", &format!("radius[{i}] (a)"), term.a)?;
            check_finite("polar", &format!("radius[{i}] (b)"), term.b)?;
            if !seen.insert(term.k) {
                return Err(ShapeError::DuplicateFrequency {
                    shape: "polar",
                    k: i64::from(term.k),
                });
            }
            if term.k == 0 {
                if term.b != 0.0 {
                    return Err(ShapeError::SineAtFrequencyZero { b: term.b });
                }
                a0 = term.a;
            } else {
                terms.push((f64::from(term.k), term.a, term.b));
            }
        }
        let max_frequency = seen.last().copied().unwrap_or(0);
        let polar = Self {
            center,
            a0,
            terms,
            max_frequency,
        };
        polar.check_positive_radius()?;
        Ok(polar)
    }

    fn check_positive_radius(&self) -> Result<(), ShapeError> {
        let n = (64 * self.max_frequency as usize).max(4096);
        let h = std::f64::consts::TAU / n as f64;
        let (mut min_radius, mut t_min) = (f64::INFINITY, 0.0);
        for j in 0..n {
            let t = j as f64 * h;
            let r = self.radius_derivs(t)[0];
            if r < min_radius {
                (min_radius, t_min) = (r, t);
            }
        }
        let max_r2: f64 = self
            .terms
            .iter()
            .map(|&(k, a, b)| k * k * (a.abs() + b.abs()))
            .sum();
        if min_radius - max_r2 * h * h / 8.0 > 0.0 {
            Ok(())
        } else {
            Err(ShapeError::RadiusNotPositive {
                min_radius,
                t: t_min,
            })
        }
    }

    /// [r, r′, r″] at t.
    pub fn radius_derivs(&self, t: f64) -> [f64; 3] {
        let mut out = [self.a0, 0.0, 0.0];
        for &(k, a, b) in &self.terms {
            let (s, c) = (k * t).sin_cos();
            out[0] += a * c + b * s;
            out[1] += k * (b * c - a * s);
            out[2] -= k * k * (a * c + b * s);
        }
        out
    }

    /// The pole.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// The largest frequency in r(t) (0 for a circle).
    pub fn max_frequency(&self) -> u32 {
        self.max_frequency
    }
}

impl Polar {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let [r, dr, _] = self.radius_derivs(t);
        let e = C64::cis(t);
        (self.center + r * e, C64::new(dr, r) * e)
    }
}

impl Curve for Polar {
    fn point(&self, t: f64) -> C64 {
        self.center + self.radius_derivs(t)[0] * C64::cis(t)
    }
    fn deriv(&self, t: f64) -> C64 {
        let [r, dr, _] = self.radius_derivs(t);
        C64::new(dr, r) * C64::cis(t)
    }
    fn deriv2(&self, t: f64) -> C64 {
        // (r e^{it})″ = (r″ + 2i r′ − r) e^{it}
        let [r, dr, ddr] = self.radius_derivs(t);
        C64::new(ddr - r, 2.0 * dr) * C64::cis(t)
    }
}
