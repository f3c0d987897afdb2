//! [`Cells`]: a quadtree over the nodes of a Cauchy sum, so that a point pays for the few
//! nodes near it and one series for all the others.
//!
//! The nodes of every boundary are cut into panels of [`PANEL_BLOCKS`] blocks (16 consecutive
//! nodes along the boundary). A cell with centre c and half-diagonal ρ calls a panel *near* when
//! one of its nodes is closer to c than [`SEPARATION`]·ρ; a cell whose near panels hold more
//! than [`NEAR_LIMIT`] nodes is split into four, down to [`MAX_DEPTH`]. In a leaf, the near
//! panels are summed directly (as the plain sum does, so the barycentric quotient keeps its
//! accuracy up to the boundary) and every other node through one [`Local`] series about c,
//! whose ratio |z − c|/r is at most 1/[`SEPARATION`] in the cell.
//!
//! A panel that is far from a cell is far from its children too: it is at least 3ρ from the
//! parent's centre, so at least 3ρ − ρ/2 = 5ρ′ from a child's (ρ′ = ρ/2). Only the parent's
//! near panels are classified again. The tree is built level by level (a level's cells in
//! parallel): a cell's series is its parent's moved to the cell's centre, plus the panels that
//! were near the parent but are far from the cell — so no cell sums every far node. With the
//! series comes a bound of the far nodes' closeness over the whole cell (exact per node), so
//! that the inside certificate of [`super::cauchy::CauchyValue`] still holds.

use std::sync::Arc;

use rayon::prelude::*;

use super::cauchy::{Block, Group, LANES};
use super::local::{Expansion, Local};
use crate::C64;

/// Blocks of eight nodes per panel. Why 2 (16 nodes) with [`NEAR_LIMIT`] 64: measured on the
/// twelve-ellipses and office scenes against 32-node panels (about 10 % faster evaluation and
/// 20 % faster build) and against limits of 32 (5× the build for 15 % faster evaluation) and
/// 128 (25 % slower evaluation).
pub const PANEL_BLOCKS: usize = 2;

/// A panel is far from a cell when all its nodes are at least this many half-diagonals from
/// the cell's centre (the series ratio is then at most its inverse).
pub const SEPARATION: f64 = 3.0;

/// A cell whose near panels hold more nodes than this is split.
pub const NEAR_LIMIT: usize = 64;

/// Deepest level of the tree (the root is level 0).
pub const MAX_DEPTH: usize = 24;

/// The root square's side over the larger side of the nodes' bounding box.
const ROOT_MARGIN: f64 = 1.01;

/// A tree entry with this bit set is a leaf index; otherwise the index of the first of four
/// children (south-west, south-east, north-west, north-east).
const LEAF: u32 = 1 << 31;

/// The quadtree of a Cauchy sum's nodes.
#[derive(Clone, Debug)]
pub struct Cells {
    center: C64,
    /// Half the side of the root square.
    half: f64,
    tree: Vec<u32>,
    leaves: Vec<Leaf>,
    /// The near block ranges of every leaf, back to back.
    near: Vec<(u32, u32)>,
}

/// One leaf: which blocks are summed directly, and the series of the rest.
#[derive(Clone, Debug)]
pub struct Leaf {
    /// `near[first..last]` of [`Cells`].
    near: (u32, u32),
    /// `None` when every node is near.
    pub local: Option<Local>,
}

/// A run of consecutive blocks of one boundary.
#[derive(Clone, Copy, Debug)]
struct Panel {
    blocks: (usize, usize),
    nodes: usize,
}

/// A cell to classify, with its parent's near panels and series.
struct Item {
    index: usize,
    center: C64,
    half: f64,
    depth: usize,
    candidates: Vec<usize>,
    parent: Option<Arc<Expansion>>,
}

/// What became of a cell.
enum Done {
    Split {
        near: Vec<usize>,
        expansion: Option<Arc<Expansion>>,
    },
    Leaf {
        near: Vec<usize>,
        local: Option<Local>,
    },
}

