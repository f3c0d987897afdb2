//! [`FarField`]: one boundary's part of a Cauchy sum, S(z) = Σ_j a_j/(η_j − z), as a power
//! series valid away from that boundary — so a point far from most boundaries pays a few dozen
//! terms for each instead of all its nodes.
//!
//! ```text
//! obstacle (z outside the disk |ζ − c| ≤ R holding the nodes), v = R/(z − c):
//!     S(z) = −(1/R) Σ_p Â_p v^{p+1},   Â_p = Σ_j a_j ((η_j − c)/R)^p
//! outer boundary (z inside the disk |ζ − c| < r free of nodes), u = (z − c)/r:
//!     S(z) = (1/r) Σ_p B̂_p u^p,        B̂_p = Σ_j a_j (r/(η_j − c))^{p+1}
//! ```
//!
//! The scaled coefficients are bounded by Σ_j |a_j|, so after p terms with ratio q = |v| (or
//! |u|) the tail is at most Σ|a_j|/dist · q^p/(1 − q): the series is used with the fewest
//! blocks of eight terms for which q^p/(1 − q) ≤ [`SERIES_TOLERANCE`], when that is at most
//! [`MAX_TERMS`] (q ≲ 0.45, points ≥ 2.2 R from an obstacle's centre) *and* cheaper than the
//! boundary's direct sum (a block of terms costs about a block of eight nodes, plus a fixed
//! setup); the direct sum is used otherwise. The truncation error is then below the rounding
//! of the direct sum itself.

use crate::C64;

/// Relative truncation error of the series (against the size of the boundary's contribution).
pub const SERIES_TOLERANCE: f64 = 1e-17;

/// Most terms stored per series (a multiple of 8: terms are summed in blocks of eight).
pub const MAX_TERMS: usize = 48;

/// Which side of its nodes a series converges on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Outside the disk that holds the nodes (an obstacle).
    Exterior,
    /// Inside the disk that no node enters (the outer boundary).
    Interior,
}

/// The series of three Cauchy sums over one boundary (denominator, F and F′ weights).
#[derive(Clone, Debug)]
pub struct FarField {
    side: Side,
    center: C64,
    /// R (exterior) or r (interior).
    radius: f64,
    /// Coefficients of the three sums (den, f, d), eight powers per block.
    blocks: Vec<CoefficientBlock>,
    /// max_j |w_j|, for the closeness bound.
    max_weight: f64,
    /// For b = 1..=MAX_TERMS/8: the largest q² at which 8b terms reach [`SERIES_TOLERANCE`].
    max_ratio2: [f64; MAX_TERMS / LANES],
}

/// Direct-sum blocks a series costs beyond its own blocks (centre offset, division, powers).
const SERIES_SETUP_BLOCKS: usize = 2;

/// Powers per block of coefficients.
const LANES: usize = 8;

/// c_p for p = 8b..8b+8 of the three sums, split into real and imaginary parts.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
struct CoefficientBlock {
    re: [[f64; LANES]; 3],
    im: [[f64; LANES]; 3],
}

/// The three sums of a Cauchy sum at a point — Σ w c, Σ wF c, Σ wF′ c — and its closeness
/// max_j |w_j|²/|η_j − z|² (for a series, an upper bound of it): the same for a boundary's
/// series, a direct sum and the total ([`super::cauchy`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sums {
    pub den: C64,
    pub f: C64,
    pub d: C64,
    pub close2: f64,
}

impl Sums {
    /// Adds `other`'s sums and takes the larger closeness.
    #[inline(always)]
    pub fn add(&mut self, other: &Sums) {
        self.den += other.den;
        self.f += other.f;
        self.d += other.d;
        self.close2 = self.close2.max(other.close2);
    }
}

