//! The free space of a grid map cut into cells whose conformal maps are uncrowded: at its
//! narrow places (doors, necks) and across long channels.
//!
//! The criterion, measured on the clearance field d (the exact distance transform,
//! [`DistanceField`]) of the cells the robot's centre may occupy (conservative clearance above
//! the robot radius r):
//!
//! 1. **Narrow places** — a watershed of d from its maxima: cells are added in decreasing d;
//!    a cell that touches two basins is a saddle s of d between them. With p₋ ≤ p₊ the two
//!    basins' peak values, they merge if s ≥ [`SHALLOW`]·p₋ (the smaller basin is a bump of d,
//!    noise) or if s ≥ `neck_ratio`·p₋ and s ≥ `door_ratio`·p₊ (the passage is wide against
//!    both sides); otherwise the saddle is a door and the basins stay apart. Defaults 0.5 and
//!    0.3: a door less than half as wide as the smaller side, or less than 0.3 times the larger
//!    side's inscribed diameter (a room off a corridor barely wider than its door). Of the two
//!    passages around an obstacle the wider one is met first, so a loop round a pillar stays
//!    one basin.
//! 2. **Long channels** — a basin's aspect is its geodesic diameter (two Dijkstra sweeps over
//!    its cells, chamfer weights 1 and √2) over its width 2·max d. A conformal map crowds like
//!    e^{−π·aspect} along a channel (NAVIGATION-NOTES.md §1), so a basin with aspect above
//!    `max_aspect` is cut across its length into ⌈aspect / max_aspect⌉ bands of equal
//!    geodesic distance from one end; each connected part of a band is a cell.
//!
//!
//!    2b. **Crowded pieces** — after step 3, a piece whose crowding cost (below) exceeds
//!    `cut_cost` (default [`DEFAULT_CUT_COST`]) is cut into bands of cost width `cut_cost`/2
//!    from its peak: dead-end channels have no saddle for step 1 and may be short against
//!    the basin they open into, yet crowd past double precision.
//! 3. **Merging by the crowding estimate** — steps 1 and 2 propose cuts; a cut is kept only
//!    where one chart across it would crowd. The estimate is Ahlfors' distortion bound for
//!    strip-like domains: a conformal map shrinks by about exp(−π ∫ ds / w(s)) along a path
//!    through a channel of width w(s). With w = 2c, c = d − r the width the chart's domain
//!    has at a cell (the traced boundary is at clearance r from the walls), the *crowding
//!    cost* of a piece is the largest weighted geodesic distance ∫ ds/(2c) (Dijkstra over its
//!    cells) from its peak to the cores of its parts (the cells with c at least half the peak
//!    c of the part of steps 1–2 they lie in — the descent from a ridge to a wall, where the
//!    integral diverges logarithmically though the map does not crowd, is left out), and its
//!    crowding estimate is e^{−π·cost}. Adjacent pieces are merged, widest door first, while
//!    the merged piece's cost stays at most `max_cost` (default [`DEFAULT_MAX_COST`]). Pieces
//!    too small to hold the robot (peak clearance below r + res) are merged into the
//!    neighbour behind their widest door first, whatever the cost; behind no door, they are
//!    dropped (their cells are not in the robot's free space).
//!
//! 4. **One chart when one serves** — if steps 1–3 leave several pieces, the connected free
//!    space around the largest clearance becomes one piece when one chart serves it: its
//!    crowding estimate ([`super::crowding`]: the harmonic measure of a disc about that
//!    centre, free-standing obstacles floating, read as min |T′| / |T′(z_c)| over the cores of
//!    the pieces) is at least `min_single_crowding` (default [`DEFAULT_MIN_SINGLE_CROWDING`]),
//!    and its boundary is at most `max_single_boundary` cell sides long (default
//!    [`DEFAULT_MAX_SINGLE_BOUNDARY`]; the build time of one map grows with its node count,
//!    about 1.5 nodes per cell side, faster than that of the small charts built in parallel).
//!    Both are reported ([`Decomposition::single_chart_crowding`],
//!    [`Decomposition::single_chart_boundary`]).
//!
//! Each cell's [`Piece::aspect`] and crowding cost are reported; doors between cells are the
//! adjacent cell pairs with the highest saddle ([`Door`]). A workspace with one cell is served
//! by one chart.

