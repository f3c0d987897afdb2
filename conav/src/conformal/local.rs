//! [`Local`]: the part of a Cauchy sum that comes from nodes far from a point, S(z) =
//! Σ_j a_j/(η_j − z), as a power series about a centre — the local expansion of a cell of
//! [`super::cells`], so a point pays a few dozen terms for every far node at once.
//!
//! ```text
//! the disk |ζ − c| < r holds no node, u = (z − c)/r:
//!     S(z) = (1/r) Σ_p B̂_p u^p,   B̂_p = Σ_j a_j (r/(η_j − c))^{p+1}
//! ```
//!
//! The scaled coefficients are bounded by Σ_j |a_j|, so after p terms at |u| = q the tail is at
//! most Σ|a_j|/(r − |z − c|) · q^p/(1 − q): a point uses the fewest blocks of eight terms for
//! which q^p/(1 − q) ≤ [`SERIES_TOLERANCE`], at most [`MAX_TERMS`] (q ≲ 0.37; a cell's points
//! have q ≤ 1/3). The truncation
//! error is then below the rounding of the direct sum itself.

use super::cauchy::{Block, LANES, Sums, detect, dispatch};
use crate::C64;

/// Relative truncation error of the series (against the size of the far nodes' contribution).
pub const SERIES_TOLERANCE: f64 = 1e-17;

/// Most terms of a series (a multiple of [`LANES`]: terms are summed in blocks of eight).
pub const MAX_TERMS: usize = 40;

/// Blocks of eight terms at most.
const MAX_BLOCKS: usize = MAX_TERMS / LANES;

/// The series of the three sums of a Cauchy sum (denominator, F and F′ weights) over the nodes
/// outside a disk.
#[derive(Clone, Debug)]
pub struct Local {
    center: C64,
    /// r: no node is nearer to the centre.
    radius: f64,
    /// Coefficients B̂_p of the three sums, eight powers per block; as many blocks as the
    /// farthest point the series was built for needs.
    blocks: Vec<CoefficientBlock>,
    /// max_j |w_j|²/|η_j − z|² over the far nodes and every point within the reach.
    close2: f64,
}

/// B̂_p for p = 8b..8b+8 of the three sums, split into real and imaginary parts.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
struct CoefficientBlock {
    re: [[f64; LANES]; 3],
    im: [[f64; LANES]; 3],
}

/// For b = 1..=[`MAX_BLOCKS`]: the largest q² at which 8b terms reach [`SERIES_TOLERANCE`].
fn max_ratio2() -> &'static [f64; MAX_BLOCKS] {
    static TABLE: std::sync::OnceLock<[f64; MAX_BLOCKS]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        // Largest q with q^p/(1 − q) ≤ tolerance, by bisection.
        std::array::from_fn(|b| {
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
        })
    })
}

/// Fewest blocks of eight terms that reach the tolerance at ratio² `q2`.
#[inline(always)]
fn blocks_for(q2: f64) -> Option<usize> {
    max_ratio2().iter().position(|&m| q2 <= m).map(|b| b + 1)
}

/// Largest ratio |z − c|/r a series can serve ([`MAX_TERMS`] terms).
pub fn max_ratio() -> f64 {
    max_ratio2()[MAX_BLOCKS - 1].sqrt()
}

/// A series under construction: all [`MAX_TERMS`] coefficients of the three sums, to which
/// nodes can be added and which can be moved to a nearby centre ([`super::cells`] builds a
/// cell's series from its parent's).
#[derive(Clone, Debug)]
pub struct Expansion {
    center: C64,
    radius: f64,
    coefficients: Box<[[C64; MAX_TERMS]; 3]>,
    /// Whether any node was added.
    has_nodes: bool,
}

impl Expansion {
    /// No nodes yet, about `center`, for nodes at least `radius` from it.
    pub fn new(center: C64, radius: f64) -> Self {
        Expansion {
            center,
            radius,
            coefficients: Box::new([[C64::new(0.0, 0.0); MAX_TERMS]; 3]),
            has_nodes: false,
        }
    }

    /// The centre c.
    pub fn center(&self) -> C64 {
        self.center
    }

