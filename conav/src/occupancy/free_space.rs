//! The free space of a grid map as polygons: the connected region of certified clearance
//! around named seed points, its outer boundary and its holes traced by marching squares.
//!
//! Algorithm:
//!
//! 1. Speck removal (`min_speck_cells`), then the distance transform and the conservative
//!    clearance field c at the cell centres (see [`super::distance`]).
//! 2. Every seed must be on the map, in a free cell, at least `clearance` from the blocked
//!    cells (exactly), and next to a cell centre with c > clearance.
//! 3. The 4-connected component of {c > clearance} holding the first seed; the other seeds
//!    must lie in it. If the free cells 4-connected to it reach the image border (an open
//!    map, as SLAM makes them), [`OpenBorder`] says what that means: by default what lies
//!    beyond the image is unknown, so blocked like every unknown cell (the robot keeps its
//!    clearance from the image edge too), and the first such border cell is reported.
//! 4. Marching squares on c at level `clearance`, on the image plus its blocked ring, with
//!    every centre outside the component pushed below the level so that only the component's
//!    boundary is traced: one outer loop (made counter-clockwise) and the holes (clockwise).
//! 5. Holes of area below `min_hole_area` that contain no blocked cell centre are dropped
//!    (they are artefacts of the conservative field, never obstacles); the seeds must lie in
//!    the result.
//!
//! Accuracy. Let D be the exact distance to the blocked squares; c ≤ D at the centres. A
//! vertex p = (1−t)a + tb lies on the edge from a centre a of the component to a 4-neighbour
//! b outside it, where the true interpolant (1−t)c(a) + t·c(b) ≥ clearance (values outside
//! the component are only ever lowered, which moves p towards b). For the nearest point s of
//! any blocked square, |p − s|² = (1−t)|a − s|² + t|b − s|² − t(1−t)|a − b|², so with
//! |a − b| = res, c⁺ = max(c, 0) and Jensen's inequality
//!
//! ```text
//! D(p)² ≥ (1−t)·c⁺(a)² + t·c⁺(b)² − t(1−t)·res² ≥ clearance² − res²/4     every vertex
//! D(x)² ≥ clearance² − res²/4 − 2·res²/4 = clearance² − 3·res²/4          every edge point
//! ```
//!
//! (the second by the same identity along an edge, whose ends are at most √2·res apart). So
//! vertices are at least √(clearance² − res²/4) ≥ clearance − res²/(4·clearance) from the
//! blocked squares and edge points at least √(clearance² − 3·res²/4): an O(res²) interpolation
//! error, reported as [`FreeSpace::vertex_distance`] and [`FreeSpace::edge_distance`]. The
//! region is also conservative by up to res/√2 (the clearance field's margin): along a
//! straight axis-aligned wall the contour runs at clearance + (1/√2 − 1/2)·res.

use super::distance::DistanceField;
use super::specks::{DEFAULT_MIN_SPECK_CELLS, SpeckRemoval, remove_specks};
use super::{CellIndex, OccupancyError, OccupancyGrid};
use crate::C64;
use crate::field::{Closure, ScalarGrid, contour_lines};
use crate::geometry::BoundingBox;
use crate::geometry::ring::{contains, orient, signed_area};
use std::collections::VecDeque;
use std::f64::consts::{FRAC_1_SQRT_2, SQRT_2};

/// Holes smaller than this (in world units², m² for map_server files) that contain no blocked
/// cell are dropped: 0.01 m² is 4 cells at 5 cm, while such holes are slivers of a cell or
/// two where the conservative field dips between two obstacles; they hold no obstacle.
pub const DEFAULT_MIN_HOLE_AREA: f64 = 0.01;

/// What the image border means where the free space reaches it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OpenBorder {
    /// Beyond the image is unknown, hence blocked: the free space ends at the image edge, and
    /// the robot keeps its clearance from it (most SLAM maps are open at the edge).
    #[default]
    Unknown,
    /// Refuse such a map ([`OccupancyError::OpenMap`]): the edge must be drawn as walls.
    Refuse,
}

/// Options of [`free_space`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSpaceParams {
    /// Blocked 8-connected components smaller than this (in cells), away from the image
    /// border, are noise and count as free; 0 keeps every blocked cell.
    pub min_speck_cells: usize,
    /// Holes of smaller area that contain no blocked cell centre are dropped.
    pub min_hole_area: f64,
    /// Where the free space reaches the image border.
    pub open_border: OpenBorder,
}

