//! Plans on an atlas: the chart graph (an edge per door, where two charts overlap), the
//! shortest route by distance through the door midpoints, and per hand-over a local goal deep
//! in the overlap with a switching ball inside both charts.
//!
//! Route search: Dijkstra over directed door crossings (door u entered into chart q), from
//! every chart that holds the start (cost |start − midpoint|) to every chart that holds the
//! goal (plus |midpoint − goal|). The route is then advanced to the last of its charts that
//! holds the start: a start in two charts takes the one further along its route.
//!
//! No route: the error names both ends and, when a passage of free cells joins them, the
//! narrowest door of the widest such passage (its midpoint and width).
//!
//! Local goal of the hand-over from chart p to chart q: the point of the overlap, among the
//! cell centres within two door clearances of the door's midpoint, that maximises
//! c(z) = min(clearance in p, clearance in q). The switching ball has radius c/2 about it, so
//! it lies in the interior of both charts with margin c/2.

use super::AtlasError;
use super::build::Atlas;
use super::decompose::Item;
use crate::C64;
use crate::occupancy::CellIndex;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// One stage of a route: follow `chart`'s navigation function to `goal`; hand over to the
/// next stage inside the ball of radius `ball` about it (0 for the last stage: the real goal).
#[derive(Clone, Debug, PartialEq)]
pub struct Stage {
    pub chart: usize,
    pub goal: C64,
    pub ball: f64,
    /// The door crossed at the end of this stage.
    pub door: Option<usize>,
}

/// A plan from a start to a goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    pub start: C64,
    pub goal: C64,
    pub stages: Vec<Stage>,
    /// Length of the polyline start → door midpoints → goal.
    pub length: f64,
}

impl Route {
    /// The charts in order.
    pub fn charts(&self) -> Vec<usize> {
        self.stages.iter().map(|s| s.chart).collect()
    }
    /// Hand-overs planned.
    pub fn switches(&self) -> usize {
        self.stages.len() - 1
    }
}