use super::AtlasError;
use super::crowding::{HarmonicMeasure, Obstacles};
use crate::C64;
use crate::occupancy::{CellIndex, DistanceField, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::{FRAC_1_SQRT_2, SQRT_2};

/// Options of [`decompose`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecomposeParams {
    /// Basins meeting at a saddle below this fraction of the smaller peak clearance stay apart.
    pub neck_ratio: f64,
    /// Basins meeting at a saddle below this fraction of the larger peak clearance stay apart
    /// (a door narrow against the room behind it, even off a narrow corridor).
    pub door_ratio: f64,
    /// Basins longer than this many widths are cut across.
    pub max_aspect: f64,
    /// Adjacent pieces merge while the merged piece's crowding cost ∫ ds/(2c) stays at most
    /// this (step 3 of the module doc); 0 keeps every cut of steps 1–2.
    pub max_cost: f64,
    /// Pieces whose crowding cost exceeds this are cut into bands of half this cost from their
    /// peak (step 2b of the module doc: dead-end channels, which have no saddle to cut at).
    pub cut_cost: f64,
    /// One chart for the whole connected free space when its crowding estimate (min |T′| /
    /// |T′(z_c)|, [`super::crowding`]) is at least this (step 4 of the module doc); above 1:
    /// never.
    pub min_single_crowding: f64,
    /// … and its boundary is at most this many cell sides long (step 4; ∞: any length).
    pub max_single_boundary: f64,
}

/// Default largest crowding cost of a merged piece: a crowding estimate e^{−π·1.6} ≈ 6.6e-3.
/// Why: a room behind a door a quarter of its width (the dumbbell: cost ≈ 1.9) keeps a chart
/// of its own, while pieces split across a short channel rejoin. The path integral is
/// pessimistic among pillars and furniture (it sees one path), hence step 4.
pub const DEFAULT_MAX_COST: f64 = 1.6;

/// Default [`DecomposeParams::cut_cost`]: e^{−π·5} ≈ 1.5e-7. Why: the charts that failed on
/// the real maps (boundary images collapsed to 1e-16 apart in the first sweep) had costs 8–16;
/// every chart of cost up to 4 built to 1e-13 (the hospital wing's corridor pieces).
pub const DEFAULT_CUT_COST: f64 = 5.0;

/// Default [`DecomposeParams::min_single_crowding`]: one chart when |T′| is estimated to keep
/// within three digits of its value at the centre everywhere in the cores (T′ then keeps 13
/// digits, its error being ε in absolute terms). Calibrated against the single maps built
/// (one chart centred at the largest clearance, `tests/atlas_onechart.rs`, ignored test
/// `single_chart_table`; estimate → what the map did):
///
/// ```text
/// Ω_L, 2 cm, r = 5 cm   L = 3: 2.7e-3 → builds, min |T′|/|T′(c)| 1.1e-3, arrives
///                       L = 4: 2.7e-5 → builds, 9.6e-6 (several charts: atlas_switching)
///                       L = 6: 4.2e-9 → builds, 1.3e-9, the robot does not arrive
/// dumbbell (0.9 m door)        1.6e-4 → builds (two charts by design: one per room)
/// lse-arena                    3.0e-6 → builds, 2 of 3 robots arrive
/// three rooms                  5.9e-10 → fails in sweep 2
/// hospital wing                0      → fails in sweep 2
/// office                       2.8e-2 → builds to 3e-14 in 14 sweeps, 4 of 4 arrive
/// TurtleBot3 world             6.7e-2 → builds to 5e-14 in 7 sweeps, 0.6 s, 4 of 4 arrive
/// ```
///
/// The old measure (u = 0 on the obstacles, min u over the cores) gave 3e-7 on the TurtleBot3
/// world and 3e-6 on the office; the threshold sits between the dumbbell and Ω_3.
pub const DEFAULT_MIN_SINGLE_CROWDING: f64 = 1e-3;

/// Default [`DecomposeParams::max_single_boundary`]: 2000 cell sides (about 3000 nodes).
/// Why: the single maps of the TurtleBot3 world (800 cell sides) and the office (1540) build
/// in 0.6 s and 3 s; the depot (4700, 29 obstacles; estimate 6.2e-3) took 42 s as one map in
/// the first trial of the real maps (a frame added, the default centre) and its robots among
/// the shelves did not arrive, against a 10 s target for its atlas. Counted on the grid, so a
/// workspace of curves rasterised at 400 cells across with many obstacles may exceed it.
pub const DEFAULT_MAX_SINGLE_BOUNDARY: f64 = 2000.0;

/// Basins meeting at a saddle above this fraction of the smaller peak always merge: the smaller
/// one is a bump of the clearance field, not a room.
pub const SHALLOW: f64 = 0.8;

impl Default for DecomposeParams {
    fn default() -> Self {
        DecomposeParams {
            neck_ratio: 0.5,
            door_ratio: 0.3,
            max_aspect: 3.0,
            max_cost: DEFAULT_MAX_COST,
            cut_cost: DEFAULT_CUT_COST,
            min_single_crowding: DEFAULT_MIN_SINGLE_CROWDING,
            max_single_boundary: DEFAULT_MAX_SINGLE_BOUNDARY,
        }
    }
}