impl Item {
    fn process(&self, blocks: &[Block], panels: &[Panel]) -> Done {
        let reach = self.half * std::f64::consts::SQRT_2;
        let limit2 = (SEPARATION * reach).powi(2);
        let (mut near, mut far) = (Vec::new(), Vec::new());
        let mut nearest_far2 = f64::INFINITY;
        for &p in &self.candidates {
            let d2 = nearest2(blocks, panels[p].blocks, self.center);
            if d2 < limit2 {
                near.push(p);
            } else {
                far.push(p);
                nearest_far2 = nearest_far2.min(d2);
            }
        }
        // Every far node is at least `radius` from the centre: the parent's far nodes at its
        // radius less the move, the new ones at their nearest.
        let moved = self
            .parent
            .as_ref()
            .map(|e| e.radius() - (self.center - e.center()).norm());
        let radius = moved.unwrap_or(f64::INFINITY).min(nearest_far2.sqrt());
        let mut expansion = match &self.parent {
            Some(parent) => Some(parent.moved(self.center, radius)),
            None if !far.is_empty() => Some(Expansion::new(self.center, radius)),
            None => None,
        };
        if let Some(e) = expansion.as_mut().filter(|_| !far.is_empty()) {
            e.add(
                far.iter()
                    .flat_map(|&p| &blocks[panels[p].blocks.0..panels[p].blocks.1]),
            );
        }
        let near_nodes: usize = near.iter().map(|&p| panels[p].nodes).sum();
        if near_nodes > NEAR_LIMIT && self.depth < MAX_DEPTH {
            Done::Split {
                near,
                expansion: expansion.map(Arc::new),
            }
        } else {
            // The far nodes' closeness, bounded over the whole cell: each far node is more than
            // 3 half-diagonals from the centre, so more than 2 from any point of the cell.
            let mut is_near = vec![false; panels.len()];
            for &p in &near {
                is_near[p] = true;
            }
            let close2 = panels
                .iter()
                .zip(is_near)
                .filter(|(_, near)| !near)
                .flat_map(|(p, _)| &blocks[p.blocks.0..p.blocks.1])
                .map(|b| far_closeness2(b, self.center, reach))
                .fold(0.0, f64::max);
            Done::Leaf {
                near,
                local: expansion.and_then(|e| e.finish(reach, close2)),
            }
        }
    }
}

impl Cells {
    /// The tree over `blocks`, whose boundaries occupy `groups`. `None` when there are no
    /// nodes.
    pub fn new(blocks: &[Block], groups: &[Group]) -> Option<Cells> {
        let mut panels = Vec::new();
        for &Group {
            blocks: (first, last),
            nodes: len,
        } in groups
        {
            let mut start = first;
            while start < last {
                let end = (start + PANEL_BLOCKS).min(last);
                let nodes = ((end - first) * LANES).min(len) - (start - first) * LANES;
                panels.push(Panel {
                    blocks: (start, end),
                    nodes,
                });
                start = end;
            }
        }
        let (mut lo, mut hi) = (
            C64::new(f64::INFINITY, f64::INFINITY),
            C64::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for b in blocks {
            for l in (0..LANES).filter(|&l| b.ww[l] > 0.0) {
                lo = C64::new(lo.re.min(b.x[l]), lo.im.min(b.y[l]));
                hi = C64::new(hi.re.max(b.x[l]), hi.im.max(b.y[l]));
            }
        }
        if !(lo.re <= hi.re && lo.im <= hi.im) {
            return None;
        }
        let center = (lo + hi) * 0.5;
        // A little larger than the nodes' box: the curve between two nodes may bulge past it.
        let half = 0.5 * (hi.re - lo.re).max(hi.im - lo.im) * ROOT_MARGIN + f64::MIN_POSITIVE;

        // Level by level (the cells of a level in parallel): classify the parent's near
        // panels, move the parent's series here and add the panels that became far; split the
        // cell or make it a leaf. A cell at tree index i is a leaf or has its four children at
        // tree[i]..tree[i] + 4.
        let mut tree = vec![0u32];
        let mut leaves = Vec::new();
        let mut near_ranges = Vec::new();
        let mut level = vec![Item {
            index: 0,
            center,
            half,
            depth: 0,
            candidates: (0..panels.len()).collect(),
            parent: None,
        }];
        while !level.is_empty() {
            let done: Vec<Done> = level
                .par_iter()
                .map(|item| item.process(blocks, &panels))
                .collect();
            let mut next = Vec::new();
            for (item, done) in level.iter().zip(done) {
                match done {
                    Done::Split { near, expansion } => {
                        let first = tree.len();
                        tree[item.index] = u32::try_from(first).expect("tree fits u32");
                        tree.extend([0; 4]);
                        let q = 0.5 * item.half;
                        let offsets = [(-q, -q), (q, -q), (-q, q), (q, q)];
                        for (k, (dx, dy)) in offsets.into_iter().enumerate() {
                            next.push(Item {
                                index: first + k,
                                center: item.center + C64::new(dx, dy),
                                half: q,
                                depth: item.depth + 1,
                                candidates: near.clone(),
                                parent: expansion.clone(),
                            });
                        }
                    }
                    Done::Leaf { near, local } => {
                        tree[item.index] =
                            LEAF | u32::try_from(leaves.len()).expect("leaves fit u32");
                        let first = near_ranges.len();
                        for &p in &near {
                            let (a, b) = panels[p].blocks;
                            let (a, b) = (a as u32, b as u32);
                            let extends = near_ranges.len() > first;
                            match near_ranges.last_mut() {
                                Some((_, end)) if extends && *end == a => *end = b,
                                _ => near_ranges.push((a, b)),
                            }
                        }
                        leaves.push(Leaf {
                            near: (first as u32, near_ranges.len() as u32),
                            local,
                        });
                    }
                }
            }
            level = next;
        }
        Some(Cells {
            center,
            half,
            tree,
            leaves,
            near: near_ranges,
        })
    }

    /// The leaf holding z, or `None` outside the root square (or for a non-finite z).
    #[inline(always)]
    pub fn leaf(&self, z: C64) -> Option<&Leaf> {
        let (mut x, mut y, mut h) = (self.center.re, self.center.im, self.half);
        if !((z.re - x).abs() <= h && (z.im - y).abs() <= h) {
            return None;
        }
        let mut index = 0;
        loop {
            let entry = self.tree[index];
            if entry & LEAF != 0 {
                return Some(&self.leaves[(entry & !LEAF) as usize]);
            }
            h *= 0.5;
            let east = z.re >= x;
            let north = z.im >= y;
            x += if east { h } else { -h };
            y += if north { h } else { -h };
            index = entry as usize + usize::from(east) + 2 * usize::from(north);
        }
    }

    /// The block ranges summed directly in `leaf`.
    #[inline(always)]
    pub fn near(&self, leaf: &Leaf) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.near[leaf.near.0 as usize..leaf.near.1 as usize]
            .iter()
            .map(|&(a, b)| (a as usize, b as usize))
    }

