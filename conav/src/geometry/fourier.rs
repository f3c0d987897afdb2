//! Fourier curve: γ(t) = Σ_k c_k e^{ikt} with finitely many integer frequencies k (any sign).
//! Whether it is simple and regular is checked when it becomes a boundary of a
//! [`super::Region`].

use super::Curve;
use super::error::{ShapeError, check_finite};
use crate::C64;

/// One term c·e^{ikt} of a complex Fourier series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FourierTerm {
    /// The frequency k (any integer).
    pub k: i32,
    /// The coefficient c_k.
    pub c: C64,
}

/// The curve γ(t) = Σ_k c_k e^{ikt}. Its orientation follows the dominant terms (c₁ alone is a
/// counter-clockwise circle, c₋₁ alone a clockwise one).
#[derive(Clone, Debug, PartialEq)]
pub struct Fourier {
    terms: Vec<FourierTerm>,
    max_frequency: u32,
}

impl Fourier {
    /// A Fourier curve.
    ///
    /// * `coefficients` — the terms c_k e^{ikt}; each k at most once, coefficients finite, and
    ///   at least one non-zero c_k with k ≠ 0.
    pub fn new(coefficients: &[FourierTerm]) -> Result<Self, ShapeError> {
        let mut seen = std::collections::BTreeSet::new();
        for (i, term) in coefficients.iter().enumerate() {
            check_finite("fourier", &format!("coefficients[{i}] (re)"), term.c.re)?;
            check_finite("fourier", &format!("coefficients[{i}] (im)"), term.c.im)?;
            if !seen.insert(term.k) {
                return Err(ShapeError::DuplicateFrequency {
                    shape: "fourier",
                    k: i64::from(term.k),
                });
            }
        }
        if !coefficients
            .iter()
            .any(|t| t.k != 0 && t.c != C64::new(0.0, 0.0))
        {
            return Err(ShapeError::ConstantCurve);
        }
        let max_frequency = coefficients
            .iter()
            .map(|t| t.k.unsigned_abs())
            .max()
            .unwrap_or(0);
        Ok(Self {
            terms: coefficients.to_vec(),
            max_frequency,
        })
    }

    /// The terms, in the order given.
    pub fn terms(&self) -> &[FourierTerm] {
        &self.terms
    }

    /// The largest |k|.
    pub fn max_frequency(&self) -> u32 {
        self.max_frequency
    }

    /// Σ_k (ik)^order c_k e^{ikt}.
    fn eval(&self, t: f64, order: i32) -> C64 {
        self.terms
            .iter()
            .map(|term| {
                let ik = C64::new(0.0, f64::from(term.k));
                term.c * ik.powi(order) * C64::cis(f64::from(term.k) * t)
            })
            .sum()
    }
}

impl Fourier {
    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        self.terms.iter().fold(Default::default(), |(p, d), term| {
            let e = term.c * C64::cis(f64::from(term.k) * t);
            (p + e, d + C64::new(0.0, f64::from(term.k)) * e)
        })
    }
}

impl Curve for Fourier {
    fn point(&self, t: f64) -> C64 {
        self.eval(t, 0)
    }
    fn deriv(&self, t: f64) -> C64 {
        self.eval(t, 1)
    }
    fn deriv2(&self, t: f64) -> C64 {
        self.eval(t, 2)
    }
}