impl Atlas {
    /// The route from `start` to `goal` (see the module doc).
    pub fn route(&self, start: C64, goal: C64) -> Result<Route, AtlasError> {
        let in_charts = |what: &str, z: C64| {
            let found: Vec<usize> = self.charts_at(z).into_iter().map(|(i, _)| i).collect();
            let missing = self
                .decomposition
                .piece_at(&self.grid, z)
                .and_then(|piece| Some((piece, self.failure(piece)?)));
            if let (true, Some((piece, reason))) = (found.is_empty(), missing) {
                Err(AtlasError::ChartMissing {
                    what: what.to_string(),
                    point: z,
                    piece,
                    reason,
                })
            } else if found.is_empty() {
                Err(AtlasError::NotInFreeSpace {
                    what: what.to_string(),
                    point: z,
                    clearance: self.field.distance_to_blocked(z),
                    robot_radius: self.decomposition.robot_radius,
                })
            } else {
                Ok(found)
            }
        };
        let starts = in_charts("the start", start)?;
        let goals = in_charts("the goal", goal)?;
        let pieces: Vec<usize> = self.charts.iter().map(|c| c.piece).collect();
        let doors = &self.decomposition.doors;
        let chart_of = |piece: usize| pieces.iter().position(|&p| p == piece);
        // Direct: one chart holds both.
        if let Some(&c) = starts.iter().find(|c| goals.contains(c)) {
            return Ok(Route {
                start,
                goal,
                stages: vec![Stage {
                    chart: c,
                    goal,
                    ball: 0.0,
                    door: None,
                }],
                length: (goal - start).norm(),
            });
        }
        // States: (door, chart entered); 2 per door.
        let n = 2 * doors.len();
        let entered = |s: usize| {
            let d = &doors[s / 2];
            chart_of(if s.is_multiple_of(2) { d.b } else { d.a })
        };
        let left = |s: usize| {
            let d = &doors[s / 2];
            chart_of(if s.is_multiple_of(2) { d.a } else { d.b })
        };
        let mut cost = vec![f64::INFINITY; n];
        let mut prev = vec![usize::MAX; n];
        let mut heap = BinaryHeap::new();
        for s in 0..n {
            if let Some(c) = left(s)
                && starts.contains(&c)
            {
                cost[s] = (doors[s / 2].midpoint - start).norm();
                heap.push(Item(cost[s], s));
            }
        }
        let mut best: Option<(f64, usize)> = None;
        while let Some(Item(cs, s)) = heap.pop() {
            if cs > cost[s] {
                continue;
            }
            let here = entered(s);
            if let Some(c) = here
                && goals.contains(&c)
            {
                let total = cs + (goal - doors[s / 2].midpoint).norm();
                if best.is_none_or(|(b, _)| total < b) {
                    best = Some((total, s));
                }
            }
            for t in 0..n {
                if t / 2 != s / 2 && left(t) == here && here.is_some() {
                    let ct = cs + (doors[t / 2].midpoint - doors[s / 2].midpoint).norm();
                    if ct < cost[t] {
                        cost[t] = ct;
                        prev[t] = s;
                        heap.push(Item(ct, t));
                    }
                }
            }
        }
        let Some((length, last)) = best else {
            let narrowest = self
                .widest_passage(start, goal)
                .filter(|&(_, width)| width < 2.0 * self.decomposition.robot_radius)
                .map(|(at, width)| {
                    format!(
                        "; the widest passage between them is a door {width:.3} wide at ({:.3}, {:.3}), narrower than the robot's diameter {:.3}",
                        at.re,
                        at.im,
                        2.0 * self.decomposition.robot_radius
                    )
                })
                .unwrap_or_default();
            return Err(AtlasError::NoRoute {
                from: format!(
                    "the start ({}, {}) (chart {})",
                    start.re, start.im, starts[0]
                ),
                to: format!("the goal ({}, {}) (chart {})", goal.re, goal.im, goals[0]),
                note: if self.failed.is_empty() {
                    narrowest
                } else {
                    format!(
                        " (or through the {} pieces whose charts could not be built: {})",
                        self.failed.len(),
                        self.failed
                            .iter()
                            .map(|e| e.to_string())
                            .collect::<Vec<_>>()
                            .join("; ")
                    )
                },
            });
        };
        let mut crossings = vec![last];
        while prev[*crossings.last().unwrap()] != usize::MAX {
            crossings.push(prev[*crossings.last().unwrap()]);
        }
        crossings.reverse();
        let mut stages = Vec::with_capacity(crossings.len() + 1);
        for &s in &crossings {
            let (p, q) = (left(s).unwrap(), entered(s).unwrap());
            let (at, ball) = self.hand_over(p, q, s / 2)?;
            stages.push(Stage {
                chart: p,
                goal: at,
                ball,
                door: Some(s / 2),
            });
        }
        stages.push(Stage {
            chart: entered(last).unwrap(),
            goal,
            ball: 0.0,
            door: None,
        });
        // Advance to the furthest chart of the route that holds the start.
        let first = stages
            .iter()
            .rposition(|s| starts.contains(&s.chart))
            .unwrap_or(0);
        stages.drain(..first);
        Ok(Route {
            start,
            goal,
            stages,
            length,
        })
    }