impl Default for FreeSpaceParams {
    fn default() -> Self {
        FreeSpaceParams {
            min_speck_cells: DEFAULT_MIN_SPECK_CELLS,
            min_hole_area: DEFAULT_MIN_HOLE_AREA,
            open_border: OpenBorder::default(),
        }
    }
}

/// The free space around the seeds: a polygon with holes, every vertex at least
/// [`vertex_distance`](Self::vertex_distance) from the blocked cells of [`Self::field`]'s grid.
#[derive(Clone, Debug)]
pub struct FreeSpace {
    /// The outer boundary, counter-clockwise, first point not repeated.
    pub outer: Vec<C64>,
    /// The holes (obstacles grown by the clearance), clockwise, in the order traced.
    pub holes: Vec<Vec<C64>>,
    /// The level traced.
    pub clearance: f64,
    /// A lower bound on the distance from every vertex to the blocked cells:
    /// √(clearance² − res²/4).
    pub vertex_distance: f64,
    /// A lower bound on the distance from every point of every edge: √(clearance² − 3res²/4)
    /// (0 if negative).
    pub edge_distance: f64,
    /// The specks removed before the transform.
    pub specks: SpeckRemoval,
    /// Holes dropped for being small and empty of blocked cells.
    pub dropped_holes: usize,
    /// Cell centres in the chosen component.
    pub component_cells: usize,
    /// The first image-border cell the free space reaches (an open map whose edge was taken
    /// as unknown, [`OpenBorder::Unknown`]); `None` for a map closed by its own cells.
    pub open_border: Option<CellIndex>,
    /// The distance transform of the grid after speck removal: the grid the bounds refer to.
    pub field: DistanceField,
}

/// The free space of `grid` at `clearance` around the named `seeds` (see the module doc).
pub fn free_space(
    grid: &OccupancyGrid,
    clearance: f64,
    seeds: &[(String, C64)],
    params: &FreeSpaceParams,
) -> Result<FreeSpace, OccupancyError> {
    if !(clearance > 0.0 && clearance.is_finite()) {
        return Err(OccupancyError::InvalidClearance { clearance });
    }
    if !(params.min_hole_area >= 0.0 && params.min_hole_area.is_finite()) {
        return Err(OccupancyError::InvalidParameter {
            name: "min_hole_area",
            value: params.min_hole_area,
            expected: "must be finite and ≥ 0",
        });
    }
    if seeds.is_empty() {
        return Err(OccupancyError::NoSeeds);
    }
    let mut cleaned = grid.clone();
    let specks = remove_specks(&mut cleaned, params.min_speck_cells);
    let field = DistanceField::from_grid(cleaned);
    let res = field.grid().resolution();
    let mut padded = Padded::new(&field);
    let certain = clearance + SQRT_2 * res;

    let mut nodes = Vec::with_capacity(seeds.len());
    for (name, p) in seeds {
        nodes.push(seed_nodes(&field, &padded, clearance, certain, name, *p)?);
    }
    let in_component = padded.component(clearance, nodes[0][0]);
    for ((name, p), candidates) in seeds.iter().zip(&nodes).skip(1) {
        if !candidates.iter().any(|&k| in_component[k]) {
            return Err(OccupancyError::NotConnected {
                name: name.clone(),
                point: *p,
                reference: seeds[0].0.clone(),
                clearance,
            });
        }
    }
    let open_border = padded.reaches_border(field.grid(), &in_component);
    if let (Some(index), OpenBorder::Refuse) = (open_border, params.open_border) {
        return Err(OccupancyError::OpenMap {
            name: seeds[0].0.clone(),
            index,
        });
    }
    let component_cells = in_component.iter().filter(|&&b| b).count();

    let (outer, mut holes) = padded.trace(&in_component, clearance);
    let before = holes.len();
    holes.retain(|hole| {
        signed_area(hole).abs() >= params.min_hole_area / (res * res)
            || holds_blocked_cell(field.grid(), hole)
    });
    let dropped_holes = before - holes.len();
    let to_world = |line: Vec<C64>| {
        line.into_iter()
            .map(|q| field.grid().from_grid(q))
            .collect()
    };
    let outer: Vec<C64> = to_world(outer);
    let holes: Vec<Vec<C64>> = holes.into_iter().map(to_world).collect();
    for (name, p) in seeds {
        if !contains(&outer, *p) || holes.iter().any(|hole| contains(hole, *p)) {
            return Err(unresolved(&field, clearance, certain, name, *p));
        }
    }
    Ok(FreeSpace {
        outer,
        holes,
        clearance,
        vertex_distance: (clearance * clearance - res * res / 4.0).max(0.0).sqrt(),
        edge_distance: (clearance * clearance - 0.75 * res * res).max(0.0).sqrt(),
        specks,
        dropped_holes,
        component_cells,
        open_border,
        field,
    })
}