    /// Number of leaves.
    pub fn leaf_count(&self) -> usize {
        self.leaves.len()
    }

    /// The most nodes (with padding) any leaf sums directly.
    pub fn max_near_nodes(&self) -> usize {
        self.leaves
            .iter()
            .map(|leaf| self.near(leaf).map(|(a, b)| (b - a) * LANES).sum::<usize>())
            .max()
            .unwrap_or(0)
    }

    /// Memory held by the tree, its leaves and their series, in bytes.
    pub fn bytes(&self) -> usize {
        let series: usize = self
            .leaves
            .iter()
            .filter_map(|leaf| leaf.local.as_ref())
            .map(Local::bytes)
            .sum();
        std::mem::size_of_val(self.tree.as_slice())
            + std::mem::size_of_val(self.leaves.as_slice())
            + std::mem::size_of_val(self.near.as_slice())
            + series
    }
}

/// max |w_j|²/(|η_j − c| − reach)² over a block's real nodes, each farther than `reach`
/// from c: the closeness of the block at any point within `reach` of c is at most this.
fn far_closeness2(b: &Block, c: C64, reach: f64) -> f64 {
    let mut worst = 0.0f64;
    for l in 0..LANES {
        let (dx, dy) = (b.x[l] - c.re, b.y[l] - c.im);
        let d = (dx * dx + dy * dy).sqrt() - reach;
        // Padding nodes (weight zero) add zero.
        worst = worst.max(b.ww[l] / (d * d));
    }
    worst
}

