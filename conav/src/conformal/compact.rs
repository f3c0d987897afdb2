//! [`CompactMap`]: T, T′ and a first guess of T⁻¹ from the final boundary data alone — the
//! representation every evaluation uses and a saved map stores.
//!
//! ```text
//! forward, z in the workspace:      T(z)   ≈ Σ w_j T_j c_j / Σ w_j c_j,   c_j = 1/(η_j − z),  w_j = η′_j·2π/m_b
//! inverse guess, w in the sphere world:
//!                                   T⁻¹(w) ≈ Σ v_j η_j e_j / Σ v_j e_j,   e_j = 1/(T_j − w),  v_j = T′_j·w_j
//! ```
//!
//! Both are Cauchy formulas of a multiply connected domain (the workspace, and the sphere
//! world with the boundary images T_j = T(η_j) as nodes: dT(η(s))/ds = T′(η)η′). The inverse
//! guess inherits the node distribution of T(η): where a conformal map crushes a boundary
//! (the cavity of a letter C) its nodes crowd on the circle, and elsewhere they thin out, so it
//! is only a starting point for Newton's method ([`super::inverse`]).
//!
//! Resampling. The build's node counts are set by the integral equations (node spacing below
//! the gaps, a resolved boundary correspondence), and some boundaries end up over-resolved for
//! the Cauchy sum. Every boundary function here — η, η′, T∘η, T′∘η — is a smooth periodic
//! function of s, so keeping every s-th node (s a power of two, the kept nodes a subgrid of the
//! build's) loses nothing while the Fourier coefficients in the dropped band [m/2, n/2) are
//! below a relative tail, or no larger than the build's own top-quarter level (its noise
//! floor). [`super::ConformalMap`] checks the result against the composition and falls back to
//! every node if it disagrees.
//!
//! Both sums carry the quadtree of [`super::cells`]: a point sums the few dozen nodes near
//! it and every other node through one series, the same values to rounding.

use super::cauchy::{CauchySum, CauchyValue, Part};
use super::cells::Cells;
use super::second::second_derivative_sum;
use super::spectral::Spectral;
use crate::C64;
use crate::transform::BoundaryRole;
use std::sync::OnceLock;

/// Default relative spectral tail allowed in the dropped band.
///
/// Why: the boundary data carry rounding noise of ~1e-16 relative; 1e-15 drops only what is
/// indistinguishable from it.
pub const DEFAULT_COMPACT_TAIL: f64 = 1e-15;

/// Fewest nodes resampling keeps on a boundary.
pub const MIN_COMPACT_NODES: usize = 16;

/// The dropped band may be this many times the build's top-quarter level (its noise floor).
const NOISE_FACTOR: f64 = 4.0;

/// How many of the build's nodes the compact representation keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resampling {
    /// Every node of the build.
    Off,
    /// Every s-th node (s a power of two) while the dropped band of every boundary function is
    /// below this relative tail or at the build's noise floor.
    Tail(f64),
}

impl Default for Resampling {
    fn default() -> Self {
        Resampling::Tail(DEFAULT_COMPACT_TAIL)
    }
}

/// What resampling did to one boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryCompaction {
    pub role: BoundaryRole,
    /// Nodes of the build.
    pub built: usize,
    /// Nodes kept by the compact representation.
    pub kept: usize,
    /// The largest relative Fourier coefficient in the dropped band over η, η′, T∘η, T′∘η
    /// (0 when nothing was dropped).
    pub dropped_tail: f64,
}

/// The final boundary data of a map at the build's resolution, per boundary (outer first).
#[derive(Clone, Copy, Debug)]
pub struct BoundaryData<'a> {
    /// η_j = η(2πj/n).
    pub nodes: &'a [Vec<C64>],
    /// η′(2πj/n).
    pub tangents: &'a [Vec<C64>],
    /// T(η_j).
    pub images: &'a [Vec<C64>],
    /// T′(η_j).
    pub derivs: &'a [Vec<C64>],
}

