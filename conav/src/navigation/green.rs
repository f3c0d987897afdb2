//! The Dirichlet Green's function of a sphere world (unit disk minus M disks) by a truncated
//! Laurent series about every circle, with the goal's first reflections taken out exactly.
//!
//! ```text
//! g(w) = −log|w − w₀| + H(w),       H harmonic, H = log|w − w₀| on every circle,
//! H(w) = log|1 − w̄₀ w| + Σ_k log|(w − w₀*ₖ)/(1 − conj(w₀*ₖ) w)| + h(w),
//! w₀*ₖ = cₖ + rₖ² / conj(w₀ − cₖ)   (the goal reflected in circle k),
//! h(w) = c + Re Σ_{n=1..N} βₙ wⁿ
//!        + Σ_k [ a′ₖ log|(w − cₖ)/(1 − c̄ₖw)| + Re Σ_{n=1..N} (αₖₙ ζₖⁿ − ᾱₖₙ Zₖⁿ) ],
//! ζₖ = rₖ/(w − cₖ),   Zₖ = rₖ w/(1 − c̄ₖ w)   (Zₖ = conj ζₖ on the unit circle).
//! ```
//!
//! Each obstacle's functions come with their Kelvin reflection in the unit circle, so they
//! vanish on it. Without it, a small circle close to the outer one (the office's sphere world
//! has r = 0.0096 at a gap 0.0019) forces the outer Taylor series to resolve a singularity
//! 0.006 outside the unit circle: thousands of terms (measured: residual 6e-6 at N = 256).
//! With it, the outer series sees only smooth data and the obstacle's own series converges at
//! the rate set by its distance to its mirror image.
//!
//! The reflection terms cancel the logarithmic singularity of the data on each circle (on the
//! unit circle |w − w₀| = |1 − w̄₀w|, on circle k |w − w₀| = |w₀ − cₖ|/rₖ · |w − w₀*ₖ|; the
//! denominators make each obstacle's term vanish on the unit circle), so
//! the data left for h is smooth on every circle however close the goal is to it; its Laurent
//! coefficients then decay at the rate set by the gaps between circles, not by the goal.
//! Every harmonic function of the circle domain has the form of h (logarithmic terms for the
//! periods, one Laurent series per hole, a Taylor series for the outer disk), so the series
//! converges geometrically.
//!
//! Discretisation: collocation at 2N + 1 equispaced nodes per circle — a square system of
//! (M + 1)(2N + 1) real unknowns (per circle 2N Fourier coefficients and one constant or one
//! logarithmic coefficient), factored once per sphere world and N ([`GreenBasis`]); each goal
//! costs one right-hand side (one pass over the nodes), one LU solve and a residual check at
//! the midpoints between nodes ([`GreenBasis::solve`]). On each circle the basis restricted to
//! the circle is exactly the trigonometric basis, so the system is the discrete Fourier
//! projection of the data plus the coupling between circles: well conditioned while the
//! circles are apart.
//!
//! The harmonic measure of obstacle k seen from the goal is the total coefficient of
//! log|w − cₖ| in g: 1 (from the reflection inside disk k) + a′ₖ (the flux of g through circle k
//! divided by 2π).

use crate::C64;
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};

/// Upper ends of the radius buckets of [`Series`] (as |z|²): a query at |z|² in bucket j sums
/// the terms bucket j needs. The last bucket (|z| ≥ 0.995, and anything outside) sums them all.
const BUCKETS_SQ: [f64; 15] = [
    1.0 / 256.0,
    1.0 / 64.0,
    1.0 / 16.0,
    0.125,
    0.25,
    0.36,
    0.5,
    0.64,
    0.75,
    0.85,
    0.92,
    0.96,
    0.98,
    0.99,
    f64::INFINITY,
];

