//! Spectral operators on 2π-periodic samples: conjugation (the periodic Hilbert transform)
//! and differentiation, both applied by FFT.
//!
//! Samples are taken at s_j = 2πj/n. For even n the Nyquist mode k = n/2 is ambiguous and is
//! set to zero by both operators (Wittich's rule for the conjugation operator).

use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

/// Forward and inverse FFT plans for one length, reusable across many transforms.
pub struct Spectral {
    n: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
}

impl std::fmt::Debug for Spectral {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Spectral").field("n", &self.n).finish()
    }
}

impl Spectral {
    /// Plans for `n` samples (any n ≥ 2; powers of two are fastest).
    pub fn new(n: usize) -> Self {
        assert!(
            n >= 2,
            "spectral operators need at least 2 samples, got {n}"
        );
        let mut planner = FftPlanner::new();
        Spectral {
            n,
            forward: planner.plan_fft_forward(n),
            inverse: planner.plan_fft_inverse(n),
        }
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Signed wave number of FFT bin `j`, with the Nyquist bin (even n) reported as `None`.
    fn wave_number(&self, j: usize) -> Option<i64> {
        let n = self.n;
        if 2 * j == n {
            None
        } else if 2 * j < n {
            Some(j as i64)
        } else {
            Some(j as i64 - n as i64)
        }
    }

    /// Applies the Fourier multiplier `symbol(k)` to real samples `f` and returns real samples.
    fn multiplier(&self, f: &[f64], symbol: impl Fn(i64) -> Complex64) -> Vec<f64> {
        assert_eq!(
            f.len(),
            self.n,
            "samples {} != plan length {}",
            f.len(),
            self.n
        );
        let mut buf: Vec<Complex64> = f.iter().map(|&x| Complex64::new(x, 0.0)).collect();
        self.forward.process(&mut buf);
        for (j, c) in buf.iter_mut().enumerate() {
            *c *= match self.wave_number(j) {
                Some(k) => symbol(k),
                None => Complex64::new(0.0, 0.0),
            };
        }
        self.inverse.process(&mut buf);
        let scale = 1.0 / self.n as f64;
        buf.iter().map(|c| c.re * scale).collect()
    }

    /// Periodic conjugation with symbol `+i·sign(k)`: cos ks ↦ −sin ks, sin ks ↦ cos ks.
    ///
    /// This is the singular part of the Neumann-kernel operator M, whose kernel near the
    /// diagonal is −(1/2π)·cot((s − t)/2): the negative of the classical conjugate-function
    /// operator (which maps cos to sin).
    pub fn conjugate_neg(&self, f: &[f64]) -> Vec<f64> {
        self.multiplier(f, |k| Complex64::new(0.0, k.signum() as f64))
    }

    /// Spectral derivative d/ds of real periodic samples.
    pub fn derivative(&self, f: &[f64]) -> Vec<f64> {
        self.multiplier(f, |k| Complex64::new(0.0, k as f64))
    }

    /// Magnitudes of the Fourier coefficients of complex samples, ordered by |k| (index
    /// `k` holds max(|ĉ_k|, |ĉ_−k|)), up to k = n/2 − 1. Used to judge resolution.
    pub fn coefficient_decay(&self, f: &[Complex64]) -> Vec<f64> {
        assert_eq!(
            f.len(),
            self.n,
            "samples {} != plan length {}",
            f.len(),
            self.n
        );
        let mut buf = f.to_vec();
        self.forward.process(&mut buf);
        let scale = 1.0 / self.n as f64;
        (0..self.n.div_ceil(2))
            .map(|k| {
                let pos = buf[k].norm();
                let neg = if k == 0 { 0.0 } else { buf[self.n - k].norm() };
                pos.max(neg) * scale
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn nodes(n: usize) -> Vec<f64> {
        (0..n).map(|j| 2.0 * PI * j as f64 / n as f64).collect()
    }

    #[test]
    fn conjugation_and_derivative_of_trig_polynomials() {
        for n in [16, 64, 65] {
            let sp = Spectral::new(n);
            let s = nodes(n);
            let f: Vec<f64> = s
                .iter()
                .map(|&t| 1.0 + (3.0 * t).cos() + 0.5 * (2.0 * t).sin())
                .collect();
            let conj = sp.conjugate_neg(&f);
            let der = sp.derivative(&f);
            for j in 0..n {
                let t = s[j];
                let c_exact = -(3.0 * t).sin() + 0.5 * (2.0 * t).cos();
                let d_exact = -3.0 * (3.0 * t).sin() + (2.0 * t).cos();
                assert!(
                    (conj[j] - c_exact).abs() < 1e-13,
                    "conj err {:.2e} n={n}",
                    conj[j] - c_exact
                );
                assert!(
                    (der[j] - d_exact).abs() < 1e-12,
                    "deriv err {:.2e} n={n}",
                    der[j] - d_exact
                );
            }
        }
    }
}
