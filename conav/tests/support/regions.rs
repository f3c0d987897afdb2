//! Exact test domains as validated [`Region`]s (Fourier boundaries), for tests of
//! [`conav::conformal::ConformalMap`]: G = φ(Ω) for a circle domain Ω (unit disk minus disks
//! B(c_k, r_k)) and a univalent φ with φ(0) = z_c, φ′(0) > 0, so that T = φ⁻¹ and the
//! sphere-world circles are exactly the B(c_k, r_k).
//!
//! * [`ExactMap::Quadratic`] — φ(w) = w + a w²: every boundary is a trigonometric polynomial
//!   of degree 2, and T extends holomorphically into the obstacles.
//! * [`ExactMap::PoleSum`] — φ(w) = u·(w + Σ_k ε_k r_k²/(w − c_k)), |u| = 1 chosen so that
//!   φ′(0) > 0: a pole inside every hole, so T does *not* extend into the obstacles (the case
//!   in which a compact Cauchy sum with inconsistent per-boundary weights fails). Obstacle k is
//!   the Fourier curve u·(c_k + r_k e^{it} + ε_k r_k e^{−it} + Σ_{j≠k} ε_j r_j²/(c_k − c_j + r_k e^{it})),
//!   the geometric series truncated below 1e-18.
#![allow(dead_code)]

use conav::C64;
use conav::geometry::{Fourier, FourierTerm, Region, Shape};

/// A univalent map of a circle domain whose image is a Fourier-bounded region.
#[derive(Clone, Debug)]
pub enum ExactMap {
    Quadratic(C64),
    PoleSum {
        unit: C64,
        terms: Vec<(C64, f64, C64)>,
    },
}

/// Truncation of the geometric series in the boundary coefficients.
const SERIES_TOL: f64 = 1e-18;

impl ExactMap {
    /// φ(w) = u·(w + Σ ε_k r_k²/(w − c_k)) for the holes `holes` with strengths `eps`.
    pub fn pole_sum(holes: &[(C64, f64)], eps: &[C64]) -> Self {
        let terms: Vec<(C64, f64, C64)> = holes
            .iter()
            .zip(eps)
            .map(|(&(c, r), &e)| (c, r, e))
            .collect();
        // φ′(0) = u·(1 − Σ ε r²/c²): choose |u| = 1 making it positive.
        let d0: C64 = C64::new(1.0, 0.0)
            - terms
                .iter()
                .map(|&(c, r, e)| e * r * r / (c * c))
                .sum::<C64>();
        ExactMap::PoleSum {
            unit: d0.conj() / d0.norm(),
            terms,
        }
    }

    pub fn f(&self, w: C64) -> C64 {
        match self {
            ExactMap::Quadratic(a) => w + a * w * w,
            ExactMap::PoleSum { unit, terms } => {
                unit * (w + terms
                    .iter()
                    .map(|&(c, r, e)| e * r * r / (w - c))
                    .sum::<C64>())
            }
        }
    }

    pub fn df(&self, w: C64) -> C64 {
        match self {
            ExactMap::Quadratic(a) => 1.0 + 2.0 * a * w,
            ExactMap::PoleSum { unit, terms } => {
                unit * (C64::new(1.0, 0.0)
                    - terms
                        .iter()
                        .map(|&(c, r, e)| e * r * r / ((w - c) * (w - c)))
                        .sum::<C64>())
            }
        }
    }

    /// φ″(w).
    pub fn d2f(&self, w: C64) -> C64 {
        match self {
            ExactMap::Quadratic(a) => 2.0 * a,
            ExactMap::PoleSum { unit, terms } => {
                unit * terms
                    .iter()
                    .map(|&(c, r, e)| 2.0 * e * r * r / ((w - c) * (w - c) * (w - c)))
                    .sum::<C64>()
            }
        }
    }

    /// The image z_c = φ(0) of the centre.
    pub fn center(&self) -> C64 {
        self.f(C64::new(0.0, 0.0))
    }