/// Squared distance from c to the nearest real node of a block range.
fn nearest2(blocks: &[Block], (first, last): (usize, usize), c: C64) -> f64 {
    let mut best = f64::INFINITY;
    for b in &blocks[first..last] {
        for l in 0..LANES {
            if b.ww[l] > 0.0 {
                let (dx, dy) = (b.x[l] - c.re, b.y[l] - c.im);
                best = best.min(dx * dx + dy * dy);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::conformal::cauchy::{CauchySum, Part};

    /// Nodes, trapezoidal weights, values and derivatives of F(z) = z² + 1/(z − p) on
    /// γ(t) = c + a cos t + i b sin t, n nodes (`sign` −1: clockwise).
    fn ellipse(c: C64, a: f64, b: f64, n: usize, sign: f64, p: C64) -> [Vec<C64>; 4] {
        let h = std::f64::consts::TAU / n as f64;
        let mut out: [Vec<C64>; 4] = Default::default();
        for j in 0..n {
            let t = sign * h * j as f64;
            let z = c + C64::new(a * t.cos(), b * t.sin());
            out[0].push(z);
            out[1].push(C64::new(-a * t.sin(), b * t.cos()) * sign * h);
            out[2].push(z * z + 1.0 / (z - p));
            out[3].push(2.0 * z - 1.0 / ((z - p) * (z - p)));
        }
        out
    }

    #[test]
    fn the_tree_gives_the_direct_sum_everywhere_and_up_to_the_nodes() {
        let p = C64::new(0.5, 0.2);
        check_against_direct(&[
            ellipse(C64::new(0.0, 0.0), 1.6, 1.3, 512, 1.0, p),
            ellipse(p, 0.15, 0.15, 64, -1.0, p),
            ellipse(C64::new(-0.6, -0.3), 0.3, 0.1, 128, -1.0, p),
        ]);
    }

    /// A long thin workspace, a tiny densely sampled obstacle next to its boundary, and a
    /// coarse one: cells of very different sizes side by side.
    #[test]
    fn the_tree_gives_the_direct_sum_in_unequal_geometry() {
        let p = C64::new(1.0, 0.0);
        check_against_direct(&[
            ellipse(C64::new(0.0, 0.0), 20.0, 0.2, 1024, 1.0, p),
            ellipse(C64::new(1.0, 0.17), 1e-3, 1e-3, 256, -1.0, p),
            ellipse(C64::new(-8.0, 0.0), 2.0, 0.05, 32, -1.0, p),
        ]);
    }

    fn check_against_direct(boundaries: &[[Vec<C64>; 4]]) {
        let parts: Vec<Part<'_>> = boundaries
            .iter()
            .map(|[nodes, weights, values, derivs]| Part {
                nodes,
                weights,
                values,
                derivs,
            })
            .collect();
        let sum = CauchySum::grouped(&parts).with_cells();
        let cells = sum.cells().expect("a tree");
        assert!(cells.leaf_count() > 16, "{} leaves", cells.leaf_count());
        assert!(cells.leaves.iter().filter(|l| l.local.is_some()).count() > 16);
        assert!(
            cells.max_near_nodes() <= NEAR_LIMIT,
            "{}",
            cells.max_near_nodes()
        );
        let (lo, hi) = boundaries[0][0].iter().fold(
            (C64::new(f64::MAX, f64::MAX), C64::new(f64::MIN, f64::MIN)),
            |(lo, hi), z| {
                (
                    C64::new(lo.re.min(z.re), lo.im.min(z.im)),
                    C64::new(hi.re.max(z.re), hi.im.max(z.im)),
                )
            },
        );
        let mut points: Vec<C64> = (0..2000)
            .map(|k| {
                // Halton points in the bounding box of the outer boundary.
                let halton = |mut i: usize, base: usize| {
                    let (mut f, mut r) = (1.0, 0.0);
                    while i > 0 {
                        f /= base as f64;
                        r += f * (i % base) as f64;
                        i /= base;
                    }
                    r
                };
                lo + C64::new(
                    (hi - lo).re * halton(k + 1, 2),
                    (hi - lo).im * halton(k + 1, 3),
                )
            })
            .collect();
        // Just off every boundary, between two nodes and beside one.
        for [nodes, weights, ..] in boundaries {
            for j in (0..nodes.len()).step_by(7) {
                let normal = weights[j] * C64::new(0.0, 1.0) / weights[j].norm();
                let mid = 0.5 * (nodes[j] + nodes[(j + 1) % nodes.len()]);
                for d in [1e-2, 1e-4, 1e-6, 1e-9, 1e-12] {
                    points.extend([mid + normal * d, nodes[j] + normal * d]);
                }
            }
        }
        let mut worst = 0.0f64;
        for z in points {
            let (tree, direct) = sum.sums_both(z);
            // Rounding scale of each sum: Σ|a_j|/|η_j − z| (the sums themselves vanish outside).
            let mut scale = [0.0f64; 3];
            for [nodes, weights, values, derivs] in boundaries {
                for j in 0..nodes.len() {
                    let c = 1.0 / (nodes[j] - z).norm();
                    let w = weights[j].norm();
                    scale[0] += w * c;
                    scale[1] += w * values[j].norm() * c;
                    scale[2] += w * derivs[j].norm() * c;
                }
            }
            let pairs = [
                (tree.den, direct.den),
                (tree.f, direct.f),
                (tree.d, direct.d),
            ];
            for ((t, d), scale) in pairs.into_iter().zip(scale) {
                let err = (t - d).norm() / scale;
                assert!(
                    err <= 1e-14,
                    "at {z}: tree {t}, direct {d}, relative {err:.1e}"
                );
                worst = worst.max(err);
            }
            assert!(
                tree.close2 >= direct.close2 * (1.0 - 1e-12),
                "closeness at {z}"
            );
        }
        eprintln!(
            "tree vs direct: worst relative difference {worst:.2e}; {} leaves, ≤ {} direct nodes",
            cells.leaf_count(),
            cells.max_near_nodes()
        );
    }
}