/// One cell of the decomposition.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The cell of largest clearance (the chart's map centre).
    pub peak: C64,
    /// d at the peak.
    pub peak_clearance: f64,
    /// Grid cells in the piece.
    pub cells: usize,
    /// Geodesic diameter over 2·peak clearance.
    pub aspect: f64,
    /// The crowding cost ∫ ds/(2c) from the peak (step 3 of the module doc).
    pub crowding_cost: f64,
}

impl Piece {
    /// The crowding estimate e^{−π·cost} (step 3 of the module doc).
    pub fn crowding_estimate(&self) -> f64 {
        (-std::f64::consts::PI * self.crowding_cost).exp()
    }
}

/// Where two pieces meet: the adjacent cell pair of highest clearance.
#[derive(Clone, Debug, PartialEq)]
pub struct Door {
    pub a: usize,
    pub b: usize,
    /// The midpoint of the two cell centres.
    pub midpoint: C64,
    /// d there (half the width of the passage between the walls).
    pub clearance: f64,
}

/// The pieces of a grid map's free space.
#[derive(Clone, Debug)]
pub struct Decomposition {
    /// Piece of every grid cell (`row·width + col`), `None` where the robot cannot be.
    pub labels: Vec<Option<u32>>,
    pub pieces: Vec<Piece>,
    pub doors: Vec<Door>,
    pub robot_radius: f64,
    /// The crowding estimate min |T′| / |T′(z_c)| of one chart for the connected free space
    /// around the largest clearance (step 4 of the module doc; NaN when steps 1–3 gave one
    /// piece).
    pub single_chart_crowding: f64,
    /// That free space's boundary length in cell sides (step 4; NaN as above).
    pub single_chart_boundary: f64,
}

impl Decomposition {
    /// The piece holding world point `p`, if its cell is one the robot may occupy.
    pub fn piece_at(&self, grid: &OccupancyGrid, p: C64) -> Option<usize> {
        let c = grid.cell_at(p)?;
        self.labels[c.row * grid.width() + c.col].map(|l| l as usize)
    }
}

impl Decomposition {
    /// Cuts piece `i` in two across its length (two bands of equal geodesic distance from one
    /// end of its geodesic diameter; each connected part of the far band a new piece, appended),
    /// and recomputes the doors. Used when the chart of a piece could not be built (its map
    /// crowds past double precision). Returns the indices of the new pieces (empty if the
    /// piece is too small to cut).
    pub fn split(&mut self, field: &DistanceField, i: usize) -> Vec<usize> {
        let grid = field.grid();
        let (w, h, res) = (grid.width(), grid.height(), grid.resolution());
        let d: Vec<f64> = (0..w * h)
            .map(|k| field.center_distance(CellIndex::new(k / w, k % w)))
            .collect();
        let labels = &self.labels;
        let members = |k: usize| labels[k] == Some(i as u32);
        let Some(start) = (0..w * h).find(|&k| members(k)) else {
            return Vec::new();
        };
        let (end, _) = farthest(&members, w, h, start);
        let dist = dijkstra(&members, w, h, end);
        let length = dist
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        if length < 4.0 {
            return Vec::new();
        }
        let far: Vec<bool> = (0..w * h)
            .map(|k| members(k) && dist[k].is_finite() && dist[k] >= 0.5 * length)
            .collect();
        // Connected parts of the far band become new pieces.
        let mut added = Vec::new();
        let mut stack = Vec::new();
        for s0 in 0..w * h {
            if !far[s0] || self.labels[s0] != Some(i as u32) {
                continue;
            }
            let l = self.pieces.len() as u32;
            self.labels[s0] = Some(l);
            stack.push(s0);
            let mut part = vec![s0];
            while let Some(k) = stack.pop() {
                for n in neighbours(k, w, h) {
                    if far[n] && self.labels[n] == Some(i as u32) {
                        self.labels[n] = Some(l);
                        stack.push(n);
                        part.push(n);
                    }
                }
            }
            // A part too small to hold the robot stays with the piece (no sliver charts).
            let best = part.iter().map(|&k| d[k]).fold(f64::NEG_INFINITY, f64::max);
            if best - FRAC_1_SQRT_2 * res < self.robot_radius + 2.0 * res {
                for &k in &part {
                    self.labels[k] = Some(i as u32);
                }
                continue;
            }
            self.pieces.push(self.pieces[i].clone());
            added.push(l as usize);
        }
        for &l in std::iter::once(&i).chain(&added) {
            let (mut peak, mut best, mut cells) = (C64::new(0.0, 0.0), f64::NEG_INFINITY, 0);
            for (k, &dk) in d.iter().enumerate() {
                if self.labels[k] == Some(l as u32) {
                    cells += 1;
                    if dk > best {
                        best = dk;
                        peak = grid.cell_center(CellIndex::new(k / w, k % w));
                    }
                }
            }
            let labels = &self.labels;
            let members = |k: usize| labels[k] == Some(l as u32);
            let aspect = geodesic_diameter(&members, w, h, labels, l) * res / (2.0 * best);
            let p = &mut self.pieces[l];
            (p.peak, p.peak_clearance, p.cells, p.aspect) = (peak, best, cells, aspect);
            p.crowding_cost = f64::NAN;
        }
        self.doors = doors(grid, &d, &self.labels);
        added
    }
}

