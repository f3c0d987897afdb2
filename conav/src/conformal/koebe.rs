//! The Koebe-type iteration (paper Section V.B): a bounded domain with M holes onto the unit
//! disk minus M disks, by composing simply connected maps.
//!
//! One sweep maps, for k = 1..M, the exterior of the current image of obstacle k onto |w| > 1
//! (its interior point goes to the centre and is reset to 0), carrying every other boundary, its
//! derivative (chain rule) and every marked point through that map; then it maps the interior
//! of the current outer boundary onto the unit disk with the image of z_c going to 0. The
//! driver repeats sweeps until the change ‖T̄_n − T̄_{n−1}‖ on the boundary nodes is below the
//! tolerance, stops early on stagnation or growth, rotates once so that T′(z_c) > 0 (only then
//! is the map the unique one), fits the sphere-world circles and measures how circular the
//! boundary images are. References: Wegmann (2005); Nasser, "Fast computation of conformal
//! maps onto circular domains"; MATH-NOTES.md (pitfalls).

use std::time::Instant;

use super::compact::{BoundaryCompaction, BoundaryData, CompactMap, Resampling};
use super::grading::{Graded, Reparametrisation};
use super::nodes::{self, Grading, MAX_NODES, NodeCount};
use super::simply::SimpleMap;
use super::sweep::{Built, fit_circle, iterate, role};
use crate::C64;
use crate::geometry::Curve;
use crate::transform::{BoundaryRole, Disk};

/// Default stopping tolerance on the change per sweep (the paper's criterion).
pub const DEFAULT_TOLERANCE: f64 = 1e-13;
/// Default cap on the number of sweeps.
pub const DEFAULT_MAX_SWEEPS: usize = 60;

/// The domain to map: a counter-clockwise outer curve and clockwise obstacle curves (the
/// domain on the left of every boundary), a point inside each obstacle and the point z_c.
pub struct Domain<'a> {
    pub outer: &'a dyn Curve,
    pub obstacles: Vec<&'a dyn Curve>,
    pub obstacle_points: Vec<C64>,
    pub center: C64,
}

/// Parameters of the iteration.
#[derive(Clone, Debug)]
pub struct KoebeParams {
    /// Stop when the change per sweep is below this.
    pub tolerance: f64,
    /// Give up after this many sweeps.
    pub max_sweeps: usize,
    /// Nodes per boundary.
    pub nodes: NodeCount,
    /// Stop as stagnated when this many sweeps in a row do not halve the best change.
    pub stagnation_sweeps: usize,
    /// With `NodeCount::Auto`: how many times the node counts may be doubled after an
    /// a-posteriori resolution check fails.
    pub max_refinements: usize,
    /// With `NodeCount::Auto`: the most nodes a boundary may get ([`MAX_NODES`] by default).
    /// Charts of an atlas use less: a piece whose map would need more is cut in two, which
    /// costs less than the O(n³) solves of one more doubling.
    pub max_nodes: usize,
    /// With `NodeCount::Auto`: whether boundaries may get graded nodes (a reparametrisation
    /// t = τ(u) that crowds nodes at corners and near other boundaries) where that needs fewer
    /// nodes than equispaced ones (off by default, see [`Grading`]'s `Default`). Fixed counts
    /// always get equispaced nodes.
    pub grading: Grading,
}

impl Default for KoebeParams {
    fn default() -> Self {
        KoebeParams {
            tolerance: DEFAULT_TOLERANCE,
            max_sweeps: DEFAULT_MAX_SWEEPS,
            nodes: NodeCount::Auto,
            stagnation_sweeps: 3,
            max_refinements: 3,
            max_nodes: MAX_NODES,
            grading: Grading::default(),
        }
    }
}

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// The change fell below the tolerance.
    Converged,
    /// The change stopped decreasing above the tolerance.
    Stagnated,
    /// The change grew (or became non-finite).
    Diverged,
    /// The sweep cap was reached.
    MaxSweeps,
}

