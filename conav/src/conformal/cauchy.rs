//! [`CauchySum`]: the barycentric Cauchy formula laid out for SIMD — the hot loop of every map
//! evaluation. Unlike the plain trapezoidal Cauchy integral (O(1) error within a node spacing
//! of Γ), the quotient form stays accurate up to the boundary: the quadrature errors of
//! numerator and denominator cancel (MATH-NOTES: 1e-15 down to 1e-8 from Γ).
//!
//! ```text
//! c_j = 1/(η_j − z),   F(z) ≈ Σ_j (w_j F_j) c_j / Σ_j w_j c_j,   F′(z) ≈ Σ_j (w_j F′_j) c_j / Σ_j w_j c_j
//! ```
//!
//! The products w_j F_j and w_j F′_j are formed once. Nodes are stored in blocks of [`LANES`]
//! (structure of arrays inside a block), each lane with its own accumulators, and the lanes
//! are added in a fixed order at the end. The summation order is therefore fixed by the data,
//! not by the instruction set: the AVX2 and AVX-512 paths (chosen at run time on x86-64) and
//! the portable path give bit-identical results, and no operation is fused (Rust never
//! contracts a·b + c). The last block is padded with far-away nodes of weight zero, which add exact zeros.
//!
//! The same pass yields two location indicators for free: the denominator divided by 2πi (the
//! trapezoidal winding number of the boundary around z: ≈ 1 inside the domain, ≈ 0 outside,
//! both to ~e^{−2π d} at d local node spacings from the boundary) and the closeness
//! max_j |w_j|/|η_j − z|, the inverse distance to the nearest node in units of its local
//! spacing |w_j| = |η′_j|·h_b.
//!
//! With [`CauchySum::with_cells`], a point sums only the nodes near it and takes the rest from
//! its cell's series ([`super::cells`]); the near nodes carry the quadrature error that the
//! quotient cancels, so the accuracy up to the boundary is the direct sum's, and the series
//! adds an error below its rounding (a closeness bound for the far nodes comes with it).

use super::cells::Cells;
use crate::C64;

/// Nodes per block: one AVX-512 register, two AVX2 registers, four SSE2 registers.
pub const LANES: usize = 8;

/// Coordinate of the padding nodes: far from any workspace, and its square is finite.
const PAD: f64 = 1e100;

/// Eight nodes with their weights w_j, the products w_j F_j and w_j F′_j, and |w_j|² (zero for
/// padding nodes).
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub struct Block {
    pub x: [f64; LANES],
    pub y: [f64; LANES],
    pub wr: [f64; LANES],
    pub wi: [f64; LANES],
    pub fr: [f64; LANES],
    pub fi: [f64; LANES],
    pub dr: [f64; LANES],
    pub di: [f64; LANES],
    /// |w_j|², for the closeness.
    pub ww: [f64; LANES],
}

/// The nodes, weights, values and derivatives as blocks, the last one padded with far-away
/// nodes of weight zero.
pub fn pack(nodes: &[C64], weights: &[C64], values: &[C64], derivs: &[C64]) -> Vec<Block> {
    let n = nodes.len();
    assert!(
        weights.len() == n && values.len() == n && derivs.len() == n,
        "lengths: nodes {n}, weights {}, values {}, derivs {}",
        weights.len(),
        values.len(),
        derivs.len()
    );
    let mut blocks = vec![
        Block {
            x: [PAD; LANES],
            y: [PAD; LANES],
            ..Block::default()
        };
        n.div_ceil(LANES)
    ];
    for j in 0..n {
        let (b, l) = (&mut blocks[j / LANES], j % LANES);
        let w = weights[j];
        let (f, d) = (w * values[j], w * derivs[j]);
        b.x[l] = nodes[j].re;
        b.y[l] = nodes[j].im;
        b.wr[l] = w.re;
        b.wi[l] = w.im;
        b.fr[l] = f.re;
        b.fi[l] = f.im;
        b.dr[l] = d.re;
        b.di[l] = d.im;
        b.ww[l] = w.norm_sqr();
    }
    blocks
}