impl BoundaryData<'_> {
    fn check(&self) {
        let b = self.nodes.len();
        assert!(
            self.tangents.len() == b && self.images.len() == b && self.derivs.len() == b,
            "boundary counts: nodes {b}, tangents {}, images {}, derivs {}",
            self.tangents.len(),
            self.images.len(),
            self.derivs.len()
        );
        for (i, z) in self.nodes.iter().enumerate() {
            let n = z.len();
            assert!(
                self.tangents[i].len() == n
                    && self.images[i].len() == n
                    && self.derivs[i].len() == n,
                "boundary {i}: nodes {n}, tangents {}, images {}, derivs {}",
                self.tangents[i].len(),
                self.images[i].len(),
                self.derivs[i].len()
            );
        }
    }
}

/// T, T′ and the inverse guess as Cauchy sums over (a subgrid of) the final boundary nodes.
#[derive(Clone, Debug)]
pub struct CompactMap {
    strides: Vec<usize>,
    forward: CauchySum,
    inverse: CauchySum,
    /// The (T′, T″) sum of [`super::second`], built on first use.
    second: OnceLock<CauchySum>,
}

impl CompactMap {
    /// Keeps every `strides[b]`-th node of boundary b (1: all; each stride must divide the
    /// boundary's node count), with the quadtrees of [`super::cells`] over the workspace and
    /// the sphere world (built in a few tens of milliseconds; evaluation then costs the nodes
    /// near the point and one series).
    pub fn new(data: BoundaryData<'_>, strides: &[usize]) -> Self {
        let plain = Self::without_cells(data, strides);
        // The two trees side by side (each is built level by level, and small levels leave
        // cores idle).
        let (forward, inverse) =
            rayon::join(|| plain.forward.with_cells(), || plain.inverse.with_cells());
        CompactMap {
            strides: plain.strides,
            forward,
            inverse,
            second: OnceLock::new(),
        }
    }

    /// [`CompactMap::new`] without the quadtrees: every evaluation sums every kept node (for
    /// an evaluator that is about to be replaced, as the build's own before resampling).
    pub fn without_cells(data: BoundaryData<'_>, strides: &[usize]) -> Self {
        data.check();
        assert_eq!(
            strides.len(),
            data.nodes.len(),
            "one stride per boundary, outer first"
        );
        // Per boundary: nodes z, weights wz, images t, derivatives dt; and for the inverse
        // sum the weights wt = T′·wz and values 1/T′.
        let mut columns: Vec<[Vec<C64>; 6]> = Vec::with_capacity(strides.len());
        for (b, &s) in strides.iter().enumerate() {
            let n = data.nodes[b].len();
            assert!(
                s >= 1 && n.is_multiple_of(s),
                "stride {s} does not divide the {n} nodes of boundary {b}"
            );
            let h = std::f64::consts::TAU * s as f64 / n as f64;
            let mut c: [Vec<C64>; 6] = Default::default();
            for j in (0..n).step_by(s) {
                let wz = data.tangents[b][j] * h;
                let dt = data.derivs[b][j];
                c[0].push(data.nodes[b][j]);
                c[1].push(wz);
                c[2].push(data.images[b][j]);
                c[3].push(dt);
                c[4].push(dt * wz);
                c[5].push(dt.inv());
            }
            columns.push(c);
        }
        let forward: Vec<Part<'_>> = columns
            .iter()
            .map(|c| Part {
                nodes: &c[0],
                weights: &c[1],
                values: &c[2],
                derivs: &c[3],
            })
            .collect();
        let inverse: Vec<Part<'_>> = columns
            .iter()
            .map(|c| Part {
                nodes: &c[2],
                weights: &c[4],
                values: &c[0],
                derivs: &c[5],
            })
            .collect();
        CompactMap {
            strides: strides.to_vec(),
            forward: CauchySum::grouped(&forward),
            inverse: CauchySum::grouped(&inverse),
            second: OnceLock::new(),
        }
    }

    /// Chooses the strides by the spectral rule of the module documentation and builds.
    pub fn resampled(
        data: BoundaryData<'_>,
        resampling: Resampling,
    ) -> (Self, Vec<BoundaryCompaction>) {
        data.check();
        let plan = compaction(data, resampling);
        let strides: Vec<usize> = plan.iter().map(|c| c.built / c.kept).collect();
        (CompactMap::new(data, &strides), plan)
    }