    /// r: every node added is at least this far from the centre.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Adds the nodes of `blocks`, which must all be at least the radius from the centre
    /// (padding nodes of weight zero add nothing).
    pub fn add<'a>(&mut self, blocks: impl Iterator<Item = &'a Block>) {
        let (center, radius) = (self.center, self.radius);
        let blocks: Vec<&Block> = blocks.collect();
        let mut acc = Box::new([[[0.0f64; LANES]; 6]; MAX_TERMS]);
        dispatch!(detect(), powers(
            center: C64 = center,
            radius: f64 = radius,
            blocks: &[&Block] = &blocks,
            acc: &mut Powers = &mut acc
        ) -> ());
        let total = |a: &[f64; LANES]| a.iter().fold(0.0, |s, v| s + v);
        for (p, a) in acc.iter().enumerate() {
            for s in 0..3 {
                self.coefficients[s][p] += C64::new(total(&a[2 * s]), total(&a[2 * s + 1]));
            }
        }
        self.has_nodes = true;
    }

    /// The same sums about `center` for nodes at least `radius` from it; `radius` must be at
    /// most this radius minus the move |center − c|.
    ///
    /// With u = (z − c)/r = σv + δ̂ (v = (z − c′)/r′, σ = r′/r, δ̂ = (c′ − c)/r), the polynomial
    /// Σ B̂_p u^p is shifted to powers of u − δ̂ by repeated synthetic division, and
    /// B̂′_k = σ^{k+1} A_k. |δ̂| ≤ 1 − σ keeps the shift stable: σ^{k+1} Σ_p C(p, k)|δ̂|^{p−k}
    /// = σ^{k+1}/(1 − |δ̂|)^{k+1} ≤ 1, so no coefficient grows beyond the bound Σ|a_j|.
    pub fn moved(&self, center: C64, radius: f64) -> Expansion {
        let sigma = radius / self.radius;
        let delta = (center - self.center) / self.radius;
        let mut coefficients = self.coefficients.clone();
        let [a, b, c] = &mut *coefficients;
        // The three sums side by side: three independent chains of dependent steps.
        for i in 0..MAX_TERMS - 1 {
            for j in (i..MAX_TERMS - 1).rev() {
                a[j] += delta * a[j + 1];
                b[j] += delta * b[j + 1];
                c[j] += delta * c[j + 1];
            }
        }
        let mut scale = sigma;
        for p in 0..MAX_TERMS {
            a[p] *= scale;
            b[p] *= scale;
            c[p] *= scale;
            scale *= sigma;
        }
        Expansion {
            center,
            radius,
            coefficients,
            has_nodes: self.has_nodes,
        }
    }

    /// The series for points within `reach` of the centre, with the fewest blocks of terms
    /// that reach the tolerance there, and `close2` ≥ max |w_j|²/|η_j − z|² over the nodes and
    /// those points; `None` if no node was added or `reach` is too far.
    pub fn finish(&self, reach: f64, close2: f64) -> Option<Local> {
        if !self.has_nodes {
            return None;
        }
        let q = reach / self.radius;
        let count = blocks_for(q * q * (1.0 + 1e-9))?;
        let mut blocks = vec![CoefficientBlock::default(); count];
        for (s, c) in self.coefficients.iter().enumerate() {
            for (p, c) in c[..count * LANES].iter().enumerate() {
                blocks[p / LANES].re[s][p % LANES] = c.re;
                blocks[p / LANES].im[s][p % LANES] = c.im;
            }
        }
        Some(Local {
            center: self.center,
            radius: self.radius,
            blocks,
            close2,
        })
    }
}

/// Per power and lane, the six real parts of Σ a_j (r/(η_j − c))^{p+1}.
type Powers = [[[f64; LANES]; 6]; MAX_TERMS];

/// The loop of [`Expansion::add`], adding to `acc`: nodes in lanes,
/// as in the direct sum (`acc` is a `&mut` so the compiler knows it aliases no block);
/// `inline(always)` so each caller compiles it for its own instruction set.
#[inline(always)]
fn powers(center: C64, radius: f64, blocks: &[&Block], acc: &mut Powers) {
    for b in blocks {
        let (mut rr, mut ri) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            // r/(η − c) = r·conj(η − c)/|η − c|²
            let (dx, dy) = (b.x[l] - center.re, b.y[l] - center.im);
            let s = radius / (dx * dx + dy * dy);
            rr[l] = dx * s;
            ri[l] = -(dy * s);
        }
        let (mut pr, mut pi) = (rr, ri);
        let pairs = [(&b.wr, &b.wi), (&b.fr, &b.fi), (&b.dr, &b.di)];
        for a in acc.iter_mut() {
            // Whole-lane expressions (fully unrolled, then vectorised).
            for (s, (xr, xi)) in pairs.iter().enumerate() {
                let re: [f64; LANES] = std::array::from_fn(|l| xr[l] * pr[l] - xi[l] * pi[l]);
                let im: [f64; LANES] = std::array::from_fn(|l| xr[l] * pi[l] + xi[l] * pr[l]);
                a[2 * s] = std::array::from_fn(|l| a[2 * s][l] + re[l]);
                a[2 * s + 1] = std::array::from_fn(|l| a[2 * s + 1][l] + im[l]);
            }
            (pr, pi) = (
                std::array::from_fn(|l| pr[l] * rr[l] - pi[l] * ri[l]),
                std::array::from_fn(|l| pr[l] * ri[l] + pi[l] * rr[l]),
            );
        }
    }
}