/// Calls the `#[inline(always)]` function `$f` compiled for `$kernel`: one
/// `#[target_feature]` copy per x86-64 instruction set, each with the same loop (the
/// arguments are named and typed, so that the copies can be declared).
macro_rules! dispatch {
    ($kernel:expr, $f:ident($($arg:ident: $ty:ty = $value:expr),*) -> $ret:ty) => {{
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        unsafe fn avx2($($arg: $ty),*) -> $ret {
            $f($($arg),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f")]
        unsafe fn avx512($($arg: $ty),*) -> $ret {
            $f($($arg),*)
        }
        match $kernel {
            $crate::conformal::cauchy::Kernel::Portable => $f($($value),*),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Kernel::Avx2` is only chosen after `is_x86_feature_detected!("avx2")`.
            $crate::conformal::cauchy::Kernel::Avx2 => unsafe { avx2($($value),*) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Kernel::Avx512` is only chosen after `is_x86_feature_detected!("avx512f")`.
            $crate::conformal::cauchy::Kernel::Avx512 => unsafe { avx512($($value),*) },
        }
    }};
}
pub(super) use dispatch;

/// Which loop the running CPU gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kernel {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// A holomorphic function and its derivative from boundary nodes, weights η′(s_j)·h_b, values
/// F(η_j) and derivatives F′(η_j) (see the module documentation).
#[derive(Clone, Debug)]
pub struct CauchySum {
    /// Every boundary's nodes, each boundary padded to whole blocks.
    blocks: Vec<Block>,
    /// Where each boundary's nodes are.
    groups: Vec<Group>,
    /// The quadtree of [`CauchySum::with_cells`]; `None`: every point sums every node.
    cells: Option<Cells>,
    kernel: Kernel,
}

/// One boundary's nodes in [`CauchySum`]'s blocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// Its blocks: `blocks[first..last]`.
    pub blocks: (usize, usize),
    /// Its nodes (the last block may be padded).
    pub nodes: usize,
}

/// One boundary's data for [`CauchySum::grouped`].
#[derive(Clone, Copy, Debug)]
pub struct Part<'a> {
    pub nodes: &'a [C64],
    pub weights: &'a [C64],
    pub values: &'a [C64],
    pub derivs: &'a [C64],
}

/// The three sums of a Cauchy sum at a point — Σ w c, Σ wF c, Σ wF′ c — and its closeness
/// max_j |w_j|²/|η_j − z|² (for a series, an upper bound of it): the same for a direct sum,
/// a cell's series and their total.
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

/// F, F′ and the location indicators at one point (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CauchyValue {
    pub value: C64,
    pub deriv: C64,
    /// Σ w_j/(η_j − z) / 2πi: the discrete winding number of the boundary around z.
    pub winding: C64,
    /// max_j |w_j|/|η_j − z|: above 1 within one local node spacing of a node.
    pub closeness: f64,
}

/// A point at least this many local node spacings from every node, with a winding number
/// within [`CERTIFY_WINDING`] of 1, is inside the domain.
///
/// Why this is a proof: the true winding number of the boundary (outer counter-clockwise,
/// obstacles clockwise) is 1 in the workspace and 0 anywhere else. A point one spacing h from
/// every node is at least √(1 − ¼)·h ≈ 0.87 h from the curve, where the trapezoidal error of
/// ∮ dη/(η − z) is about 2e^{−2π·0.87} ≈ 0.008 per nearby boundary; so a sum within
/// [`CERTIFY_WINDING`] of 1 cannot come from a true 0. Nearer points (or outside ones) are
/// left to exact point location.
pub const CERTIFY_SPACINGS: f64 = 1.0;
/// See [`CERTIFY_SPACINGS`].
pub const CERTIFY_WINDING: f64 = 0.05;

impl CauchyValue {
    /// Whether the indicators prove that the point is inside the domain (false: unknown —
    /// near a boundary, or outside).
    #[inline]
    pub fn certainly_inside(&self) -> bool {
        self.closeness * CERTIFY_SPACINGS <= 1.0 && (self.winding - 1.0).norm() <= CERTIFY_WINDING
    }
}

impl CauchySum {
    /// From `nodes` η_j, `weights` (trapezoidal, η′(s_j)·2π/n_b), `values` F(η_j) and
    /// `derivs` F′(η_j), all of one length; every point sums every node.
    pub fn new(nodes: &[C64], weights: &[C64], values: &[C64], derivs: &[C64]) -> Self {
        Self::grouped(&[Part {
            nodes,
            weights,
            values,
            derivs,
        }])
    }

