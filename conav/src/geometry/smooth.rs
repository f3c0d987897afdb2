//! [`SmoothCurve`]: a closed curve given by a dense trigonometric polynomial
//! γ(t) = Σ_{|k| ≤ K} c_k e^{ikt}, the common form of every boundary that does not come from a
//! formula — rounded polygons, SVG paths, occupancy-grid contours and offset curves.
//!
//! Two ways in:
//!
//! * [`SmoothCurve::smoothed_polyline`] — Gaussian smoothing of a closed polyline parametrised
//!   by arc length. Its Fourier coefficients are known in closed form: with s the arc length,
//!   P the perimeter, t = 2πs/P, unit edge directions u_j and vertex parameters t_j, the
//!   polyline's γ″ is a sum of jumps, so
//!
//!   ```text
//!   c_k = −P/(4π²k²) Σ_j (u_j − u_{j−1}) e^{−ik t_j}      (k ≠ 0),   c_0 = perimeter centroid
//!   smoothed: c_k · exp(−σ_t² k²/2),  σ_t = 2πσ/P
//!   ```
//!
//!   The result is an entire curve (coefficients decay like a Gaussian), and since the
//!   arc-length parametrisation is 1-Lipschitz, every smoothed point lies within
//!   E|s| = σ·√(2/π) of the polyline point with the same parameter ([`deviation_bound`]).
//! * [`SmoothCurve::from_samples`] — the trigonometric interpolant of equispaced samples of a
//!   smooth periodic curve (FFT), truncated where the spectrum has decayed.
//!
//! Evaluation costs O(K): e^{ikt} by repeated multiplication, restarted from an exact `cis`
//! every 32 terms so that rounding stays at a few ulps.

use super::Curve;
use super::error::ShapeError;
use crate::C64;
use rustfft::FftPlanner;
use std::f64::consts::{PI, TAU};

/// Highest frequency K of a smooth curve: a boundary needs more than 2K nodes, and the
/// conformal engine stops at [`crate::conformal::nodes::MAX_NODES`] = 4096.
pub const MAX_FREQUENCY: usize = 1800;

/// Relative size (against the largest |c_k|, k ≠ 0) below which trailing coefficients are dropped:
/// far below what the engine's resolution test ([`crate::conformal::nodes::CURVE_TAIL`]) sees.
pub const COEFFICIENT_CUTOFF: f64 = 1e-17;

/// Terms between exact restarts of the e^{ikt} recurrence.
const RESTART: usize = 32;

/// σ·√(2/π): how far Gaussian smoothing of width σ moves a point of an arc-length parametrised
/// curve, at most.
pub fn deviation_bound(sigma: f64) -> f64 {
    sigma * (2.0 / PI).sqrt()
}

/// A closed curve γ(t) = Σ_{|k| ≤ K} c_k e^{ikt}, named by the scene kind it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothCurve {
    kind: &'static str,
    /// c_{−K}, …, c_K.
    coefficients: Vec<C64>,
}

impl SmoothCurve {
    /// The curve with coefficients c_{−K..=K} (`coefficients.len()` = 2K + 1), trailing terms
    /// below [`COEFFICIENT_CUTOFF`] dropped.
    pub fn from_coefficients(
        kind: &'static str,
        coefficients: Vec<C64>,
    ) -> Result<Self, ShapeError> {
        assert!(
            coefficients.len() % 2 == 1,
            "coefficients c_{{-K..=K}} have odd length"
        );
        if coefficients
            .iter()
            .any(|c| !(c.re.is_finite() && c.im.is_finite()))
        {
            return Err(ShapeError::NotFinite {
                shape: kind,
                parameter: "Fourier coefficients".to_string(),
                value: f64::NAN,
            });
        }
        let big_k = coefficients.len() / 2;
        let peak = (1..=big_k)
            .map(|k| {
                coefficients[big_k + k]
                    .norm()
                    .max(coefficients[big_k - k].norm())
            })
            .fold(0.0, f64::max);
        if peak == 0.0 {
            return Err(ShapeError::ConstantCurve);
        }
        let keep = (1..=big_k)
            .rev()
            .find(|&k| {
                coefficients[big_k + k]
                    .norm()
                    .max(coefficients[big_k - k].norm())
                    > COEFFICIENT_CUTOFF * peak
            })
            .unwrap_or(1);
        if keep > MAX_FREQUENCY {
            return Err(ShapeError::TooManyFrequencies {
                shape: kind,
                needed: keep,
                max: MAX_FREQUENCY,
            });
        }
        let coefficients = coefficients[big_k - keep..=big_k + keep].to_vec();
        Ok(Self { kind, coefficients })
    }