/// A series term is dropped at a query when the whole tail after it, value plus derivative with
/// respect to w (bounded over the query's bucket), is below this: the query then differs from
/// the full sum by less than 1e-16 in h and in h′ (the exact-case tests ask for 1e-12).
pub const TAIL_TOLERANCE: f64 = 1e-16;

/// Σ_{n≥1} coefs[n−1] zⁿ with, per radius bucket, how many leading terms a query there needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub coefs: Vec<C64>,
    /// lens[j]: the terms needed for |z|² ≤ BUCKETS_SQ[j].
    lens: [usize; BUCKETS_SQ.len()],
}

impl Series {
    /// The series with its bucket table; `slope(ρ)` bounds |dz/dw| where |z| ≤ ρ (the
    /// derivative of the n-th term is n cₙ zⁿ⁻¹ dz/dw).
    fn new(coefs: Vec<C64>, slope: impl Fn(f64) -> f64) -> Series {
        let mut lens = [coefs.len(); BUCKETS_SQ.len()];
        for (len, &r2) in lens.iter_mut().zip(&BUCKETS_SQ) {
            if !r2.is_finite() {
                break;
            }
            let rho = r2.sqrt();
            let jac = slope(rho);
            // The tail after n terms, from the end: t_m = |c_m| (ρᵐ + m ρᵐ⁻¹ J).
            let mut tail = 0.0;
            let mut n = coefs.len();
            while n > 0 {
                let m = n as f64;
                let power = rho.powi(n as i32 - 1);
                let t = coefs[n - 1].norm() * power * (rho + m * jac);
                if tail + t > TAIL_TOLERANCE {
                    break;
                }
                tail += t;
                n -= 1;
            }
            *len = n;
        }
        Series { coefs, lens }
    }

    /// The leading terms a query at |z|² = `r2` needs.
    #[inline]
    pub fn at(&self, r2: f64) -> &[C64] {
        let j = BUCKETS_SQ
            .iter()
            .position(|&b| r2 <= b)
            .unwrap_or(BUCKETS_SQ.len() - 1);
        &self.coefs[..self.lens[j]]
    }

    /// Number of terms kept.
    pub fn len(&self) -> usize {
        self.coefs.len()
    }

    /// Whether no term is kept.
    pub fn is_empty(&self) -> bool {
        self.coefs.is_empty()
    }
}

/// The Laurent series of one obstacle circle: Σ coefs[n−1] ζⁿ with ζ = radius / (w − center),
/// minus its reflection in the unit circle.
#[derive(Clone, Debug, PartialEq)]
pub struct CircleSeries {
    pub center: C64,
    pub radius: f64,
    pub coefs: Series,
    /// The conjugate coefficients ᾱ, for the reflection Σ ᾱₙ Zⁿ, Z = r w/(1 − c̄ w).
    pub mirror: Series,
}

/// The per-goal coefficients of h (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct GreenCoefficients {
    /// The constant c.
    pub constant: f64,
    /// βₙ, n = 1.., trailing negligible terms dropped.
    pub outer: Series,
    /// a′ₖ, the logarithmic coefficients (one per obstacle).
    pub logs: Vec<f64>,
    /// αₖₙ per obstacle, trailing negligible terms dropped.
    pub obstacles: Vec<CircleSeries>,
}

/// The collocation system of one sphere world and truncation N, factored.
pub struct GreenBasis {
    centers: Vec<C64>,
    radii: Vec<f64>,
    terms: usize,
    nodes: Vec<C64>,
    checks: Vec<C64>,
    lu: PartialPivLu<f64>,
}

impl std::fmt::Debug for GreenBasis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GreenBasis")
            .field("obstacles", &self.centers.len())
            .field("terms", &self.terms)
            .field("unknowns", &self.nodes.len())
            .finish()
    }
}

/// Coefficients below this (relative to the largest, at least 1) are dropped from the tail of
/// a series: on the closed domain |ζ| ≤ 1, so a dropped term changes h by less than this.
const TAIL_DROP: f64 = 1e-17;