    /// The widest passage from `start` to `goal` through the cells not blocked: the cell where
    /// the path that keeps the largest clearance from the blocked cells is narrowest, and the
    /// passage width there (twice that clearance). `None` if no path of free cells joins them.
    pub fn widest_passage(&self, start: C64, goal: C64) -> Option<(C64, f64)> {
        let grid = &self.grid;
        let (w, h) = (grid.width(), grid.height());
        let (s, g) = (grid.cell_at(start)?, grid.cell_at(goal)?);
        let (s, g) = (s.row * w + s.col, g.row * w + g.col);
        let d = |k: usize| self.field.center_distance(CellIndex::new(k / w, k % w));
        // Max-min Dijkstra: best[k] = the largest bottleneck of a path from the start to k.
        let mut best = vec![f64::NEG_INFINITY; w * h];
        let mut neck = vec![usize::MAX; w * h];
        best[s] = d(s);
        neck[s] = s;
        let mut heap = BinaryHeap::from([Widest(best[s], s)]);
        while let Some(Widest(b, k)) = heap.pop() {
            if b < best[k] {
                continue;
            }
            if k == g {
                let at = grid.cell_center(CellIndex::new(neck[k] / w, neck[k] % w));
                return Some((at, 2.0 * b));
            }
            for n in super::decompose::neighbours(k, w, h) {
                if grid.cells()[n].is_blocked() {
                    continue;
                }
                let dn = d(n);
                let (nb, nk) = if dn < b { (dn, n) } else { (b, neck[k]) };
                if nb > best[n] {
                    best[n] = nb;
                    neck[n] = nk;
                    heap.push(Widest(nb, n));
                }
            }
        }
        None
    }

    /// Why the chart of `piece` was not built, if it was not.
    fn failure(&self, piece: usize) -> Option<String> {
        self.failed.iter().find_map(|e| match e {
            AtlasError::ChartWorkspace { chart, message }
            | AtlasError::ChartMap { chart, message }
                if *chart == piece =>
            {
                Some(message.clone())
            }
            _ => None,
        })
    }

    /// The local goal and switching-ball radius of the hand-over from chart `p` to chart `q`
    /// through door `door`.
    fn hand_over(&self, p: usize, q: usize, door: usize) -> Result<(C64, f64), AtlasError> {
        let d = &self.decomposition.doors[door];
        let res = self.grid.resolution();
        let reach = (2.0 * d.clearance).max(4.0 * res);
        // The depth in both charts is a minimum of distances, so 1-Lipschitz: a lattice of
        // spacing h over the disc of radius `reach` about the door finds a point within h of
        // the deepest, and lattices of half the spacing about the best point so far refine it
        // down to a cell (a few hundred depth evaluations where every cell of the disc cost
        // tens of thousands on wide doors).
        let depth = |z: C64| {
            if (z - d.midpoint).norm() > reach {
                return 0.0;
            }
            self.charts[p].clearance(z).min(self.charts[q].clearance(z))
        };
        // The deepest of the (2·span + 1)² lattice points about `center`, or `from` if deeper.
        let search = |from: (f64, C64), center: C64, span: i32, step: f64| {
            let mut found = from;
            for i in -span..=span {
                for j in -span..=span {
                    let z = center + C64::new(f64::from(i) * step, f64::from(j) * step);
                    let c = depth(z);
                    if c > found.0 {
                        found = (c, z);
                    }
                }
            }
            found
        };
        let mut step = (reach / HANDOVER_LATTICE).max(res);
        let (mut best, mut at) = search(
            (depth(d.midpoint), d.midpoint),
            d.midpoint,
            (reach / step).ceil() as i32,
            step,
        );
        while step > res {
            step = (0.5 * step).max(res);
            (best, at) = search((best, at), at, 2, step);
        }
        if best < 0.5 * res {
            return Err(AtlasError::ShallowOverlap {
                a: p,
                b: q,
                door: d.midpoint,
                depth: best,
            });
        }
        Ok((at, 0.5 * best))
    }
}

/// Lattice spacings per search radius in the coarsest search for a hand-over point.
const HANDOVER_LATTICE: f64 = 8.0;

/// A max-heap entry of the widest-path search.
#[derive(PartialEq)]
struct Widest(f64, usize);
impl Eq for Widest {}
impl PartialOrd for Widest {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Widest {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0).then(o.1.cmp(&self.1))
    }
}