    /// Fourier coefficients of t ↦ φ(c + r e^{it}).
    fn boundary_terms(&self, c: C64, r: f64) -> Vec<FourierTerm> {
        let mut coef: std::collections::BTreeMap<i32, C64> = Default::default();
        let mut add = |k: i32, v: C64| *coef.entry(k).or_insert(C64::new(0.0, 0.0)) += v;
        match self {
            ExactMap::Quadratic(a) => {
                add(0, c + a * c * c);
                add(1, r * (1.0 + 2.0 * a * c));
                add(2, a * r * r);
            }
            ExactMap::PoleSum { unit, terms } => {
                add(0, unit * c);
                add(1, unit * r);
                for &(ck, rk, e) in terms {
                    let s = unit * e * rk * rk;
                    let d = c - ck;
                    if d.norm() < r {
                        // The pole is inside this circle: s/(d + r e^{it}) = (s/r) e^{−it} Σ (−d/r)^m e^{−imt}.
                        let q = -d / r;
                        let mut p = s / r;
                        for m in 0.. {
                            if p.norm() < SERIES_TOL {
                                break;
                            }
                            add(-(m + 1), p);
                            p *= q;
                        }
                    } else {
                        // Outside: s/(d + r e^{it}) = (s/d) Σ (−r/d)^m e^{imt}.
                        let q = -r / d;
                        let mut p = s / d;
                        for m in 0.. {
                            if p.norm() < SERIES_TOL {
                                break;
                            }
                            add(m, p);
                            p *= q;
                        }
                    }
                }
            }
        }
        coef.into_iter()
            .map(|(k, c)| FourierTerm { k, c })
            .collect()
    }
}

/// An exact region: φ(Ω) as a validated [`Region`], with φ and the holes of Ω.
pub struct ExactRegion {
    pub phi: ExactMap,
    pub holes: Vec<(C64, f64)>,
    pub region: Region,
}

impl ExactRegion {
    pub fn new(phi: ExactMap, holes: Vec<(C64, f64)>) -> Self {
        let shape = |c: C64, r: f64| {
            Shape::Fourier(Fourier::new(&phi.boundary_terms(c, r)).expect("fourier boundary"))
        };
        let outer = shape(C64::new(0.0, 0.0), 1.0);
        let obstacles = holes.iter().map(|&(c, r)| shape(c, r)).collect();
        let region = Region::new(outer, obstacles).expect("exact region validates");
        ExactRegion { phi, holes, region }
    }

    /// Is w in the closed circle domain, at least `margin` from its boundary?
    pub fn contains(&self, w: C64, margin: f64) -> bool {
        w.norm() <= 1.0 - margin
            && self
                .holes
                .iter()
                .all(|&(c, r)| (w - c).norm() >= r + margin)
    }

    /// Circle-domain points: `interior` random ones at least 1e-3 from the boundary, and for
    /// each distance in `distances`, `per_circle` points at that distance from every circle.
    pub fn sample(&self, interior: usize, distances: &[f64], per_circle: usize) -> Vec<C64> {
        let mut state = 0x2545f4914f6cdd1du64;
        let mut next = move || {
            // xorshift64: deterministic, no seed plumbing.
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts = Vec::new();
        while pts.len() < interior {
            let w = C64::new(2.0 * next() - 1.0, 2.0 * next() - 1.0);
            if self.contains(w, 1e-3) {
                pts.push(w);
            }
        }
        for &d in distances {
            for k in 0..per_circle {
                let e = C64::from_polar(
                    1.0,
                    (k as f64 + 0.37) * std::f64::consts::TAU / per_circle as f64,
                );
                pts.push((1.0 - d) * e);
                for &(c, r) in &self.holes {
                    pts.push(c + (r + d) * e);
                }
            }
        }
        pts.retain(|&w| self.contains(w, 0.0));
        pts
    }
}

/// Holes used by the tests (disjoint, inside the unit disk).
pub fn holes(m: usize) -> Vec<(C64, f64)> {
    let all = [
        (C64::new(0.45, 0.1), 0.18),
        (C64::new(-0.4, 0.35), 0.15),
        (C64::new(-0.25, -0.5), 0.2),
        (C64::new(0.3, -0.55), 0.12),
        (C64::new(0.0, 0.62), 0.1),
        (C64::new(-0.7, -0.1), 0.1),
    ];
    all[..m].to_vec()
}

/// `m` holes of radius 0.09 on a jittered two-ring grid (up to 14), as in the benchmarks.
pub fn grid_holes(m: usize) -> Vec<(C64, f64)> {
    let mut out = Vec::new();
    let mut k = 0;
    'outer: for ring in [0.35f64, 0.7] {
        let count = if ring < 0.5 { 5 } else { 9 };
        for j in 0..count {
            if out.len() == m {
                break 'outer;
            }
            let a = std::f64::consts::TAU * (j as f64 + 0.3 * (k % 2) as f64) / count as f64;
            out.push((C64::from_polar(ring, a), 0.09));
            k += 1;
        }
    }
    assert_eq!(out.len(), m, "grid_holes supports up to 14 holes");
    out
}