    /// One group of nodes per boundary (see [`CauchySum::with_cells`]).
    pub fn grouped(parts: &[Part<'_>]) -> Self {
        let mut blocks = Vec::new();
        let mut groups = Vec::with_capacity(parts.len());
        for part in parts {
            let first = blocks.len();
            blocks.extend(pack(part.nodes, part.weights, part.values, part.derivs));
            groups.push(Group {
                blocks: (first, blocks.len()),
                nodes: part.nodes.len(),
            });
        }
        CauchySum {
            cells: None,
            blocks,
            groups,
            kernel: detect(),
        }
    }

    /// The same sum with the quadtree of [`super::cells`]: a point then sums the nodes near it
    /// directly and the others by one series (the same values to rounding).
    pub fn with_cells(mut self) -> Self {
        self.cells = Cells::new(&self.blocks, &self.groups);
        self
    }

    /// Number of nodes (without padding).
    pub fn len(&self) -> usize {
        self.groups.iter().map(|g| g.nodes).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The quadtree, if the sum has one.
    pub fn cells(&self) -> Option<&Cells> {
        self.cells.as_ref()
    }

    /// (F(z), F′(z)) for z in the closed domain. At a node (where 1/(η_j − z) overflows) the
    /// node's own values.
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        let s = self.sums(z);
        if !(s.den.re.is_finite() && s.den.im.is_finite()) {
            return self.at_nearest_node(z);
        }
        (s.f / s.den, s.d / s.den)
    }

    /// (F(z), F′(z)) with the location indicators of the same pass.
    #[inline]
    pub fn eval_located(&self, z: C64) -> CauchyValue {
        let s = self.sums(z);
        let winding = s.den / C64::new(0.0, std::f64::consts::TAU);
        let closeness = s.close2.sqrt();
        if !(s.den.re.is_finite() && s.den.im.is_finite()) {
            let (value, deriv) = self.at_nearest_node(z);
            return CauchyValue {
                value,
                deriv,
                winding,
                closeness: f64::INFINITY,
            };
        }
        CauchyValue {
            value: s.f / s.den,
            deriv: s.d / s.den,
            winding,
            closeness,
        }
    }

    /// The three sums at z by the tree (if any) and by summing every node directly.
    #[cfg(test)]
    pub(super) fn sums_both(&self, z: C64) -> (Sums, Sums) {
        let mut acc = Accumulators::default();
        accumulate(&mut acc, &self.blocks, z);
        (sums_at(self, z), acc.total())
    }

    /// Per boundary, the data the sum was built from: nodes η_j, weights w_j, values F_j and
    /// derivatives F′_j (the last two recovered from the stored products w_j F_j, w_j F′_j, so
    /// to a rounding unit). For building related sums, e.g. of F′ and F″ ([`super::second`]).
    pub fn parts(&self) -> Vec<[Vec<C64>; 4]> {
        self.groups
            .iter()
            .map(|g| {
                let mut out: [Vec<C64>; 4] = Default::default();
                let lanes = self.blocks[g.blocks.0..g.blocks.1]
                    .iter()
                    .flat_map(|b| (0..LANES).map(move |l| (b, l)))
                    .take(g.nodes);
                for (b, l) in lanes {
                    let w = C64::new(b.wr[l], b.wi[l]);
                    out[0].push(C64::new(b.x[l], b.y[l]));
                    out[1].push(w);
                    out[2].push(C64::new(b.fr[l], b.fi[l]) / w);
                    out[3].push(C64::new(b.dr[l], b.di[l]) / w);
                }
                out
            })
            .collect()
    }

    /// The nodes η_j, in order.
    pub fn nodes(&self) -> impl Iterator<Item = C64> + '_ {
        self.groups.iter().flat_map(|g| {
            self.blocks[g.blocks.0..g.blocks.1]
                .iter()
                .flat_map(|b| (0..LANES).map(move |l| C64::new(b.x[l], b.y[l])))
                .take(g.nodes)
        })
    }

    #[inline]
    fn sums(&self, z: C64) -> Sums {
        dispatch!(self.kernel, sums_at(sum: &CauchySum = self, z: C64 = z) -> Sums)
    }

    #[cold]
    fn at_nearest_node(&self, z: C64) -> (C64, C64) {
        if !(z.re.is_finite() && z.im.is_finite()) {
            let nan = C64::new(f64::NAN, f64::NAN);
            return (nan, nan);
        }
        let mut best = (f64::INFINITY, 0, 0);
        for (bi, b) in self.blocks.iter().enumerate() {
            for l in (0..LANES).filter(|&l| b.ww[l] > 0.0) {
                let d = (b.x[l] - z.re).hypot(b.y[l] - z.im);
                if d < best.0 {
                    best = (d, bi, l);
                }
            }
        }
        let (b, l) = (&self.blocks[best.1], best.2);
        let w = C64::new(b.wr[l], b.wi[l]);
        (
            C64::new(b.fr[l], b.fi[l]) / w,
            C64::new(b.dr[l], b.di[l]) / w,
        )
    }
}

/// The widest instruction set of the running CPU that the loops are compiled for.
pub(super) fn detect() -> Kernel {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Kernel::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Kernel::Avx2;
        }
    }
    Kernel::Portable
}