/// Diagnostics of one build.
#[derive(Clone, Debug)]
pub struct KoebeReport {
    pub termination: Termination,
    /// Sweeps done in the final build.
    pub sweeps: usize,
    /// The change after each sweep.
    pub history: Vec<f64>,
    /// Nodes per boundary, outer first.
    pub nodes: Vec<usize>,
    /// The point z_c with T(z_c) = 0.
    pub center: C64,
    /// Sphere-world circles in obstacle order.
    pub circles: Vec<Disk>,
    /// Max distance of a boundary-node image from its fitted circle, per boundary (outer first).
    pub circularity: Vec<f64>,
    /// Largest spread of the Riemann–Hilbert constant over all solves (accuracy indicator).
    pub c_spread: f64,
    /// Relative spectral tail of the final boundary correspondence, per boundary.
    pub resolution: Vec<f64>,
    /// Builds with doubled node counts after a failed resolution check.
    pub refinements: usize,
    /// Dense LU factorisations in the final build, and solves answered instead by iterative
    /// refinement with the previous sweep's factors (work counts).
    pub factorizations: usize,
    pub refined_solves: usize,
    /// Wall time of the whole build, all refinements included.
    pub build_seconds: f64,
}

impl KoebeReport {
    /// The final change.
    pub fn change(&self) -> f64 {
        self.history.last().copied().unwrap_or(f64::NAN)
    }
    /// The smallest change reached.
    pub fn best_change(&self) -> f64 {
        self.history.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Largest circularity defect over all boundaries.
    pub fn max_circularity(&self) -> f64 {
        self.circularity.iter().copied().fold(0.0, f64::max)
    }
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }
}

/// Failure of the iteration.
#[derive(Debug, thiserror::Error)]
pub enum KoebeError {
    #[error(
        "the conformal map did not converge: {termination:?} after {sweeps} sweeps, best change {best:.3e} (tolerance {tolerance:.1e}); nodes per boundary {nodes:?}. Try more nodes, or check for boundaries very close to each other",
        termination = .report.termination, sweeps = .report.sweeps, best = .report.best_change(), nodes = .report.nodes
    )]
    NoConvergence {
        report: Box<KoebeReport>,
        tolerance: f64,
    },
    #[error(
        "the integral equation for {boundary} could not be solved in sweep {sweep} (non-finite solution: typically the images of neighbouring boundary nodes collapsed onto each other, because the domain has a channel too long for its width, where a conformal map crowds like e^(−π·length/width); cut the domain into smaller pieces)"
    )]
    SolveFailed {
        boundary: BoundaryRole,
        sweep: usize,
    },
    #[error("invalid node count {nodes} for {boundary}: need an even number from 8 to {MAX_NODES}")]
    BadNodeCount {
        boundary: BoundaryRole,
        nodes: usize,
    },
    #[error("the domain has {obstacles} obstacles but {points} interior points")]
    PointCount { obstacles: usize, points: usize },
}

/// What the iteration tells an observer.
#[derive(Debug)]
pub enum Progress<'a> {
    /// After one step of a sweep: the boundary just mapped to a circle and all current images
    /// (outer first).
    Step {
        sweep: usize,
        mapped: BoundaryRole,
        boundaries: &'a [Vec<C64>],
    },
    /// After a whole sweep.
    Sweep { sweep: usize, change: f64 },
}

/// The map T built by the iteration.
///
/// Two evaluators: [`ComposedMap::eval_composed`], the composition R ∘ T̂_n ∘ … ∘ T̂_1 of all
/// simply connected maps of the iteration and the final rotation R (sweeps·(M+1) barycentric
/// sums), and [`ComposedMap::eval`], one barycentric Cauchy sum over all original boundary
/// nodes with T's final boundary values and the chain-rule boundary values of T′ — the Cauchy
/// formula of the multiply connected domain, accurate to rounding up to the boundaries
/// ([`CompactMap`]). Straight from [`ComposedMap::compute`] it sums all (M+1)·n nodes;
/// [`ComposedMap::resample`] keeps a subgrid of them and builds the quadtrees with which a
/// point pays for the nodes near it and one series for the rest. Neither checks where the
/// point is.
///
/// A map loaded from a file ([`ComposedMap::from_boundary_data`]) has only the compact
/// evaluator: [`ComposedMap::has_composition`] is false and `eval_composed` panics.
#[derive(Clone, Debug)]
pub struct ComposedMap {
    pub(super) maps: Vec<SimpleMap>,
    pub(super) compact: CompactMap,
    pub(super) rotation: C64,
    /// Original boundary nodes and their final images, per boundary (outer first).
    pub(super) boundary_nodes: Vec<Vec<C64>>,
    pub(super) boundary_tangents: Vec<Vec<C64>>,
    pub(super) boundary_images: Vec<Vec<C64>>,
    pub(super) boundary_derivs: Vec<Vec<C64>>,
    /// The graded parametrisation t = τ(u) of each boundary whose nodes are η(2πj/n) =
    /// γ(τ(2πj/n)) rather than γ(2πj/n) (outer first; `None`: equispaced in t, or unknown for
    /// a loaded map — its nodes are saved, the grading is not needed to evaluate).
    pub(super) gradings: Vec<Option<Reparametrisation>>,
    pub(super) report: KoebeReport,
}