impl GreenBasis {
    /// Factors the collocation system of the circles (unit circle and `obstacles` as
    /// (centre, radius)) with `terms` = N Fourier modes per circle (N ≥ 1).
    pub fn new(obstacles: &[(C64, f64)], terms: usize) -> GreenBasis {
        let terms = terms.max(1);
        let per = 2 * terms + 1;
        let circles = obstacles.len() + 1;
        let size = circles * per;
        let mut nodes = Vec::with_capacity(size);
        let mut checks = Vec::with_capacity(size);
        for j in 0..circles {
            let (c, r) = if j == 0 {
                (C64::new(0.0, 0.0), 1.0)
            } else {
                obstacles[j - 1]
            };
            for i in 0..per {
                let t = std::f64::consts::TAU * i as f64 / per as f64;
                nodes.push(c + r * C64::from_polar(1.0, t));
                checks.push(c + r * C64::from_polar(1.0, t + std::f64::consts::PI / per as f64));
            }
        }
        let mut basis = GreenBasis {
            centers: obstacles.iter().map(|o| o.0).collect(),
            radii: obstacles.iter().map(|o| o.1).collect(),
            terms,
            nodes,
            checks,
            lu: Mat::<f64>::identity(1, 1).partial_piv_lu(),
        };
        let mut rows = vec![0.0; size * size];
        for (i, &w) in basis.nodes.iter().enumerate() {
            basis.row(w, &mut rows[i * size..(i + 1) * size]);
        }
        let a = Mat::<f64>::from_fn(size, size, |i, j| rows[i * size + j]);
        basis.lu = a.partial_piv_lu();
        basis
    }

    /// N, the Fourier modes per circle.
    pub fn terms(&self) -> usize {
        self.terms
    }

    /// Number of real unknowns, (M + 1)(2N + 1).
    pub fn unknowns(&self) -> usize {
        self.nodes.len()
    }

    /// The basis functions of h at w, in unknown order. An obstacle's functions are taken
    /// minus their Kelvin reflection in the unit circle (see the module documentation), so they
    /// vanish on it.
    fn row(&self, w: C64, row: &mut [f64]) {
        let n = self.terms;
        let per = 2 * n + 1;
        row[0] = 1.0;
        let mut p = C64::new(1.0, 0.0);
        for m in 1..=n {
            p *= w;
            row[2 * m - 1] = p.re;
            row[2 * m] = -p.im;
        }
        for (k, (&c, &r)) in self.centers.iter().zip(&self.radii).enumerate() {
            let off = (k + 1) * per;
            let d = w - c;
            let mirror = 1.0 - c.conj() * w;
            row[off] = 0.5 * (d.norm_sqr() / mirror.norm_sqr()).ln();
            let zeta = r / d;
            let big_z = r * w / mirror;
            let mut p = C64::new(1.0, 0.0);
            let mut q = C64::new(1.0, 0.0);
            for m in 1..=n {
                p *= zeta;
                q *= big_z;
                // Re(α ζᵐ) − Re(ᾱ Zᵐ) with α = a + ib.
                row[off + 2 * m - 1] = p.re - q.re;
                row[off + 2 * m] = -p.im - q.im;
            }
        }
    }