impl FarField {
    /// The series for nodes `eta` with the weights of the three sums `a = [w, wF, wF′]`.
    /// `None` when the nodes leave no disk to expand in (an interior side whose nodes surround
    /// no point with room to spare).
    pub fn new(side: Side, eta: &[C64], a: [&[C64]; 3]) -> Option<Self> {
        let n = eta.len();
        if n == 0 {
            return None;
        }
        let center = eta.iter().sum::<C64>() / n as f64;
        let distances = eta.iter().map(|e| (e - center).norm());
        let radius = match side {
            Side::Exterior => distances.fold(0.0, f64::max),
            Side::Interior => distances.fold(f64::INFINITY, f64::min),
        };
        if !(radius > 0.0 && radius.is_finite()) {
            return None;
        }
        let mut coefficients = vec![[C64::new(0.0, 0.0); 3]; MAX_TERMS];
        for (j, &e) in eta.iter().enumerate() {
            // Exterior: ((η − c)/R)^p; interior: (r/(η − c))^{p+1}.
            let ratio = match side {
                Side::Exterior => (e - center) / radius,
                Side::Interior => radius / (e - center),
            };
            let mut power = match side {
                Side::Exterior => C64::new(1.0, 0.0),
                Side::Interior => ratio,
            };
            for c in coefficients.iter_mut() {
                for s in 0..3 {
                    c[s] += a[s][j] * power;
                }
                power *= ratio;
            }
        }
        let max_weight = a[0].iter().map(|w| w.norm()).fold(0.0, f64::max);
        // Largest q with q^p/(1 − q) ≤ tolerance for p = 8, 16, …, by bisection (done once).
        let max_ratio2 = std::array::from_fn(|b| {
            let p = (LANES * (b + 1)) as i32;
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            for _ in 0..60 {
                let q = 0.5 * (lo + hi);
                if q.powi(p) / (1.0 - q) <= SERIES_TOLERANCE {
                    lo = q;
                } else {
                    hi = q;
                }
            }
            lo * lo
        });
        let mut blocks = vec![CoefficientBlock::default(); MAX_TERMS / LANES];
        for (p, c) in coefficients.iter().enumerate() {
            for (s, c) in c.iter().enumerate() {
                blocks[p / LANES].re[s][p % LANES] = c.re;
                blocks[p / LANES].im[s][p % LANES] = c.im;
            }
        }
        Some(Self {
            side,
            center,
            radius,
            blocks,
            max_weight,
            max_ratio2,
        })
    }

    /// Σ_{p < 8·blocks} c_p x^p for the three sums. Not Horner's rule, whose chain of dependent
    /// multiplications is the bottleneck: the powers x^0..x^7 by a depth-3 tree, later blocks of
    /// eight by one multiplication with x^8 each, and dot products with a fixed lane order (so
    /// every instruction set gives the same bits).
    #[inline(always)]
    fn series(&self, x: C64, blocks: usize) -> [C64; 3] {
        let x2 = x * x;
        let x4 = x2 * x2;
        let first = [
            C64::new(1.0, 0.0),
            x,
            x2,
            x2 * x,
            x4,
            x4 * x,
            x4 * x2,
            x4 * (x2 * x),
        ];
        let x8 = x4 * x4;
        let mut pr: [f64; LANES] = first.map(|p| p.re);
        let mut pi: [f64; LANES] = first.map(|p| p.im);
        let mut acc = [[[0.0f64; LANES]; 2]; 3];
        for b in 0..blocks {
            if b > 0 {
                for l in 0..LANES {
                    let (r, i) = (pr[l], pi[l]);
                    pr[l] = r * x8.re - i * x8.im;
                    pi[l] = r * x8.im + i * x8.re;
                }
            }
            let block = &self.blocks[b];
            for (s, acc) in acc.iter_mut().enumerate() {
                for l in 0..LANES {
                    let (cr, ci) = (block.re[s][l], block.im[s][l]);
                    acc[0][l] += cr * pr[l] - ci * pi[l];
                    acc[1][l] += cr * pi[l] + ci * pr[l];
                }
            }
        }
        let total = |a: &[f64; LANES]| a.iter().fold(0.0, |s, v| s + v);
        [0, 1, 2].map(|s| C64::new(total(&acc[s][0]), total(&acc[s][1])))
    }