/// The sums at z: in z's cell, the near blocks directly and the rest by the cell's series;
/// every block directly where there is no cell (no tree, outside its root square, or beyond a
/// series' reach).
#[inline(always)]
fn sums_at(sum: &CauchySum, z: C64) -> Sums {
    let mut acc = Accumulators::default();
    if let Some(cells) = &sum.cells
        && let Some(leaf) = cells.leaf(z)
    {
        let far = match &leaf.local {
            Some(local) => local.sums(z),
            None => Some(Sums::default()),
        };
        if let Some(far) = far {
            for (first, last) in cells.near(leaf) {
                accumulate(&mut acc, &sum.blocks[first..last], z);
            }
            let mut total = acc.total();
            total.add(&far);
            return total;
        }
    }
    accumulate(&mut acc, &sum.blocks, z);
    acc.total()
}

/// Per-lane partial sums of the direct loop.
#[derive(Default)]
struct Accumulators {
    sums: [[f64; LANES]; 6],
    close2: [f64; LANES],
}

impl Accumulators {
    /// The lanes added in a fixed order.
    #[inline(always)]
    fn total(&self) -> Sums {
        let total = |a: &[f64; LANES]| a.iter().fold(0.0, |s, v| s + v);
        let a = &self.sums;
        Sums {
            den: C64::new(total(&a[0]), total(&a[1])),
            f: C64::new(total(&a[2]), total(&a[3])),
            d: C64::new(total(&a[4]), total(&a[5])),
            close2: self.close2.iter().fold(0.0, |m, &v| m.max(v)),
        }
    }
}

/// The loop; `inline(always)` so that each caller compiles it for its own instruction set.
#[inline(always)]
fn accumulate(acc: &mut Accumulators, blocks: &[Block], z: C64) {
    let (sums, close2) = (&mut acc.sums, &mut acc.close2);
    for b in blocks {
        for l in 0..LANES {
            let ex = b.x[l] - z.re;
            let ey = b.y[l] - z.im;
            let inv = 1.0 / (ex * ex + ey * ey);
            // c = 1/(η − z) = conj(η − z)/|η − z|²
            let cr = ex * inv;
            let ci = -(ey * inv);
            sums[0][l] += b.wr[l] * cr - b.wi[l] * ci;
            sums[1][l] += b.wr[l] * ci + b.wi[l] * cr;
            sums[2][l] += b.fr[l] * cr - b.fi[l] * ci;
            sums[3][l] += b.fr[l] * ci + b.fi[l] * cr;
            sums[4][l] += b.dr[l] * cr - b.di[l] * ci;
            sums[5][l] += b.dr[l] * ci + b.di[l] * cr;
            close2[l] = close2[l].max(b.ww[l] * inv);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kernel this CPU can run gives the portable loop's bits.
    #[test]
    fn kernels_are_bit_identical() {
        let n = 203;
        let node = |j: usize| C64::from_polar(1.0 + 0.1 * (j as f64).sin(), 0.031 * j as f64);
        let nodes: Vec<C64> = (0..n).map(node).collect();
        let weights: Vec<C64> = (0..n).map(|j| node(j + 7) * 0.03).collect();
        let values: Vec<C64> = (0..n).map(|j| node(3 * j) * 0.5).collect();
        let derivs: Vec<C64> = (0..n).map(|j| node(5 * j + 1)).collect();
        let plain = CauchySum::new(&nodes, &weights, &values, &derivs);
        let (inner, outer) = nodes.split_at(40);
        let part = |r: std::ops::Range<usize>, nodes| Part {
            nodes,
            weights: &weights[r.clone()],
            values: &values[r.clone()],
            derivs: &derivs[r],
        };
        let tree = CauchySum::grouped(&[part(40..n, outer), part(0..40, inner)]).with_cells();
        assert!(tree.cells().is_some_and(|c| c.leaf_count() > 1));
        for sum in [plain, tree] {
            kernels_agree(sum);
        }
    }

    fn kernels_agree(mut sum: CauchySum) {
        let mut kernels = vec![Kernel::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                kernels.push(Kernel::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                kernels.push(Kernel::Avx512);
            }
        }
        let grid =
            (0..49).map(|k| C64::new(-0.9 + 0.3 * (k % 7) as f64, -0.9 + 0.3 * (k / 7) as f64));
        for z in [C64::new(0.99, 0.01)].into_iter().chain(grid) {
            let answers: Vec<CauchyValue> = kernels
                .iter()
                .map(|&kernel| {
                    sum.kernel = kernel;
                    sum.eval_located(z)
                })
                .collect();
            for (kernel, answer) in kernels.iter().zip(&answers) {
                let bits = |v: C64| (v.re.to_bits(), v.im.to_bits());
                assert_eq!(bits(answer.value), bits(answers[0].value), "{kernel:?}");
                assert_eq!(bits(answer.deriv), bits(answers[0].deriv), "{kernel:?}");
                assert_eq!(answer.closeness.to_bits(), answers[0].closeness.to_bits());
            }
        }
    }
}