    /// Solves for h with boundary values `data(w)` at the nodes; returns the coefficients and
    /// the largest |h − data| at the midpoints between nodes (the accuracy of the truncation).
    pub fn solve(&self, data: impl Fn(C64) -> f64) -> (GreenCoefficients, f64) {
        let size = self.nodes.len();
        let b = Mat::<f64>::from_fn(size, 1, |i, _| data(self.nodes[i]));
        let x = self.lu.solve(&b);
        let n = self.terms;
        let per = 2 * n + 1;
        let series = |off: usize| -> Vec<C64> {
            let mut coefs: Vec<C64> = (1..=n)
                .map(|m| C64::new(x[(off + 2 * m - 1, 0)], x[(off + 2 * m, 0)]))
                .collect();
            let scale = coefs.iter().fold(1.0f64, |s, c| s.max(c.norm()));
            while coefs.last().is_some_and(|c| c.norm() < TAIL_DROP * scale) {
                coefs.pop();
            }
            coefs
        };
        let coefficients = GreenCoefficients {
            constant: x[(0, 0)],
            // |dw/dw| = 1.
            outer: Series::new(series(0), |_| 1.0),
            logs: (0..self.centers.len())
                .map(|k| x[((k + 1) * per, 0)])
                .collect(),
            obstacles: (0..self.centers.len())
                .map(|k| {
                    let (c, r) = (self.centers[k], self.radii[k]);
                    let alpha = series((k + 1) * per);
                    let conj = alpha.iter().map(|a| a.conj()).collect();
                    CircleSeries {
                        center: c,
                        radius: r,
                        // dζ/dw = −ζ²/r; dZ/dw = r/(1 − c̄w)² with |1 − c̄w| ≥ 1 − |c| on |w| ≤ 1.
                        coefs: Series::new(alpha, |rho| rho * rho / r),
                        mirror: Series::new(conj, |_| r / ((1.0 - c.norm()) * (1.0 - c.norm()))),
                    }
                })
                .collect(),
        };
        let residual = self.checks.iter().fold(0.0f64, |worst, &w| {
            let e = (coefficients.value(w) - data(w)).abs();
            if e.is_nan() { f64::NAN } else { worst.max(e) }
        });
        (coefficients, residual)
    }
}

impl GreenCoefficients {
    /// h(w).
    pub fn value(&self, w: C64) -> f64 {
        let mut h = self.constant + (w * horner(&self.outer.coefs, w)).re;
        for (s, &a) in self.obstacles.iter().zip(&self.logs) {
            let d = w - s.center;
            let mirror = 1.0 - s.center.conj() * w;
            let zeta = s.radius / d;
            let big_z = s.radius * w / mirror;
            h += 0.5 * a * (d.norm_sqr() / mirror.norm_sqr()).ln()
                + (zeta * horner(&s.coefs.coefs, zeta)).re
                - (big_z * horner(&s.mirror.coefs, big_z)).re;
        }
        h
    }

    /// h(w) and the complex derivative h′(w) of its complex potential (∇h = conj(h′)).
    #[inline]
    pub fn value_d1(&self, w: C64) -> (f64, C64) {
        let (p, dp) = horner_d1(self.outer.at(w.norm_sqr()), w);
        let mut h = self.constant + p.re;
        let mut dh = dp;
        for (s, &a) in self.obstacles.iter().zip(&self.logs) {
            let d = w - s.center;
            let inv = d.inv();
            let zeta = s.radius * inv;
            let mirror = 1.0 - s.center.conj() * w;
            let minv = mirror.inv();
            let big_z = s.radius * w * minv;
            let (p, dp) = horner_d1(s.coefs.at(zeta.norm_sqr()), zeta);
            let (q, dq) = horner_d1(s.mirror.at(big_z.norm_sqr()), big_z);
            h += 0.5 * a * (d.norm_sqr() * minv.norm_sqr()).ln() + p.re - q.re;
            // dζ/dw = −ζ/d, dZ/dw = r/(1 − c̄w)², d log(1 − c̄w)/dw = −c̄/(1 − c̄w).
            dh += a * (inv + s.center.conj() * minv)
                - dp * zeta * inv
                - dq * (s.radius * minv * minv);
        }
        (h, dh)
    }

