//! Deterministic points far from boundaries: a point deep inside each obstacle (the centre a
//! conformal map of its exterior needs) and a default centre of the workspace.
//!
//! Both maximise a clearance over a grid on the bounding box (refined to a finer grid when
//! too few grid points fall in the set, e.g. thin arms of a letter C; for obstacles also over
//! points stepped inwards from the boundary), then refine the best point by compass search
//! (step halved whenever no neighbour improves). Distances are
//! to the sampled polylines, within ~1e-6·diameter of the curves, which is plenty for
//! "far from the boundary".

use super::Region;
use super::polyline::Polyline;
use crate::C64;

/// Grid points per side tried first; doubled up to [`MAX_GRID`] if fewer than
/// [`MIN_GRID_HITS`] fall in the set.
const GRID: usize = 32;
const MAX_GRID: usize = 1024;
const MIN_GRID_HITS: usize = 16;

/// Compass search stops when its step falls below this fraction of the box size.
const COMPASS_TOL: f64 = 1e-7;

impl Region {
    /// A point strictly inside obstacle `i` (0-based), as far as possible from its boundary
    /// (maximum of the distance to the curve over a grid, refined). Deterministic. Panics if
    /// `i` is out of range.
    pub fn interior_point(&self, i: usize) -> C64 {
        let index = self.index(crate::transform::BoundaryRole::Obstacle(i));
        let poly = self.polyline_at(index);
        let score = |z: C64| (poly.winding(z) != 0).then(|| poly.distance(z));
        maximise(poly.bbox, &inward_seeds(poly), score).unwrap_or_else(|| {
            panic!("no point found inside obstacles[{i}]: thinner than its polyline segments")
        })
    }

    /// A point of the workspace as far as possible from every boundary (maximum of the
    /// smallest clearance over a grid, refined). Deterministic; the default map centre.
    pub fn default_center(&self) -> C64 {
        let outer = self.polyline_at(0);
        let obstacles: Vec<&Polyline> = (1..self.boundary_count())
            .map(|i| self.polyline_at(i))
            .collect();
        let score = |z: C64| {
            if outer.winding(z) != 1 {
                return None;
            }
            let mut clearance = outer.distance(z);
            for poly in &obstacles {
                if poly.bbox.distance(z) >= clearance {
                    continue;
                }
                if poly.winding(z) != 0 {
                    return None;
                }
                clearance = clearance.min(poly.distance(z));
            }
            Some(clearance)
        };
        maximise(outer.bbox, &[], score).expect("no grid point inside the workspace")
    }
}

/// Points stepped from the boundary of an obstacle (clockwise, so its inside is on the right)
/// into it by 1, 2, 4, … longest segments, at 128 places along it.
fn inward_seeds(poly: &Polyline) -> Vec<C64> {
    let n = poly.p.len() - 1;
    let mut seeds = Vec::new();
    for j in (0..n).step_by((n / 128).max(1)) {
        let tangent = poly.p[j + 1] - poly.p[(j + n - 1) % n];
        let inward = -C64::i() * tangent / tangent.norm();
        seeds.extend((0..10).map(|k| poly.p[j] + inward * poly.max_segment * f64::from(1 << k)));
    }
    seeds
}

/// The maximiser of `score` (None outside the set) over a grid on `bbox` and the `seeds`,
/// refined by compass search; None if neither hits the set.
fn maximise(
    bbox: super::BoundingBox,
    seeds: &[C64],
    score: impl Fn(C64) -> Option<f64>,
) -> Option<C64> {
    let size = bbox.size();
    let mut grid = GRID;
    let (mut best, mut best_score, mut spacing) = loop {
        let (dx, dy) = (size.re / grid as f64, size.im / grid as f64);
        let mut hits = 0;
        let mut best: Option<(C64, f64)> = None;
        let grid_points = (0..grid * grid).map(|k| {
            let (ix, iy) = ((k % grid) as f64, (k / grid) as f64);
            bbox.min + C64::new((ix + 0.5) * dx, (iy + 0.5) * dy)
        });
        for z in grid_points.chain(seeds.iter().copied()) {
            if let Some(s) = score(z) {
                hits += 1;
                if best.is_none_or(|(_, b)| s > b) {
                    best = Some((z, s));
                }
            }
        }
        if let Some((z, s)) = best.filter(|_| hits >= MIN_GRID_HITS || grid >= MAX_GRID) {
            break (z, s, dx.max(dy));
        }
        if grid >= MAX_GRID {
            return None;
        }
        grid *= 2;
    };
    let directions: Vec<C64> = (0..8)
        .map(|k| C64::cis(k as f64 * std::f64::consts::FRAC_PI_4))
        .collect();
    let stop = COMPASS_TOL * size.norm();
    while spacing > stop {
        let improved = directions
            .iter()
            .filter_map(|&d| {
                let z = best + spacing * d;
                score(z).map(|s| (z, s))
            })
            .filter(|&(_, s)| s > best_score)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match improved {
            Some((z, s)) => (best, best_score) = (z, s),
            None => spacing *= 0.5,
        }
    }
    Some(best)
}