    /// Gaussian smoothing of width `sigma` (arc length) of the closed polyline through
    /// `vertices` (the last vertex is joined to the first; consecutive repeats are ignored).
    pub fn smoothed_polyline(
        kind: &'static str,
        vertices: &[C64],
        sigma: f64,
    ) -> Result<Self, ShapeError> {
        let mut points: Vec<C64> = Vec::with_capacity(vertices.len());
        for &v in vertices {
            if !(v.re.is_finite() && v.im.is_finite()) {
                return Err(ShapeError::NotFinite {
                    shape: kind,
                    parameter: "vertices".to_string(),
                    value: if v.re.is_finite() { v.im } else { v.re },
                });
            }
            if points.last() != Some(&v) {
                points.push(v);
            }
        }
        while points.len() > 1 && points.first() == points.last() {
            points.pop();
        }
        if points.len() < 3 {
            return Err(ShapeError::TooFewVertices {
                shape: kind,
                count: points.len(),
            });
        }
        let m = points.len();
        let edges: Vec<C64> = (0..m).map(|j| points[(j + 1) % m] - points[j]).collect();
        let lengths: Vec<f64> = edges.iter().map(|e| e.norm()).collect();
        let perimeter: f64 = lengths.iter().sum();
        // Vertex j starts edge j at arc length s_j.
        let mut s = 0.0;
        let starts: Vec<f64> = lengths
            .iter()
            .map(|l| {
                let here = s;
                s += l;
                here
            })
            .collect();
        let centroid = (0..m)
            .map(|j| (points[j] + points[(j + 1) % m]) * (0.5 * lengths[j]))
            .sum::<C64>()
            / perimeter;
        let sigma_t = TAU * sigma / perimeter;
        // exp(−σ_t²k²/2) < 1e-17 beyond k = 8.9/σ_t.
        let big_k = ((8.9 / sigma_t).ceil() as usize).max(2);
        if big_k > 4 * MAX_FREQUENCY {
            return Err(ShapeError::TooManyFrequencies {
                shape: kind,
                needed: big_k,
                max: MAX_FREQUENCY,
            });
        }
        let jumps: Vec<(f64, C64)> = (0..m)
            .map(|j| {
                let incoming = edges[(j + m - 1) % m] / lengths[(j + m - 1) % m];
                (
                    TAU * starts[j] / perimeter,
                    edges[j] / lengths[j] - incoming,
                )
            })
            .collect();
        let mut coefficients = vec![C64::new(0.0, 0.0); 2 * big_k + 1];
        coefficients[big_k] = centroid;
        // Σ_j Δu_j e^{−ik t_j} for k = 1..K by recurrence in k per vertex (restarted exactly).
        let mut sums = vec![C64::new(0.0, 0.0); 2 * big_k + 1];
        for &(t_j, jump) in &jumps {
            let step = C64::cis(-t_j);
            let mut e = C64::new(1.0, 0.0);
            for k in 1..=big_k {
                e = if k % RESTART == 0 {
                    C64::cis(-(k as f64) * t_j)
                } else {
                    e * step
                };
                sums[big_k + k] += jump * e;
                sums[big_k - k] += jump * e.conj();
            }
        }
        for k in 1..=big_k {
            let kf = k as f64;
            let factor =
                -perimeter / (4.0 * PI * PI * kf * kf) * (-0.5 * sigma_t * sigma_t * kf * kf).exp();
            coefficients[big_k + k] = sums[big_k + k] * factor;
            coefficients[big_k - k] = sums[big_k - k] * factor;
        }
        Self::from_coefficients(kind, coefficients)
    }

    /// The trigonometric interpolant of `samples` γ(2πj/n), j = 0..n, of a smooth periodic
    /// curve (n even). The top quarter of the spectrum must have decayed below `tail` relative
    /// to the largest coefficient, else the samples do not resolve the curve.
    pub fn from_samples(
        kind: &'static str,
        samples: &[C64],
        tail: f64,
    ) -> Result<Self, ShapeError> {
        let n = samples.len();
        assert!(
            n >= 8 && n.is_multiple_of(2),
            "from_samples needs an even count ≥ 8, got {n}"
        );
        let mut spectrum = samples.to_vec();
        FftPlanner::new().plan_fft_forward(n).process(&mut spectrum);
        let scale = 1.0 / n as f64;
        let half = n / 2 - 1;
        let coefficient = |k: isize| spectrum[k.rem_euclid(n as isize) as usize] * scale;
        let size = |k: usize| {
            coefficient(k as isize)
                .norm()
                .max(coefficient(-(k as isize)).norm())
        };
        let peak = (1..=half).map(size).fold(0.0, f64::max);
        let top = (3 * n / 8..=half).map(size).fold(0.0, f64::max);
        if peak > 0.0 && top > tail * peak {
            return Err(ShapeError::Unresolved {
                shape: kind,
                samples: n,
                tail: top / peak,
            });
        }
        // FFT rounding leaves ~ε·max|γ| in every coefficient; below a few times that, a
        // coefficient carries no information about the curve.
        let noise = 16.0 * f64::EPSILON * samples.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let coefficients = (-(half as isize)..=half as isize)
            .map(|k| {
                let c = coefficient(k);
                if k != 0 && c.norm() < noise {
                    C64::new(0.0, 0.0)
                } else {
                    c
                }
            })
            .collect();
        Self::from_coefficients(kind, coefficients)
    }

    /// The same curve, named `kind`.
    pub fn with_kind(self, kind: &'static str) -> Self {
        Self { kind, ..self }
    }