impl ComposedMap {
    /// Runs the iteration on `domain`.
    pub fn compute(
        domain: &Domain<'_>,
        params: &KoebeParams,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Result<ComposedMap, KoebeError> {
        let start = Instant::now();
        let m = domain.obstacles.len();
        if domain.obstacle_points.len() != m {
            return Err(KoebeError::PointCount {
                obstacles: m,
                points: domain.obstacle_points.len(),
            });
        }
        let originals: Vec<&dyn Curve> = std::iter::once(domain.outer)
            .chain(domain.obstacles.iter().copied())
            .collect();
        let (mut counts, gradings, adaptive) = match &params.nodes {
            NodeCount::Auto => {
                let plan = nodes::auto_plan_with(&originals, params.grading);
                let counts = plan
                    .counts
                    .iter()
                    .map(|&n| n.min(params.max_nodes))
                    .collect();
                (counts, plan.gradings, true)
            }
            NodeCount::Fixed(n) => (vec![*n; m + 1], vec![None; m + 1], false),
            NodeCount::PerBoundary(v) => {
                assert_eq!(
                    v.len(),
                    m + 1,
                    "need one node count per boundary, outer first"
                );
                (v.clone(), vec![None; m + 1], false)
            }
        };
        // The curves whose equispaced parameters are the nodes: η = γ∘τ where graded.
        let graded: Vec<Option<Graded<'_>>> = originals
            .iter()
            .zip(&gradings)
            .map(|(&curve, tau)| tau.as_ref().map(|tau| Graded { curve, tau }))
            .collect();
        let curves: Vec<&dyn Curve> = originals
            .iter()
            .zip(&graded)
            .map(|(&curve, g)| g.as_ref().map_or(curve, |g| g as &dyn Curve))
            .collect();
        for (b, &n) in counts.iter().enumerate() {
            if n < 8 || n % 2 != 0 || n > MAX_NODES {
                return Err(KoebeError::BadNodeCount {
                    boundary: role(b),
                    nodes: n,
                });
            }
        }
        let mut refinements = 0;
        loop {
            let probe = adaptive && refinements < params.max_refinements;
            let mut map = match iterate(domain, &curves, &counts, params, probe, observer)? {
                Built::Map(map) => *map,
                Built::Refine(new_counts) => {
                    counts = new_counts;
                    refinements += 1;
                    continue;
                }
            };
            let unresolved: Vec<usize> = (0..=m)
                .filter(|&b| map.report.resolution[b] > params.tolerance)
                .collect();
            let converged = map.report.converged();
            if probe && (!unresolved.is_empty() || !converged) {
                // Refine the unresolved boundaries below the cap, or all of them if the
                // iteration failed while every correspondence looked resolved (not when one
                // is unresolved at the cap: more nodes elsewhere do not resolve it).
                let refinable = |b: &usize| counts[*b] < params.max_nodes;
                let targets: Vec<usize> = if unresolved.is_empty() {
                    (0..=m).filter(refinable).collect()
                } else {
                    unresolved.into_iter().filter(refinable).collect()
                };
                if !targets.is_empty() {
                    for b in targets {
                        counts[b] = nodes::refined_count(
                            &map.boundary_circle_coordinates(b),
                            params.tolerance,
                            params.max_nodes,
                        );
                    }
                    refinements += 1;
                    continue;
                }
            }
            map.report.refinements = refinements;
            map.gradings = gradings;
            map.report.build_seconds = start.elapsed().as_secs_f64();
            if !converged {
                return Err(KoebeError::NoConvergence {
                    report: Box::new(map.report),
                    tolerance: params.tolerance,
                });
            }
            return Ok(map);
        }
    }

    /// (T(z), T′(z)) from the boundary values of T (one Cauchy sum); z in the closed domain.
    #[inline]
    pub fn eval(&self, z: C64) -> (C64, C64) {
        self.compact.eval(z)
    }

    /// (T(z), T′(z)) by composing every map of the iteration (the reference evaluator).
    ///
    /// Panics for a map without its composition (loaded from a file, see
    /// [`ComposedMap::has_composition`]).
    pub fn eval_composed(&self, z: C64) -> (C64, C64) {
        assert!(
            self.has_composition(),
            "eval_composed: this map has no composition (it was loaded from a file); use eval"
        );
        let mut w = z;
        let mut dw = C64::new(1.0, 0.0);
        for map in &self.maps {
            let (v, d) = map.eval(w);
            w = v;
            dw *= d;
        }
        (self.rotation * w, self.rotation * dw)
    }

    pub fn report(&self) -> &KoebeReport {
        &self.report
    }

    /// Whether the composition of the iteration's maps is available (false for a loaded map).
    pub fn has_composition(&self) -> bool {
        !self.maps.is_empty()
    }

    /// The compact evaluator behind [`ComposedMap::eval`].
    pub fn compact(&self) -> &CompactMap {
        &self.compact
    }

    /// The final boundary data at the build's resolution.
    pub fn boundary_data(&self) -> BoundaryData<'_> {
        BoundaryData {
            nodes: &self.boundary_nodes,
            tangents: &self.boundary_tangents,
            images: &self.boundary_images,
            derivs: &self.boundary_derivs,
        }
    }