/// Decomposes the free space of `field`'s grid for a robot of radius `robot_radius`.
pub fn decompose(
    field: &DistanceField,
    robot_radius: f64,
    params: &DecomposeParams,
) -> Result<Decomposition, AtlasError> {
    let check = |name, value: f64, ok: bool, expected| {
        if ok {
            Ok(())
        } else {
            Err(AtlasError::InvalidParameter {
                name,
                value,
                expected,
            })
        }
    };
    check(
        "robot_radius",
        robot_radius,
        robot_radius >= 0.0 && robot_radius.is_finite(),
        "must be finite and ≥ 0",
    )?;
    let nr = params.neck_ratio;
    check("neck_ratio", nr, nr > 0.0 && nr < 1.0, "must lie in (0, 1)")?;
    let dr = params.door_ratio;
    check(
        "door_ratio",
        dr,
        (0.0..1.0).contains(&dr),
        "must lie in [0, 1)",
    )?;
    let ma = params.max_aspect;
    check("max_aspect", ma, ma >= 1.0 && ma.is_finite(), "must be ≥ 1")?;
    let mc = params.max_cost;
    check(
        "max_cost",
        mc,
        mc >= 0.0 && mc.is_finite(),
        "must be finite and ≥ 0",
    )?;
    let ms = params.min_single_crowding;
    check(
        "min_single_crowding",
        ms,
        ms >= 0.0 && ms.is_finite(),
        "must be finite and ≥ 0 (above 1: never one chart)",
    )?;
    let mb = params.max_single_boundary;
    check(
        "max_single_boundary",
        mb,
        mb >= 0.0,
        "must be ≥ 0 cell sides (∞: any length)",
    )?;
    let grid = field.grid();
    let (w, h, res) = (grid.width(), grid.height(), grid.resolution());
    let d: Vec<f64> = (0..w * h)
        .map(|k| field.center_distance(CellIndex::new(k / w, k % w)))
        .collect();
    let feasible: Vec<bool> = d
        .iter()
        .map(|&v| v - FRAC_1_SQRT_2 * res > robot_radius)
        .collect();
    if !feasible.iter().any(|&f| f) {
        return Err(AtlasError::NoFreeSpace { robot_radius });
    }
    let basins = watershed(&d, &feasible, w, h, nr, params.door_ratio);
    let (labels, count) = split_channels(&d, &basins, w, h, ma, res);
    let merging = Merging {
        d: &d,
        w,
        h,
        res,
        robot_radius,
    };
    let (labels, count, costs) = merging.merge(labels, count, grid, mc);
    let count_before_cut = count;
    let (labels, count, costs) = merging.cut(labels, count, costs, params.cut_cost);
    // The bands may leave slivers too small for the robot: merged (or dropped) again.
    let (mut labels, mut count, mut costs) = if costs.len() > count_before_cut {
        merging.merge(labels, count, grid, mc)
    } else {
        (labels, count, costs)
    };
    let mut single_chart_crowding = f64::NAN;
    let mut single_chart_boundary = f64::NAN;
    if count > 1 {
        let (est, component) = merging.single_chart(&labels, count, &feasible);
        single_chart_crowding = est;
        single_chart_boundary = super::crowding::boundary_length(&component, w, h) as f64;
        if est >= params.min_single_crowding && single_chart_boundary <= params.max_single_boundary
        {
            let mut compact: HashMap<u32, u32> = HashMap::new();
            let mut new_costs = Vec::new();
            for (k, l) in labels.iter_mut().enumerate() {
                if let Some(v) = *l {
                    let key = if component[k] { u32::MAX } else { v };
                    let next = compact.len() as u32;
                    let label = *compact.entry(key).or_insert_with(|| {
                        new_costs.push(if key == u32::MAX {
                            -est.ln() / std::f64::consts::PI
                        } else {
                            costs[v as usize]
                        });
                        next
                    });
                    *l = Some(label);
                }
            }
            count = compact.len();
            costs = new_costs;
        }
    }
    let mut pieces = vec![
        Piece {
            peak: C64::new(0.0, 0.0),
            peak_clearance: f64::NEG_INFINITY,
            cells: 0,
            aspect: 0.0,
            crowding_cost: 0.0,
        };
        count
    ];
    for (k, l) in labels.iter().enumerate() {
        if let Some(l) = *l {
            let p = &mut pieces[l as usize];
            p.cells += 1;
            if d[k] > p.peak_clearance {
                p.peak_clearance = d[k];
                p.peak = grid.cell_center(CellIndex::new(k / w, k % w));
            }
        }
    }
    for (i, p) in pieces.iter_mut().enumerate() {
        let members = |k: usize| labels[k] == Some(i as u32);
        p.aspect = geodesic_diameter(&members, w, h, &labels, i) * res / (2.0 * p.peak_clearance);
        p.crowding_cost = costs[i];
    }
    let doors = doors(grid, &d, &labels);
    Ok(Decomposition {
        labels,
        pieces,
        doors,
        robot_radius,
        single_chart_crowding,
        single_chart_boundary,
    })
}