    /// h(w), h′(w) and h″(w).
    pub fn value_d2(&self, w: C64) -> (f64, C64, C64) {
        let (p, dp, ddp) = horner_d2(&self.outer.coefs, w);
        let mut h = self.constant + p.re;
        let mut dh = dp;
        let mut ddh = ddp;
        for (s, &a) in self.obstacles.iter().zip(&self.logs) {
            let d = w - s.center;
            let inv = d.inv();
            let zeta = s.radius * inv;
            let cb = s.center.conj();
            let mirror = 1.0 - cb * w;
            let minv = mirror.inv();
            let big_z = s.radius * w * minv;
            let (p, dp, ddp) = horner_d2(&s.coefs.coefs, zeta);
            let (q, dq, ddq) = horner_d2(&s.mirror.coefs, big_z);
            h += 0.5 * a * (d.norm_sqr() * minv.norm_sqr()).ln() + p.re - q.re;
            let dz = -zeta * inv; // dζ/dw
            let ddz = -2.0 * dz * inv; // d²ζ/dw² = 2ζ/d²
            let dbz = s.radius * minv * minv; // dZ/dw
            let ddbz = 2.0 * cb * dbz * minv; // d²Z/dw²
            dh += a * (inv + cb * minv) + dp * dz - dq * dbz;
            ddh += a * (-inv * inv + cb * cb * minv * minv) + ddp * dz * dz + dp * ddz
                - (ddq * dbz * dbz + dq * ddbz);
        }
        (h, dh, ddh)
    }

    /// Total number of series terms kept: what a query next to every circle sums (queries
    /// elsewhere sum only the terms their radius buckets need).
    pub fn term_count(&self) -> usize {
        self.outer.len()
            + self
                .obstacles
                .iter()
                .map(|s| 2 * s.coefs.len())
                .sum::<usize>()
    }
}

/// Σ_{n≥1} coefs[n−1] ζ^{n−1}.
#[inline]
fn horner(coefs: &[C64], z: C64) -> C64 {
    coefs
        .iter()
        .rev()
        .fold(C64::new(0.0, 0.0), |acc, &c| acc * z + c)
}

/// P(z) = Σ_{n≥1} coefs[n−1] zⁿ and P′(z), by two interleaved Horner chains in u = z².
///
/// A single Horner chain is latency-bound (each step waits for the previous complex multiply,
/// ~8 cycles); splitting Q(z) = Σ coefs[n] zⁿ into its even and odd parts A(u) + z B(u) gives
/// two independent chains of half the length, so the query's series cost about half as much.
#[inline]
fn horner_d1(coefs: &[C64], z: C64) -> (C64, C64) {
    let u = z * z;
    let zero = C64::new(0.0, 0.0);
    // Q(z) = A(u) + z B(u), A = Σ coefs[2j] uʲ, B = Σ coefs[2j+1] uʲ.
    let (mut a, mut da, mut b, mut db) = (zero, zero, zero, zero);
    let mut pairs = coefs.chunks_exact(2);
    let odd = pairs.remainder().first().copied();
    if let Some(c) = odd {
        a = c;
    }
    for pair in pairs.by_ref().rev() {
        da = da * u + a;
        a = a * u + pair[0];
        db = db * u + b;
        b = b * u + pair[1];
    }
    // Q = A + zB, Q′ = 2z A′ + B + 2z² B′; P = zQ, P′ = Q + zQ′.
    let q = a + z * b;
    let dq = 2.0 * z * da + b + 2.0 * u * db;
    (z * q, q + z * dq)
}

/// P(z), P′(z), P″(z) for P as in [`horner_d1`].
#[inline]
fn horner_d2(coefs: &[C64], z: C64) -> (C64, C64, C64) {
    let mut p = C64::new(0.0, 0.0);
    let mut dp = C64::new(0.0, 0.0);
    let mut ddp = C64::new(0.0, 0.0);
    for &c in coefs.iter().rev() {
        ddp = ddp * z + 2.0 * dp;
        dp = dp * z + p;
        p = p * z + c;
    }
    // Q, Q′, Q″ → P = zQ, P′ = Q + zQ′, P″ = 2Q′ + zQ″.
    (z * p, p + z * dp, 2.0 * dp + z * ddp)
}