    /// Rebuilds the compact evaluator from a subgrid of the nodes chosen by `resampling`
    /// ([`Resampling::Off`]: every node) and says what was kept.
    pub fn resample(&mut self, resampling: Resampling) -> Vec<BoundaryCompaction> {
        let (compact, plan) = CompactMap::resampled(self.boundary_data(), resampling);
        self.compact = compact;
        plan
    }

    /// Rebuilds the compact evaluator keeping every `strides[b]`-th node of boundary b.
    pub fn set_strides(&mut self, strides: &[usize]) {
        self.compact = CompactMap::new(self.boundary_data(), strides);
    }

    /// A map from its final boundary data alone (as saved): only the compact evaluator, no
    /// composition. Panics on inconsistent lengths or strides (validate first).
    pub fn from_boundary_data(
        nodes: Vec<Vec<C64>>,
        tangents: Vec<Vec<C64>>,
        images: Vec<Vec<C64>>,
        derivs: Vec<Vec<C64>>,
        strides: &[usize],
        report: KoebeReport,
    ) -> ComposedMap {
        let data = BoundaryData {
            nodes: &nodes,
            tangents: &tangents,
            images: &images,
            derivs: &derivs,
        };
        let compact = CompactMap::new(data, strides);
        ComposedMap {
            maps: Vec::new(),
            compact,
            rotation: C64::new(1.0, 0.0),
            boundary_nodes: nodes,
            boundary_tangents: tangents,
            boundary_images: images,
            boundary_derivs: derivs,
            gradings: Vec::new(),
            report,
        }
    }

    /// The boundary parameter t of the node parameter u on boundary `b`: τ(u) where the build
    /// graded the nodes, else u (also for a loaded map, see [`ComposedMap::has_composition`]).
    pub fn boundary_parameter(&self, b: usize, u: f64) -> f64 {
        match self.gradings.get(b) {
            Some(Some(tau)) => tau.eval(u)[0],
            _ => u,
        }
    }

    /// The graded parametrisation of boundary `b`, if the build graded its nodes.
    pub fn grading(&self, b: usize) -> Option<&Reparametrisation> {
        self.gradings.get(b).and_then(Option::as_ref)
    }

    /// The simply connected maps in the order they are applied.
    pub fn maps(&self) -> &[SimpleMap] {
        &self.maps
    }

    /// Original boundary nodes, per boundary (outer first).
    pub fn boundary_nodes(&self) -> &[Vec<C64>] {
        &self.boundary_nodes
    }

    /// Final images of boundary `b`'s nodes relative to their fitted circle, (T − c)/r: unit
    /// complex numbers whose spectrum shows how well the boundary correspondence is resolved.
    fn boundary_circle_coordinates(&self, b: usize) -> Vec<C64> {
        let disk = if b == 0 {
            fit_circle(&self.boundary_images[0]).0
        } else {
            self.report.circles[b - 1]
        };
        self.boundary_images[b]
            .iter()
            .map(|w| (w - disk.center) / disk.radius)
            .collect()
    }

    /// η′ at the boundary nodes (domain on the left), per boundary (outer first).
    pub fn boundary_tangents(&self) -> &[Vec<C64>] {
        &self.boundary_tangents
    }

    /// T at the boundary nodes, per boundary (outer first).
    pub fn boundary_images(&self) -> &[Vec<C64>] {
        &self.boundary_images
    }

    /// T′ at the boundary nodes, per boundary (outer first), by the chain rule.
    pub fn boundary_derivs(&self) -> &[Vec<C64>] {
        &self.boundary_derivs
    }
}