/// Basin index of every feasible cell (step 1 of the module doc).
fn watershed(
    d: &[f64],
    feasible: &[bool],
    w: usize,
    h: usize,
    ratio: f64,
    door_ratio: f64,
) -> Vec<Option<u32>> {
    let mut order: Vec<usize> = (0..w * h).filter(|&k| feasible[k]).collect();
    order.sort_by(|&a, &b| d[b].total_cmp(&d[a]).then(a.cmp(&b)));
    let mut label: Vec<Option<u32>> = vec![None; w * h];
    let mut parent: Vec<u32> = Vec::new();
    let mut peak: Vec<f64> = Vec::new();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    let mut roots: Vec<u32> = Vec::with_capacity(8);
    for &k in &order {
        roots.clear();
        // The cell joins the basin of its highest labelled neighbour (steepest ascent): joining
        // the basin of highest *peak* instead lets a large room flood through its door along
        // the low cells that hug the walls of the corridor outside.
        let mut steepest: Option<(f64, u32)> = None;
        for n in neighbours(k, w, h) {
            if let Some(l) = label[n] {
                let r = find(&mut parent, l);
                if !roots.contains(&r) {
                    roots.push(r);
                }
                if steepest.is_none_or(|(dn, _)| d[n] > dn) {
                    steepest = Some((d[n], r));
                }
            }
        }
        let Some((_, best)) = steepest else {
            label[k] = Some(parent.len() as u32);
            parent.push(parent.len() as u32);
            peak.push(d[k]);
            continue;
        };
        label[k] = Some(best);
        for &o in &roots {
            let (lo, hi) = (
                peak[best as usize].min(peak[o as usize]),
                peak[o as usize].max(peak[best as usize]),
            );
            // Shallow (noise, a bump of d) or wide relative to both sides: one basin.
            let merge = d[k] >= SHALLOW * lo || (d[k] >= ratio * lo && d[k] >= door_ratio * hi);
            if o != best && merge {
                parent[o as usize] = best;
                peak[best as usize] = hi;
            }
        }
    }
    let mut compact: HashMap<u32, u32> = HashMap::new();
    label
        .into_iter()
        .map(|l| {
            l.map(|l| {
                let r = find(&mut parent, l);
                let next = compact.len() as u32;
                *compact.entry(r).or_insert(next)
            })
        })
        .collect()
}

/// Basins cut across their length where too long (step 2); returns labels and their count.
fn split_channels(
    d: &[f64],
    basins: &[Option<u32>],
    w: usize,
    h: usize,
    max_aspect: f64,
    res: f64,
) -> (Vec<Option<u32>>, usize) {
    let count = basins.iter().flatten().map(|&b| b + 1).max().unwrap_or(0) as usize;
    // (basin, band) of every cell, then connected components of equal (basin, band).
    let mut band: Vec<u32> = vec![0; w * h];
    for b in 0..count {
        let members = |k: usize| basins[k] == Some(b as u32);
        let Some(start) = (0..w * h).find(|&k| members(k)) else {
            continue;
        };
        let peak = (0..w * h)
            .filter(|&k| members(k))
            .map(|k| d[k])
            .fold(0.0, f64::max);
        let (far, _) = farthest(&members, w, h, start);
        let dist = dijkstra(&members, w, h, far);
        let length = dist
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let aspect = length * res / (2.0 * peak);
        if aspect > max_aspect {
            let bands = (aspect / max_aspect).ceil();
            for k in 0..w * h {
                if members(k) && dist[k].is_finite() {
                    band[k] = ((dist[k] / length * bands).floor()).min(bands - 1.0) as u32;
                }
            }
        }
    }
    let mut labels: Vec<Option<u32>> = vec![None; w * h];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for s in 0..w * h {
        if basins[s].is_none() || labels[s].is_some() {
            continue;
        }
        labels[s] = Some(next);
        stack.push(s);
        while let Some(k) = stack.pop() {
            for n in neighbours(k, w, h) {
                if labels[n].is_none() && basins[n] == basins[s] && band[n] == band[s] {
                    labels[n] = Some(next);
                    stack.push(n);
                }
            }
        }
        next += 1;
    }
    (labels, next as usize)
}