    /// The scene kind this curve came from (`polygon`, `svg`, `occupancy contour`, …).
    pub fn kind(&self) -> &'static str {
        self.kind
    }

    /// The highest frequency K.
    pub fn max_frequency(&self) -> usize {
        self.coefficients.len() / 2
    }

    /// c_k for |k| ≤ K.
    pub fn coefficient(&self, k: isize) -> C64 {
        let big_k = self.max_frequency() as isize;
        if k.abs() > big_k {
            C64::new(0.0, 0.0)
        } else {
            self.coefficients[(k + big_k) as usize]
        }
    }

    /// (γ, γ′, γ″) at t.
    pub fn derivatives(&self, t: f64) -> [C64; 3] {
        let big_k = self.max_frequency();
        let step = C64::cis(t);
        let mut e = C64::new(1.0, 0.0);
        let mut out = [
            self.coefficients[big_k],
            C64::new(0.0, 0.0),
            C64::new(0.0, 0.0),
        ];
        for k in 1..=big_k {
            e = if k % RESTART == 0 {
                C64::cis(k as f64 * t)
            } else {
                e * step
            };
            let plus = self.coefficients[big_k + k] * e;
            let minus = self.coefficients[big_k - k] * e.conj();
            let kf = k as f64;
            out[0] += plus + minus;
            // d/dt: ik c_k e^{ikt} − ik c_{−k} e^{−ikt}.
            let odd = plus - minus;
            out[1] += C64::new(-odd.im, odd.re) * kf;
            out[2] -= (plus + minus) * (kf * kf);
        }
        out
    }

    /// (γ(t), γ′(t)).
    pub fn point_and_deriv(&self, t: f64) -> (C64, C64) {
        let [p, d, _] = self.derivatives(t);
        (p, d)
    }
}

impl Curve for SmoothCurve {
    fn point(&self, t: f64) -> C64 {
        self.derivatives(t)[0]
    }
    fn deriv(&self, t: f64) -> C64 {
        self.derivatives(t)[1]
    }
    fn deriv2(&self, t: f64) -> C64 {
        self.derivatives(t)[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_of_an_ellipse_give_its_two_coefficients() {
        let n = 64;
        let samples: Vec<C64> = (0..n)
            .map(|j| {
                let t = TAU * j as f64 / n as f64;
                C64::new(1.0 + 2.0 * t.cos(), 0.5 * t.sin())
            })
            .collect();
        let curve = SmoothCurve::from_samples("test", &samples, 1e-14).unwrap();
        assert_eq!(curve.max_frequency(), 1);
        assert!((curve.coefficient(0) - C64::new(1.0, 0.0)).norm() < 1e-15);
        assert!((curve.coefficient(1) - C64::new(1.25, 0.0)).norm() < 1e-15);
        assert!((curve.coefficient(-1) - C64::new(0.75, 0.0)).norm() < 1e-15);
        let t: f64 = 0.7;
        let [p, d, d2] = curve.derivatives(t);
        assert!((p - C64::new(1.0 + 2.0 * t.cos(), 0.5 * t.sin())).norm() < 1e-15);
        assert!((d - C64::new(-2.0 * t.sin(), 0.5 * t.cos())).norm() < 1e-15);
        assert!((d2 - C64::new(-2.0 * t.cos(), -0.5 * t.sin())).norm() < 1e-15);
    }

    #[test]
    fn unresolved_samples_are_refused() {
        let samples: Vec<C64> = (0..16)
            .map(|j| {
                C64::new(if j == 3 { 1.0 } else { 0.0 }, 0.0) + C64::cis(TAU * j as f64 / 16.0)
            })
            .collect();
        assert!(matches!(
            SmoothCurve::from_samples("test", &samples, 1e-14),
            Err(ShapeError::Unresolved { samples: 16, .. })
        ));
    }

    #[test]
    fn smoothed_square_stays_within_the_deviation_bound() {
        let square = [
            C64::new(0.0, 0.0),
            C64::new(1.0, 0.0),
            C64::new(1.0, 1.0),
            C64::new(0.0, 1.0),
        ];
        let sigma = 0.05;
        let curve = SmoothCurve::smoothed_polyline("test", &square, sigma).unwrap();
        // Arc-length parameter t = 2πs/4: the straight middle of each edge is reproduced.
        let mid = curve.point(TAU * 0.5 / 4.0);
        assert!((mid - C64::new(0.5, 0.0)).norm() < 1e-13, "{mid}");
        for j in 0..4000 {
            let t = TAU * j as f64 / 4000.0;
            let s = 4.0 * t / TAU;
            let side = s.floor() as usize % 4;
            let along = s - s.floor();
            let exact = square[side] + (square[(side + 1) % 4] - square[side]) * along;
            assert!((curve.point(t) - exact).norm() <= deviation_bound(sigma) + 1e-14);
        }
        // The apex of a right-angle corner: radius of curvature √π/2·σ.
        let [_, d, d2] = curve.derivatives(TAU / 4.0);
        let radius = d.norm().powi(3) / (d.conj() * d2).im.abs();
        assert!(
            (radius - PI.sqrt() / 2.0 * sigma).abs() < 1e-10 * sigma,
            "{radius}"
        );
    }
}