impl Local {
    /// Σ_{p < 8·blocks} B̂_p u^p for the three sums. Not Horner's rule, whose chain of dependent
    /// multiplications is the bottleneck: the powers u^0..u^7 by a depth-3 tree, later blocks of
    /// eight by one multiplication with u^8 each, and dot products with a fixed lane order (so
    /// every instruction set gives the same bits).
    #[inline(always)]
    fn series(&self, u: C64, blocks: usize) -> [C64; 3] {
        let u2 = u * u;
        let u4 = u2 * u2;
        let first = [
            C64::new(1.0, 0.0),
            u,
            u2,
            u2 * u,
            u4,
            u4 * u,
            u4 * u2,
            u4 * (u2 * u),
        ];
        let u8 = u4 * u4;
        let mut pr: [f64; LANES] = first.map(|p| p.re);
        let mut pi: [f64; LANES] = first.map(|p| p.im);
        let mut acc = [[[0.0f64; LANES]; 2]; 3];
        for (b, block) in self.blocks[..blocks].iter().enumerate() {
            if b > 0 {
                for l in 0..LANES {
                    let (r, i) = (pr[l], pi[l]);
                    pr[l] = r * u8.re - i * u8.im;
                    pi[l] = r * u8.im + i * u8.re;
                }
            }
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

    /// The three sums over the far nodes at z, or `None` when z is farther from the centre than
    /// the series was built for.
    #[inline(always)]
    pub fn sums(&self, z: C64) -> Option<Sums> {
        let u = (z - self.center) / self.radius;
        let blocks = blocks_for(u.norm_sqr())?;
        if blocks > self.blocks.len() {
            return None;
        }
        let acc = self.series(u, blocks);
        let scale = 1.0 / self.radius;
        Some(Sums {
            den: acc[0] * scale,
            f: acc[1] * scale,
            d: acc[2] * scale,
            close2: self.close2,
        })
    }

    /// Terms stored (at most [`MAX_TERMS`]).
    pub fn terms(&self) -> usize {
        self.blocks.len() * LANES
    }

    /// Heap memory of the coefficients, in bytes.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.blocks.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conformal::cauchy::pack;

    #[test]
    fn series_match_the_direct_sums_within_their_reach() {
        let n = 203;
        let eta: Vec<C64> = (0..n)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / n as f64;
                C64::new(1.6 * t.cos(), 1.3 * t.sin())
            })
            .collect();
        let w: Vec<C64> = (0..n)
            .map(|j| C64::from_polar(0.05, 0.3 * j as f64))
            .collect();
        // Values F and derivatives F′; the sums weigh them by w.
        let values: Vec<C64> = eta.iter().map(|e| e * e + 0.5).collect();
        let derivs: Vec<C64> = eta.iter().map(|e| 2.0 * e).collect();
        let blocks = pack(&eta, &w, &values, &derivs);
        let f: Vec<C64> = w.iter().zip(&values).map(|(w, v)| w * v).collect();
        let d: Vec<C64> = w.iter().zip(&derivs).map(|(w, v)| w * v).collect();
        let center = C64::new(0.3, -0.2);
        let nearest = eta
            .iter()
            .map(|e| (e - center).norm())
            .fold(f64::MAX, f64::min);
        let reach = 0.25 * nearest;
        let mut expansion = Expansion::new(center, nearest);
        expansion.add(blocks.iter());
        let local = expansion.finish(reach, 0.0).unwrap();
        assert!(local.terms() < MAX_TERMS, "{} terms", local.terms());
        for k in 0..400 {
            let z = center + C64::from_polar(reach * (k as f64 / 400.0).sqrt(), 2.4 * k as f64);
            let s = local.sums(z).expect("within reach");
            for (got, a) in [(s.den, &w), (s.f, &f), (s.d, &d)] {
                let exact: C64 = eta.iter().zip(a).map(|(e, a)| a / (e - z)).sum();
                let scale: f64 = eta
                    .iter()
                    .zip(a.iter())
                    .map(|(e, a)| a.norm() / (e - z).norm())
                    .sum();
                assert!(
                    (got - exact).norm() <= 1e-15 * scale,
                    "at {z}: {got} vs {exact} (scale {scale})"
                );
            }
        }
        // Moved to a centre within the first disk, and still the direct sums.
        let to = center + C64::new(0.2, -0.1) * nearest;
        let radius = nearest - (to - center).norm();
        let moved = expansion
            .moved(to, radius)
            .finish(radius / 3.0, 0.0)
            .unwrap();
        for k in 0..100 {
            let z = to + C64::from_polar(radius / 3.0, 0.7 * k as f64);
            let s = moved.sums(z).expect("within reach");
            let exact: C64 = eta.iter().zip(&f).map(|(e, a)| a / (e - z)).sum();
            let scale: f64 = eta
                .iter()
                .zip(&f)
                .map(|(e, a)| a.norm() / (e - z).norm())
                .sum();
            assert!((s.f - exact).norm() <= 1e-15 * scale, "moved, at {z}");
        }
        // Beyond the reach it declines rather than answer with too few terms.
        assert!(local.sums(center + 0.9 * nearest).is_none());
    }
}