/// The geodesic diameter (in cells) of piece `i` by two sweeps.
fn geodesic_diameter(
    members: &dyn Fn(usize) -> bool,
    w: usize,
    h: usize,
    labels: &[Option<u32>],
    i: usize,
) -> f64 {
    let Some(start) = labels.iter().position(|&l| l == Some(i as u32)) else {
        return 0.0;
    };
    let (a, _) = farthest(members, w, h, start);
    farthest(members, w, h, a).1
}

fn farthest(members: &dyn Fn(usize) -> bool, w: usize, h: usize, from: usize) -> (usize, f64) {
    let dist = dijkstra(members, w, h, from);
    dist.iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, &v)| (k, v))
        .unwrap_or((from, 0.0))
}

/// Chamfer distances (cells) from `from` through the cells where `members` holds.
pub(super) fn dijkstra(
    members: &dyn Fn(usize) -> bool,
    w: usize,
    h: usize,
    from: usize,
) -> Vec<f64> {
    multi_source(members, w, h, &[from], f64::INFINITY)
}

/// Chamfer distances (cells) from the nearest of `sources`, up to `limit` (∞ beyond).
pub(super) fn multi_source(
    members: &dyn Fn(usize) -> bool,
    w: usize,
    h: usize,
    sources: &[usize],
    limit: f64,
) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; w * h];
    let mut heap = BinaryHeap::new();
    for &s in sources {
        dist[s] = 0.0;
        heap.push(Item(0.0, s));
    }
    while let Some(Item(dk, k)) = heap.pop() {
        if dk > dist[k] {
            continue;
        }
        let (r, c) = (k / w, k % w);
        for n in neighbours(k, w, h) {
            if !members(n) {
                continue;
            }
            let diagonal = n / w != r && n % w != c;
            let nd = dk + if diagonal { SQRT_2 } else { 1.0 };
            if nd < dist[n] && nd <= limit {
                dist[n] = nd;
                heap.push(Item(nd, n));
            }
        }
    }
    dist
}

/// The 8 neighbours of cell `k` inside the grid.
pub(super) fn neighbours(k: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (r, c) = ((k / w) as isize, (k % w) as isize);
    (-1isize..=1)
        .flat_map(move |dr| (-1isize..=1).map(move |dc| (r + dr, c + dc)))
        .filter(move |&(rr, cc)| {
            (rr, cc) != (r, c) && rr >= 0 && cc >= 0 && rr < h as isize && cc < w as isize
        })
        .map(move |(rr, cc)| rr as usize * w + cc as usize)
}

/// The highest saddle between every pair of adjacent pieces.
fn doors(grid: &OccupancyGrid, d: &[f64], labels: &[Option<u32>]) -> Vec<Door> {
    let (w, h) = (grid.width(), grid.height());
    let mut best: HashMap<(u32, u32), (f64, usize, usize)> = HashMap::new();
    for k in 0..w * h {
        let Some(a) = labels[k] else { continue };
        for n in neighbours(k, w, h) {
            let Some(b) = labels[n] else { continue };
            if a < b {
                let v = d[k].min(d[n]);
                let e = best.entry((a, b)).or_insert((v, k, n));
                if v > e.0 {
                    *e = (v, k, n);
                }
            }
        }
    }
    let mut doors: Vec<Door> = best
        .into_iter()
        .map(|((a, b), (v, k, n))| {
            let at = |k: usize| grid.cell_center(CellIndex::new(k / w, k % w));
            Door {
                a: a as usize,
                b: b as usize,
                midpoint: 0.5 * (at(k) + at(n)),
                clearance: v,
            }
        })
        .collect();
    doors.sort_by_key(|x| (x.a, x.b));
    doors
}

/// Step 3 of the module doc: merging the pieces of steps 1–2 by their crowding cost.
struct Merging<'a> {
    d: &'a [f64],
    w: usize,
    h: usize,
    res: f64,
    robot_radius: f64,
}