    /// The three sums at z, or `None` when z is too near the nodes for the series or the
    /// series would cost more than the direct sum over `direct_blocks` blocks of eight nodes.
    #[inline(always)]
    pub fn sums(&self, z: C64, direct_blocks: usize) -> Option<Sums> {
        let offset = z - self.center;
        let d2 = offset.norm_sqr();
        let r2 = self.radius * self.radius;
        // q² = R²/|z − c|² (exterior) or |z − c|²/r² (interior), without a square root.
        let q2 = match self.side {
            Side::Exterior => r2 / d2,
            Side::Interior => d2 / r2,
        };
        // Fewest blocks of eight terms whose truncation error is below the tolerance; a block
        // of series terms costs about as much as a block of direct nodes, plus a fixed setup.
        let blocks = self.max_ratio2.iter().position(|&m| q2 <= m)? + 1;
        if blocks + SERIES_SETUP_BLOCKS > direct_blocks {
            return None;
        }
        let distance = d2.sqrt();
        let x = match self.side {
            Side::Exterior => self.radius / offset,
            Side::Interior => offset / self.radius,
        };
        let acc = self.series(x, blocks);
        let (scale, gap) = match self.side {
            // −(1/R) v Σ Â_p v^p.
            Side::Exterior => (-x / self.radius, distance - self.radius),
            Side::Interior => (C64::new(1.0 / self.radius, 0.0), self.radius - distance),
        };
        let close = self.max_weight / gap;
        Some(Sums {
            den: acc[0] * scale,
            f: acc[1] * scale,
            d: acc[2] * scale,
            close2: close * close,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direct(eta: &[C64], a: &[C64], z: C64) -> C64 {
        eta.iter().zip(a).map(|(e, a)| a / (e - z)).sum()
    }

    #[test]
    fn series_match_the_direct_sums_where_they_are_used() {
        let n = 200;
        let eta_out: Vec<C64> = (0..n)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / n as f64;
                C64::new(1.6 * t.cos(), 1.3 * t.sin())
            })
            .collect();
        let eta_in: Vec<C64> = eta_out
            .iter()
            .map(|e| e * 0.1 + C64::new(0.4, 0.2))
            .collect();
        let a: Vec<C64> = (0..n)
            .map(|j| C64::from_polar(0.05, 0.3 * j as f64))
            .collect();
        let b: Vec<C64> = a.iter().map(|x| x * C64::new(0.3, 2.0)).collect();
        let c: Vec<C64> = a.iter().map(|x| x.conj()).collect();
        for (side, eta) in [(Side::Exterior, &eta_in), (Side::Interior, &eta_out)] {
            let far = FarField::new(side, eta, [&a, &b, &c]).unwrap();
            let mut used = 0;
            for k in 0..400 {
                let z = C64::from_polar(0.02 + 0.004 * k as f64, 2.4 * k as f64);
                let Some(s) = far.sums(z, usize::MAX) else {
                    continue;
                };
                used += 1;
                for (got, weights) in [(s.den, &a), (s.f, &b), (s.d, &c)] {
                    let exact = direct(eta, weights, z);
                    let scale: f64 = eta
                        .iter()
                        .zip(weights.iter())
                        .map(|(e, w)| w.norm() / (e - z).norm())
                        .sum();
                    assert!((got - exact).norm() <= 1e-15 * scale, "{side:?} at {z}");
                }
                let nearest = eta.iter().map(|e| (e - z).norm()).fold(f64::MAX, f64::min);
                assert!(s.close2.sqrt() >= 0.05 / nearest * (1.0 - 1e-12));
            }
            assert!(used > 50, "{side:?}: series used at {used} points only");
        }
    }
}