/// The padded-grid nodes next to seed `p` (the corners of the marching-squares cell holding
/// it) with clearance above the level, nearest first; an error if the seed is unusable.
fn seed_nodes(
    field: &DistanceField,
    padded: &Padded,
    clearance: f64,
    certain: f64,
    name: &str,
    p: C64,
) -> Result<Vec<usize>, OccupancyError> {
    let grid = field.grid();
    let Some(index) = grid.cell_at(p) else {
        return Err(OccupancyError::SeedOutsideMap {
            name: name.to_string(),
            point: p,
            extent: grid.extent(),
        });
    };
    if grid.cell(index).is_blocked() {
        return Err(OccupancyError::SeedBlocked {
            name: name.to_string(),
            point: p,
            cell: grid.cell(index),
            index,
        });
    }
    let (distance, nearest) = field.nearest_blocked(p);
    if distance < clearance {
        return Err(OccupancyError::SeedTooClose {
            name: name.to_string(),
            point: p,
            distance,
            clearance,
            nearest,
        });
    }
    // Cell centres are at half-integer grid coordinates; p is on the map, so the corners'
    // rows and columns run from −1 (the ring) to the image size.
    let q = grid.to_grid(p) - C64::new(0.5, 0.5);
    let (c0, r0) = (q.re.floor() as isize, q.im.floor() as isize);
    let mut candidates: Vec<(f64, usize)> = [(0, 0), (0, 1), (1, 0), (1, 1)]
        .iter()
        .map(|&(dr, dc)| (r0 + dr, c0 + dc))
        .map(|(r, c)| (padded.index(r, c), C64::new(c as f64, r as f64)))
        .filter(|&(k, _)| padded.values[k] > clearance)
        .map(|(k, centre)| ((centre - q).norm_sqr(), k))
        .collect();
    if candidates.is_empty() {
        return Err(unresolved(field, clearance, certain, name, p));
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    Ok(candidates.into_iter().map(|(_, k)| k).collect())
}

fn unresolved(
    field: &DistanceField,
    clearance: f64,
    certain: f64,
    name: &str,
    p: C64,
) -> OccupancyError {
    OccupancyError::SeedUnresolved {
        name: name.to_string(),
        point: p,
        distance: field.distance_to_blocked(p),
        clearance,
        certain,
    }
}

/// The clearance field at the cell centres of the image and of the blocked ring around it:
/// node (row + 1, col + 1) of the (w+2)×(h+2) array is the centre of cell (row, col). The ring
/// is below every positive level, so flood fills stop there without bounds checks.
struct Padded {
    pw: usize,
    ph: usize,
    values: Vec<f64>,
}

impl Padded {
    fn new(field: &DistanceField) -> Self {
        let g = field.grid();
        let (pw, ph) = (g.width() + 2, g.height() + 2);
        let values = (0..pw * ph)
            .map(|k| {
                let (r, c) = ((k / pw) as isize - 1, (k % pw) as isize - 1);
                let d = f64::from(field.squared_cells(r, c)).sqrt() * g.resolution();
                d - FRAC_1_SQRT_2 * g.resolution()
            })
            .collect();
        Padded { pw, ph, values }
    }

    /// The node of cell (`row`, `col`), −1 ≤ row ≤ height, −1 ≤ col ≤ width.
    fn index(&self, row: isize, col: isize) -> usize {
        (row + 1) as usize * self.pw + (col + 1) as usize
    }

    /// The 4-connected component of {value > level} containing node `start`, as a mask.
    fn component(&self, level: f64, start: usize) -> Vec<bool> {
        let mut inside = vec![false; self.values.len()];
        let mut queue = VecDeque::from([start]);
        inside[start] = true;
        while let Some(k) = queue.pop_front() {
            for n in [k - self.pw, k + self.pw, k - 1, k + 1] {
                if !inside[n] && self.values[n] > level {
                    inside[n] = true;
                    queue.push_back(n);
                }
            }
        }
        inside
    }

    /// The first image-border cell (in breadth-first order) among the free cells
    /// 4-connected to the component, if any.
    fn reaches_border(&self, grid: &OccupancyGrid, in_component: &[bool]) -> Option<CellIndex> {
        let (pw, ph) = (self.pw, self.ph);
        let free = |k: usize| !grid.blocked((k / pw) as isize - 1, (k % pw) as isize - 1);
        let mut seen = in_component.to_vec();
        let mut queue: VecDeque<usize> = (0..seen.len()).filter(|&k| seen[k]).collect();
        while let Some(k) = queue.pop_front() {
            let (r, c) = (k / pw, k % pw);
            if r == 1 || c == 1 || r == ph - 2 || c == pw - 2 {
                return Some(CellIndex::new(r - 1, c - 1));
            }
            for n in [k - pw, k + pw, k - 1, k + 1] {
                if !seen[n] && free(n) {
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
        None
    }

    /// Marching squares of the masked field, in grid coordinates: the outer loop
    /// (counter-clockwise) and the holes (clockwise). Consumes the values.
    fn trace(&mut self, in_component: &[bool], level: f64) -> (Vec<C64>, Vec<Vec<C64>>) {
        // Outside the component every value goes strictly below the level (the contour
        // counts values ≥ level as inside). Neighbours of the component already are ≤ level,
        // so only those exactly at the level and other components change: crossings stay
        // where the true field puts them or move towards the outside node, which keeps the
        // accuracy bound.
        let below = level.next_down();
        let mut masked = std::mem::take(&mut self.values);
        for (v, &inside) in masked.iter_mut().zip(in_component) {
            if !inside {
                *v = v.min(below);
            }
        }
        // Node (i, j) is the centre of cell (row j − 1, column i − 1): grid point
        // (i − 0.5, j − 0.5).
        let sg = ScalarGrid::new(C64::new(-0.5, -0.5), 1.0, 1.0, self.pw, self.ph, masked);
        let mut loops: Vec<Vec<C64>> = contour_lines(&sg, level)
            .into_iter()
            .map(|line| {
                assert_eq!(
                    line.closure,
                    Closure::Closed,
                    "a contour of a field below the level on the ring must close"
                );
                let mut pts = line.points;
                pts.dedup();
                if pts.len() > 1 && pts[0] == pts[pts.len() - 1] {
                    pts.pop();
                }
                pts
            })
            .filter(|pts| pts.len() >= 3)
            .collect();
        assert!(!loops.is_empty(), "a non-empty component has a boundary");
        // The outer boundary encloses the (connected) component and with it every hole.
        let outer_at = (0..loops.len())
            .max_by(|&a, &b| {
                signed_area(&loops[a])
                    .abs()
                    .total_cmp(&signed_area(&loops[b]).abs())
                    .then(b.cmp(&a))
            })
            .expect("at least one loop");
        let mut outer = loops.remove(outer_at);
        orient(&mut outer, true);
        for hole in &mut loops {
            orient(hole, false);
        }
        (outer, loops)
    }
}

/// Whether a hole (in grid coordinates) contains the centre of a blocked cell.
fn holds_blocked_cell(grid: &OccupancyGrid, hole: &[C64]) -> bool {
    let BoundingBox { min: lo, max: hi } = BoundingBox::of_points(hole.iter());
    let rows = (lo.im.floor().max(0.0) as usize)..=(hi.im.ceil() as usize).min(grid.height() - 1);
    let cols = (lo.re.floor().max(0.0) as usize)..=(hi.re.ceil() as usize).min(grid.width() - 1);
    rows.into_iter().any(|r| {
        cols.clone().any(|c| {
            grid.blocked(r as isize, c as isize)
                && contains(hole, C64::new(c as f64 + 0.5, r as f64 + 0.5))
        })
    })
}