impl Merging<'_> {
    /// c = d − r, the half-width of the chart's domain at a cell (at least res/2).
    fn width(&self, k: usize) -> f64 {
        (self.d[k] - self.robot_radius).max(0.5 * self.res)
    }

    /// Merges `labels` (of `count` pieces) and returns the new labels, their count and each
    /// piece's crowding cost.
    fn merge(
        &self,
        labels: Vec<Option<u32>>,
        count: usize,
        grid: &OccupancyGrid,
        max_cost: f64,
    ) -> (Vec<Option<u32>>, usize, Vec<f64>) {
        let n = self.w * self.h;
        // The core of every part: cells with c ≥ half the part's peak c.
        let mut part_peak = vec![0.0f64; count];
        for (k, l) in labels.iter().enumerate() {
            if let Some(l) = *l {
                part_peak[l as usize] = part_peak[l as usize].max(self.width(k));
            }
        }
        let core: Vec<bool> = (0..n)
            .map(|k| labels[k].is_some_and(|l| self.width(k) >= 0.5 * part_peak[l as usize]))
            .collect();
        let mut cells: Vec<Vec<usize>> = vec![Vec::new(); count];
        for (k, l) in labels.iter().enumerate() {
            if let Some(l) = *l {
                cells[l as usize].push(k);
            }
        }
        let mut parent: Vec<usize> = (0..count).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        let doors = doors(grid, self.d, &labels);
        let mut order: Vec<&Door> = doors.iter().collect();
        order.sort_by(|a, b| b.clearance.total_cmp(&a.clearance));
        // Too small for the robot: into the neighbour behind the widest door.
        let small = |l: usize| {
            part_peak[l] + self.robot_radius - FRAC_1_SQRT_2 * self.res
                < self.robot_radius + self.res
        };
        for door in &order {
            let (a, b) = (find(&mut parent, door.a), find(&mut parent, door.b));
            if a != b && (small(door.a) || small(door.b)) {
                let (keep, gone) = if cells[a].len() >= cells[b].len() {
                    (a, b)
                } else {
                    (b, a)
                };
                let moved = std::mem::take(&mut cells[gone]);
                cells[keep].extend(moved);
                parent[gone] = keep;
            }
        }
        // Too small and behind no door: no robot position worth a chart; dropped.
        let mut has_door = vec![false; count];
        for door in &order {
            has_door[door.a] = true;
            has_door[door.b] = true;
        }
        let dropped: Vec<bool> = (0..count).map(|l| small(l) && !has_door[l]).collect();
        let mut cost: Vec<f64> = vec![f64::NAN; count];
        if max_cost > 0.0 {
            for door in &order {
                let (a, b) = (find(&mut parent, door.a), find(&mut parent, door.b));
                if a == b {
                    continue;
                }
                let union: Vec<usize> = cells[a].iter().chain(&cells[b]).copied().collect();
                let c = self.cost(&union, &core);
                if c <= max_cost {
                    let moved = std::mem::take(&mut cells[b]);
                    cells[a].extend(moved);
                    parent[b] = a;
                    cost[a] = c;
                }
            }
        }
        let mut compact: HashMap<usize, u32> = HashMap::new();
        let mut out = vec![None; n];
        for (k, l) in labels.iter().enumerate() {
            if let Some(l) = *l
                && !dropped[l as usize]
            {
                let r = find(&mut parent, l as usize);
                let next = compact.len() as u32;
                out[k] = Some(*compact.entry(r).or_insert(next));
            }
        }
        let mut costs = vec![0.0; compact.len()];
        for (&root, &i) in &compact {
            costs[i as usize] = if cost[root].is_nan() {
                self.cost(&cells[root], &core)
            } else {
                cost[root]
            };
        }
        (out, compact.len(), costs)
    }

    /// The crowding estimate of one chart for the connected free space around the cell of
    /// largest clearance (step 4 of the module doc), and that component's cells.
    fn single_chart(
        &self,
        labels: &[Option<u32>],
        count: usize,
        feasible: &[bool],
    ) -> (f64, Vec<bool>) {
        let n = self.w * self.h;
        let peak = (0..n)
            .filter(|&k| feasible[k])
            .max_by(|&a, &b| self.d[a].total_cmp(&self.d[b]).then(b.cmp(&a)))
            .expect("feasible cells exist");
        let reach = multi_source(&|k| feasible[k], self.w, self.h, &[peak], f64::INFINITY);
        let component: Vec<bool> = reach.iter().map(|v| v.is_finite()).collect();
        let mut part_peak = vec![0.0f64; count];
        for (k, l) in labels.iter().enumerate() {
            if let Some(l) = *l {
                part_peak[l as usize] = part_peak[l as usize].max(self.width(k));
            }
        }
        let core: Vec<bool> = (0..n)
            .map(|k| {
                component[k]
                    && labels[k].is_some_and(|l| self.width(k) >= 0.5 * part_peak[l as usize])
            })
            .collect();
        let rho = 0.5 * self.width(peak) / self.res;
        let est = match HarmonicMeasure::solve(
            &component,
            self.w,
            self.h,
            peak,
            rho,
            Obstacles::Floating,
        ) {
            Some(u) => u.derivative_estimate(&core, &|k| self.width(k), self.res),
            None => f64::NAN,
        };
        (est, component)
    }

    /// The crowding cost of the piece made of `cells`: max over its core cells of the
    /// weighted geodesic distance ∫ ds/(2c) from its peak.
    fn cost(&self, cells: &[usize], core: &[bool]) -> f64 {
        let dist = self.distances(cells);
        cells
            .iter()
            .filter(|&&k| core[k])
            .map(|&k| dist[k])
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max)
    }

    /// The weighted geodesic distance ∫ ds/(2c) from the peak of the piece made of `cells`
    /// to each of its cells (dense over the grid, ∞ elsewhere).
    fn distances(&self, cells: &[usize]) -> Vec<f64> {
        let n = self.w * self.h;
        let mut dist = vec![f64::INFINITY; n];
        let Some(&peak) = cells
            .iter()
            .max_by(|&&a, &&b| self.d[a].total_cmp(&self.d[b]).then(b.cmp(&a)))
        else {
            return dist;
        };
        let mut member = vec![false; n];
        for &k in cells {
            member[k] = true;
        }
        dist[peak] = 0.0;
        let mut heap = BinaryHeap::from([Item(0.0, peak)]);
        while let Some(Item(dk, k)) = heap.pop() {
            if dk > dist[k] {
                continue;
            }
            let (r, c) = (k / self.w, k % self.w);
            let wk = 0.5 * self.res / self.width(k);
            for nb in neighbours(k, self.w, self.h) {
                if !member[nb] {
                    continue;
                }
                let diagonal = nb / self.w != r && nb % self.w != c;
                let step = if diagonal { SQRT_2 } else { 1.0 };
                let nd = dk + step * 0.5 * (wk + 0.5 * self.res / self.width(nb));
                if nd < dist[nb] {
                    dist[nb] = nd;
                    heap.push(Item(nd, nb));
                }
            }
        }
        dist
    }

    /// Step 2b: every piece whose crowding cost exceeds `cut_cost` cut into bands of cost
    /// width `cut_cost`/2 from its peak (core cells by their own distance, the others with
    /// their nearest core cell, so no sliver along a wall is cut off); each connected part of
    /// a band is a piece. Returns the new labels, their count and costs.
    fn cut(
        &self,
        labels: Vec<Option<u32>>,
        count: usize,
        costs: Vec<f64>,
        cut_cost: f64,
    ) -> (Vec<Option<u32>>, usize, Vec<f64>) {
        let n = self.w * self.h;
        if costs.iter().all(|&c| c <= cut_cost) {
            return (labels, count, costs);
        }
        let mut cells: Vec<Vec<usize>> = vec![Vec::new(); count];
        let mut peak = vec![0.0f64; count];
        for (k, l) in labels.iter().enumerate() {
            if let Some(l) = *l {
                cells[l as usize].push(k);
                peak[l as usize] = peak[l as usize].max(self.width(k));
            }
        }
        let mut band = vec![0u32; n];
        let width = 0.5 * cut_cost;
        for l in 0..count {
            if costs[l] <= cut_cost {
                continue;
            }
            let dist = self.distances(&cells[l]);
            let core: Vec<usize> = cells[l]
                .iter()
                .copied()
                .filter(|&k| self.width(k) >= 0.5 * peak[l] && dist[k].is_finite())
                .collect();
            for &k in &core {
                band[k] = (dist[k] / width).floor() as u32;
            }
            // The other cells: the band of the nearest core cell (breadth-first).
            let mut seen = vec![false; n];
            let mut queue = std::collections::VecDeque::new();
            for &k in &core {
                seen[k] = true;
                queue.push_back(k);
            }
            while let Some(k) = queue.pop_front() {
                for nb in neighbours(k, self.w, self.h) {
                    if !seen[nb] && labels[nb] == Some(l as u32) {
                        seen[nb] = true;
                        band[nb] = band[k];
                        queue.push_back(nb);
                    }
                }
            }
        }
        let mut out: Vec<Option<u32>> = vec![None; n];
        let mut next = 0u32;
        let mut stack = Vec::new();
        for s in 0..n {
            if labels[s].is_none() || out[s].is_some() {
                continue;
            }
            out[s] = Some(next);
            stack.push(s);
            while let Some(k) = stack.pop() {
                for nb in neighbours(k, self.w, self.h) {
                    if out[nb].is_none() && labels[nb] == labels[s] && band[nb] == band[s] {
                        out[nb] = Some(next);
                        stack.push(nb);
                    }
                }
            }
            next += 1;
        }
        let count = next as usize;
        let mut parts: Vec<Vec<usize>> = vec![Vec::new(); count];
        let mut part_peak = vec![0.0f64; count];
        for (k, l) in out.iter().enumerate() {
            if let Some(l) = *l {
                parts[l as usize].push(k);
                part_peak[l as usize] = part_peak[l as usize].max(self.width(k));
            }
        }
        let core: Vec<bool> = (0..n)
            .map(|k| out[k].is_some_and(|l| self.width(k) >= 0.5 * part_peak[l as usize]))
            .collect();
        let costs = parts.iter().map(|p| self.cost(p, &core)).collect();
        (out, count, costs)
    }
}

/// A heap entry (distance, cell) of the Dijkstra sweeps: the smallest distance first, ties by
/// the smaller cell index (a deterministic order).
#[derive(PartialEq)]
pub(super) struct Item(pub(super) f64, pub(super) usize);
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