    /// (T(z), T′(z)) for z in the closed workspace (not checked).
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        self.forward.eval(z)
    }

    /// T, T′ and the location indicators of [`CauchySum::eval_located`].
    #[inline]
    pub fn eval_located(&self, z: C64) -> CauchyValue {
        self.forward.eval_located(z)
    }

    /// (T(z), T′(z), T″(z)) for z in the closed workspace (not checked): the forward sum and
    /// the sum of [`super::second`] (built on the first call; [`CompactMap::prepare_second`]
    /// builds it ahead).
    #[inline]
    pub fn eval2(&self, z: C64) -> (C64, C64, C64) {
        let (w, dw) = self.forward.eval(z);
        (w, dw, self.second().eval(z).1)
    }

    /// T, T′ with the location indicators of [`CauchySum::eval_located`], and T″.
    #[inline]
    pub fn eval2_located(&self, z: C64) -> (CauchyValue, C64) {
        (self.forward.eval_located(z), self.second().eval(z).1)
    }

    /// Builds the T″ sum now (a few tens of milliseconds) rather than on the first
    /// [`CompactMap::eval2`] — for a control loop that must not stall.
    pub fn prepare_second(&self) {
        self.second();
    }

    #[inline]
    fn second(&self) -> &CauchySum {
        self.second
            .get_or_init(|| second_derivative_sum(&self.forward))
    }

    /// The first guess (T⁻¹(w), (T⁻¹)′(w)) for w in the closed sphere world.
    #[inline]
    pub fn guess_inverse(&self, w: C64) -> (C64, C64) {
        self.inverse.eval(w)
    }

    /// The quadtrees of the forward sum (over the workspace) and of the inverse guess (over
    /// the sphere world); `None` for an evaluator built [`CompactMap::without_cells`].
    pub fn cells(&self) -> (Option<&Cells>, Option<&Cells>) {
        (self.forward.cells(), self.inverse.cells())
    }

    /// Kept every `strides()[b]`-th node of boundary b.
    pub fn strides(&self) -> &[usize] {
        &self.strides
    }

    /// Nodes in the sum (all boundaries).
    pub fn len(&self) -> usize {
        self.forward.len()
    }

    pub fn is_empty(&self) -> bool {
        self.forward.is_empty()
    }
}

/// The resampling plan: per boundary, the fewest nodes the rule allows.
pub fn compaction(data: BoundaryData<'_>, resampling: Resampling) -> Vec<BoundaryCompaction> {
    data.check();
    (0..data.nodes.len())
        .map(|b| {
            let n = data.nodes[b].len();
            let role = if b == 0 {
                BoundaryRole::Outer
            } else {
                BoundaryRole::Obstacle(b - 1)
            };
            let mut plan = BoundaryCompaction {
                role,
                built: n,
                kept: n,
                dropped_tail: 0.0,
            };
            let Resampling::Tail(tol) = resampling else {
                return plan;
            };
            let sp = Spectral::new(n);
            let spectra: Vec<(Vec<f64>, f64)> = [
                &data.nodes[b],
                &data.tangents[b],
                &data.images[b],
                &data.derivs[b],
            ]
            .iter()
            .map(|f| {
                let decay = sp.coefficient_decay(f);
                let peak = decay.iter().copied().fold(0.0, f64::max);
                (decay, peak)
            })
            .collect();
            // The dropped band [m/2, n/2) relative to the peak, and the top quarter's level.
            let band = |decay: &[f64], peak: f64, from: usize| {
                if peak == 0.0 {
                    0.0
                } else {
                    decay[from..].iter().copied().fold(0.0, f64::max) / peak
                }
            };
            let mut m = n;
            while m.is_multiple_of(2) && m / 2 >= MIN_COMPACT_NODES {
                let half = m / 2;
                let worst = spectra.iter().fold(0.0f64, |acc, (decay, peak)| {
                    let floor = band(decay, *peak, 3 * decay.len() / 4);
                    let dropped = band(decay, *peak, half / 2);
                    // Ratio to what is allowed: ≤ 1 accepts.
                    acc.max(dropped / tol.max(NOISE_FACTOR * floor))
                });
                if worst > 1.0 {
                    break;
                }
                m = half;
                plan.dropped_tail = spectra
                    .iter()
                    .map(|(decay, peak)| band(decay, *peak, m / 2))
                    .fold(0.0, f64::max);
            }
            plan.kept = m;
            plan
        })
        .collect()
}
