//! [`AtlasMission`]: a scene's robots driven through an [`Atlas`] of conformal charts with the
//! same laws, integrator and checks as a one-map [`super::Mission`].
//!
//! ```text
//! Scene (atlas = "auto") ──plan_atlas (grid, or region rasterised; > 1 piece)──▶ Atlas::build ──▶ per robot:
//!     Atlas::route (charts, local goals g_i in the overlaps, switching balls B_i)
//!     ──▶ per stage i: φ_i∘T_i on chart i towards g_i (the scene's function; Koditschek–Rimon's
//!         k raised per chart until its critical-point check passes) ──▶ sim::Simulator, stopped
//!         on entering B_i ──▶ stage i + 1 from that state (position, velocity, pose)
//!     ──▶ ChartedRun: the stages' records joined (times shifted), the chart of every sample
//! ```
//!
//! The guarantees are those of sequential composition ([`crate::atlas`]'s module doc): every
//! stage is a run of the paper on one chart (φ_i never rises, so the robot never reaches chart
//! i's boundary — real walls and virtual cuts alike), it enters B_i ⊂ int C_{i+1} in finite
//! time from almost every start, the stage index only increases. The Lyapunov check is made per
//! stage ([`ChartedRun::stages`]); [`ChartedRun::closest_to_blocked`] measures the clearance
//! from the occupied cells themselves along the densified path.

use super::arrival::Verdict;
use super::error::{MissionError, RobotError};
use super::lyapunov::LyapunovCheck;
use super::outcome::{RobotRun, RunSummary};
use super::params::{MissionParams, exponent_from_spec};
use super::stage::{hands_over, stage_model};
use crate::C64;
use crate::atlas::{Atlas, AtlasError, AtlasParams, Decomposed, Route, SavedAtlasError};
use crate::conformal::{ConformalMap, NodeCount};
use crate::control::Pose;
use crate::navigation::{
    CriticalPointParams, CriticalPointReport, FunctionKind, PulledBack, check_critical_points,
    choose_exponent,
};
use crate::occupancy::{OccupancyGrid, rasterize};
use crate::scene::{AtlasChoice, RobotSpec, Scene};
use crate::sim::{Flow, Progress, RunRecord, Sample, SimParams, Simulator, Start, StopReason};
use crate::transform::Transformation;
use rayon::prelude::*;
use std::path::Path;

/// Exponents tried on a chart whose critical-point check fails with the scene's k, smallest
/// first (only those above the scene's k).
pub const EXPONENT_CANDIDATES: [u32; 8] = [2, 3, 4, 6, 8, 12, 16, 24];

/// What a scene's atlas is made from, before any decomposition: a grid (the scene's map, or
/// its workspace rasterised), the robot radius the charts keep from its blocked cells, and the
/// options.
#[derive(Clone, Debug)]
pub struct AtlasSource {
    pub grid: OccupancyGrid,
    pub robot_radius: f64,
    pub params: AtlasParams,
}

impl AtlasSource {
    /// The grid decomposed: the plan of an atlas if the decomposition cuts it into more than
    /// one piece; `None` if one chart serves it, or the robot has no free space (left to one
    /// map, whose own checks name the problem).
    pub fn plan(self) -> Option<AtlasPlan> {
        let decomposed = Decomposed::new(&self.grid, self.robot_radius, &self.params).ok()?;
        (decomposed.decomposition.pieces.len() > 1).then_some(AtlasPlan {
            grid: self.grid,
            robot_radius: self.robot_radius,
            params: self.params,
            decomposed,
        })
    }

    /// Loads the atlas saved in `path` for this grid and robot radius ([`Atlas::load`]: a
    /// version-4 file carries its decomposition, so the grid is not decomposed again).
    pub fn load(&self, path: impl AsRef<Path>) -> Result<Atlas, SavedAtlasError> {
        Atlas::load(path, &self.grid, self.robot_radius, &self.params)
    }

    /// The atlas from saved-atlas text (see [`AtlasSource::load`]).
    pub fn load_text(&self, text: &str) -> Result<Atlas, SavedAtlasError> {
        Atlas::from_json(text, &self.grid, self.robot_radius, &self.params)
    }
}

/// What a scene's atlas is built from: a grid (the scene's map, or its workspace rasterised),
/// the robot radius the charts keep from its blocked cells, the options, and the grid's
/// decomposition.
#[derive(Clone, Debug)]
pub struct AtlasPlan {
    pub grid: OccupancyGrid,
    pub robot_radius: f64,
    pub params: AtlasParams,
    /// The grid cleaned, its distance transform and its decomposition (more than one piece,
    /// or there would be no plan), handed to the build or the load.
    pub decomposed: Decomposed,
}

impl AtlasPlan {
    /// Pieces of the decomposition.
    pub fn pieces(&self) -> usize {
        self.decomposed.decomposition.pieces.len()
    }

    /// Builds the atlas of the plan.
    pub fn build(&self) -> Result<Atlas, AtlasError> {
        Atlas::build_decomposed(&self.grid, self.decomposed.clone(), &self.params)
    }

    /// Loads the plan's atlas saved in `path` (checked against the plan's grid, robot radius
    /// and decomposition, [`Atlas::from_json_decomposed`]; [`AtlasSource::load`] loads one
    /// without the decomposition).
    pub fn load(&self, path: impl AsRef<Path>) -> Result<Atlas, SavedAtlasError> {
        Atlas::load_decomposed(path, self.decomposed.clone())
    }

    /// The plan's atlas from saved-atlas text (see [`AtlasPlan::load`]).
    pub fn load_text(&self, text: &str) -> Result<Atlas, SavedAtlasError> {
        Atlas::from_json_decomposed(text, self.decomposed.clone())
    }
}

/// Cells across the longer side of a workspace given by curves (formula shapes, polygons,
/// SVG) when it is rasterised to be decomposed: a door a fiftieth of the workspace wide is
/// eight cells.
pub const RASTER_CELLS: f64 = 400.0;

/// The speed-normalised law's floor η on stages that end in a hand-over (the default 1e-6
/// stalled robots in charts whose function is flat near a door: |∇φ̃| ≈ 4e-8 on the depot).
pub const HANDOVER_SPEED_FLOOR: f64 = 1e-12;

/// The atlas options a scene sets: its grid tracing options (`smoothing`, `min_speck_cells`,
/// `open_border`) and its map settings (`tolerance`, `nodes`) for every chart.
pub fn atlas_params(scene: &Scene) -> AtlasParams {
    let mut params = AtlasParams::default();
    match &scene.grid {
        Some(grid) => params.charts.grid = grid.params,
        // A rasterised workspace has no noise: every blocked blob is an obstacle.
        None => params.charts.grid.free_space.min_speck_cells = 0,
    }
    if let Some(tolerance) = scene.tolerance {
        params.charts.koebe.tolerance = tolerance;
    }
    if let Some(n) = scene.nodes {
        params.charts.koebe.nodes = NodeCount::Fixed(n);
    }
    params
}

/// What `scene`'s atlas would be made from, if it may have one (`atlas = "auto"`, the default
/// for grid maps): a grid map as read, or a workspace given by curves rasterised at
/// [`RASTER_CELLS`] across (its region is already the robot centre's free space, so the charts
/// keep one cell from the raster's blocked cells). No decomposition yet ([`AtlasSource::plan`]).
pub fn atlas_source(scene: &Scene) -> Option<AtlasSource> {
    if scene.atlas == AtlasChoice::Off {
        return None;
    }
    let params = atlas_params(scene);
    let (grid, robot_radius) = match &scene.grid {
        Some(grid) => (grid.grid.clone(), scene.robot_radius.unwrap_or(0.0)),
        None => {
            let bb = scene.region.bounding_box();
            let side = (bb.max.re - bb.min.re).max(bb.max.im - bb.min.im);
            let resolution = side / RASTER_CELLS;
            // The charts keep a cell from the raster's blocked cells (which cover every
            // obstacle): a positive clearance for the traced boundaries.
            (rasterize(&scene.region, resolution), resolution)
        }
    };
    Some(AtlasSource {
        grid,
        robot_radius,
        params,
    })
}

/// The atlas `scene` needs, if any: its [`atlas_source`] decomposed into more than one piece
/// ([`AtlasSource::plan`]). `None`: one chart serves it, and it is mapped exactly as without
/// atlases.
pub fn plan_atlas(scene: &Scene) -> Option<AtlasPlan> {
    atlas_source(scene)?.plan()
}

/// Builds the atlas of a plan ([`AtlasPlan::build`]).
pub fn build_atlas(plan: &AtlasPlan) -> Result<Atlas, AtlasError> {
    plan.build()
}

/// The navigation function of one stage: chart, local goal, φ∘T and its check.
#[derive(Debug)]
pub struct StageNavigation<'a> {
    pub chart: usize,
    pub goal: C64,
    pub nav: PulledBack<'a, ConformalMap>,
    /// The critical-point check of φ on the chart's sphere world for this goal.
    pub critical: CriticalPointReport,
}

/// One stage of a robot's run: its chart, local goal, ball and the run on that chart.
#[derive(Clone, Debug, PartialEq)]
pub struct StageRun {
    /// Index into [`Atlas::charts`].
    pub chart: usize,
    pub goal: C64,
    /// The switching ball's radius (0 for the last stage).
    pub ball: f64,
    /// The run on this chart, times from the stage's start; for every stage but the last it
    /// ends with [`StopReason::Cancelled`] inside the ball.
    pub run: RobotRun,
    /// Simulated time at the stage's start.
    pub t_start: f64,
    /// The index of the stage's first sample in the joined record.
    pub first_sample: usize,
}

/// A hand-over from one chart to the next (the atlas runner's [`crate::atlas::Switch`]).
pub type Handover = crate::atlas::Switch;

/// One robot through an atlas: the joined run, the chart of every sample, the route and the
/// stages.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartedRun {
    /// The stages joined: samples in time order (stage times shifted, each later stage's first
    /// sample — its predecessor's last — left out), `min_clearance` one number (the smallest over
    /// the stages, from the boundaries of the chart in use), the summary's Lyapunov check the
    /// worst stage's (V is a different function on each chart).
    pub run: RobotRun,
    /// The chart (index into [`Atlas::charts`]) of every sample of `run.record.samples`.
    pub charts: Vec<usize>,
    pub route: Route,
    pub stages: Vec<StageRun>,
    pub handovers: Vec<Handover>,
    /// The smallest distance from the path (densified to a quarter cell) to an occupied,
    /// unknown or outside cell of the map.
    pub closest_to_blocked: f64,
}

/// A scene's goal and robots on an atlas.
#[derive(Debug)]
pub struct AtlasMission<'a> {
    atlas: &'a Atlas,
    goal: C64,
    robots: Vec<RobotSpec>,
    routes: Vec<Route>,
    navs: Vec<StageNavigation<'a>>,
    sim: SimParams,
    params: MissionParams,
}

impl<'a> AtlasMission<'a> {
    /// The mission of `scene` on `atlas` (built from the scene's grid), default [`MissionParams`].
    pub fn from_scene(atlas: &'a Atlas, scene: &Scene) -> Result<Self, MissionError> {
        Self::with_params(atlas, scene, MissionParams::default())
    }

    /// Plans every robot's route (errors name the robot) and builds the navigation function of
    /// every stage once (stages shared by several robots share it).
    pub fn with_params(
        atlas: &'a Atlas,
        scene: &Scene,
        params: MissionParams,
    ) -> Result<Self, MissionError> {
        let navigation = scene
            .navigation
            .as_ref()
            .ok_or(MissionError::NoNavigation)?;
        params.validate()?;
        let sim = params.sim_params(&scene.simulation);
        sim.validate().map_err(MissionError::Simulation)?;
        let k = exponent_from_spec(navigation.k)?;
        let routes = scene
            .robots
            .iter()
            .enumerate()
            .map(|(index, robot)| {
                atlas
                    .route(robot.start, navigation.goal)
                    .map_err(|error| MissionError::Robot {
                        index,
                        error: RobotError::Route(error),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut keys: Vec<(usize, C64)> = Vec::new();
        for stage in routes.iter().flat_map(|r| &r.stages) {
            if !keys.contains(&(stage.chart, stage.goal)) {
                keys.push((stage.chart, stage.goal));
            }
        }
        if scene.robots.iter().any(|r| r.unicycle.is_some()) {
            for &(chart, _) in &keys {
                atlas.charts[chart].map.prepare_second_derivative();
            }
        }
        let navs = keys
            .par_iter()
            .map(|&(chart, goal)| stage_navigation(atlas, chart, goal, navigation.function, k))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(AtlasMission {
            atlas,
            goal: navigation.goal,
            robots: scene.robots.clone(),
            routes,
            navs,
            sim,
            params,
        })
    }

    pub fn atlas(&self) -> &'a Atlas {
        self.atlas
    }

    /// The workspace goal.
    pub fn goal(&self) -> C64 {
        self.goal
    }

    pub fn robots(&self) -> &[RobotSpec] {
        &self.robots
    }

    /// The route of `robots[index]`.
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn route(&self, index: usize) -> &Route {
        &self.routes[index]
    }

    /// Every stage's navigation function, one per distinct (chart, local goal).
    pub fn stage_navigations(&self) -> &[StageNavigation<'a>] {
        &self.navs
    }

    /// The navigation function of the stage on `chart` towards `goal`.
    pub fn stage_navigation(&self, chart: usize, goal: C64) -> Option<&StageNavigation<'a>> {
        self.navs
            .iter()
            .find(|n| n.chart == chart && n.goal == goal)
    }

    pub fn sim_params(&self) -> &SimParams {
        &self.sim
    }

    /// How `run` (one of [`AtlasMission::run`]'s) ended: judged on its last stage, with the
    /// time of the whole run; on the whole run if it stopped before its last stage (the time
    /// limit at a hand-over).
    pub fn verdict(&self, run: &ChartedRun) -> Verdict {
        let last = run.stages.last().expect("a run has a stage");
        let nav = self
            .stage_navigation(last.chart, last.goal)
            .expect("every stage's navigation is built with the mission");
        if !run.run.summary.reached_goal && last.ball > 0.0 {
            return Verdict::of(&run.run, &nav.nav, &nav.critical, &self.sim);
        }
        let mut verdict = Verdict::of(&last.run, &nav.nav, &nav.critical, &self.sim);
        verdict.time += last.t_start;
        verdict
    }

    /// Runs every robot (in parallel) in scene order; the first failing robot is the error.
    pub fn run(&self) -> Result<Vec<ChartedRun>, MissionError> {
        self.run_observed(&|_, _| Flow::Continue)
    }

    /// [`Self::run`], reporting every accepted step of `robots[i]` as `observer(i, progress)`
    /// with times counted from the robot's start.
    pub fn run_observed(
        &self,
        observer: &(dyn Fn(usize, &Progress<'_>) -> Flow + Sync),
    ) -> Result<Vec<ChartedRun>, MissionError> {
        (0..self.robots.len())
            .into_par_iter()
            .with_max_len(1)
            .map(|index| self.run_robot_observed(index, observer))
            .collect()
    }

    /// Runs `robots[index]` alone.
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn run_robot(&self, index: usize) -> Result<ChartedRun, MissionError> {
        self.run_robot_observed(index, &|_, _| Flow::Continue)
    }

    fn run_robot_observed(
        &self,
        index: usize,
        observer: &(dyn Fn(usize, &Progress<'_>) -> Flow + Sync),
    ) -> Result<ChartedRun, MissionError> {
        let robot = self.robots[index];
        let route = &self.routes[index];
        let fail = |error: RobotError| MissionError::Robot { index, error };
        let mut state = Start::from(robot.start);
        let mut pose = robot.unicycle.map(|u| (u.heading, 0.0));
        let mut t0 = 0.0;
        let mut stages: Vec<StageRun> = Vec::new();
        let mut handovers = Vec::new();
        // Set when the time runs out exactly at a hand-over.
        let mut out_of_time = false;
        for (si, stage) in route.stages.iter().enumerate() {
            let last = si + 1 == route.stages.len();
            let nav = &self
                .stage_navigation(stage.chart, stage.goal)
                .expect("every stage's navigation is built with the mission")
                .nav;
            let law = stage_model(self.atlas, route, si, &robot, self.params.slowdown_fraction)
                .map_err(|e| fail(e.into()))?;
            let mut sim = self.sim.clone();
            sim.t_max = self.sim.t_max - t0;
            if sim.t_max <= 0.0 {
                out_of_time = true;
                break;
            }
            let simulator = Simulator::new(nav, law, sim).map_err(|e| fail(e.into()))?;
            let ball = if last { 0.0 } else { stage.ball };
            let mut observe = |p: &Progress<'_>| {
                if hands_over(route, si, p.sample.x) {
                    return Flow::Stop;
                }
                let sample = Sample {
                    t: p.sample.t + t0,
                    ..*p.sample
                };
                let shifted = Progress {
                    sample: &sample,
                    t_max: self.sim.t_max,
                    ..*p
                };
                observer(index, &shifted)
            };
            let entry_pose = pose;
            let record = match pose {
                Some((heading, speed)) => simulator.run_pose_observed(
                    Pose {
                        position: state.position,
                        heading,
                    },
                    speed,
                    &mut observe,
                ),
                None => simulator.run_observed(state, &mut observe),
            }
            .map_err(|e| fail(e.into()))?;
            let summary = RunSummary::of(&record, self.params.lyapunov_rtol);
            let end = *record.last();
            let switched = record.stop == StopReason::Cancelled && hands_over(route, si, end.x);
            let duration = record.final_time;
            if let (Some(p), Some(u)) = (record.poses.last(), robot.unicycle) {
                // Without an acceleration limit the speed is the law's, not a state.
                let speed = if u.max_acceleration.is_some() {
                    p.v
                } else {
                    0.0
                };
                pose = Some((p.theta, speed));
            }
            // The stage's robot starts where the stage does.
            let mut stage_robot = robot;
            stage_robot.start = state.position;
            if let (Some(u), Some((heading, _))) = (stage_robot.unicycle.as_mut(), entry_pose) {
                u.heading = heading;
            }
            stages.push(StageRun {
                chart: stage.chart,
                goal: stage.goal,
                ball,
                run: RobotRun {
                    index,
                    robot: stage_robot,
                    record,
                    summary,
                },
                t_start: t0,
                first_sample: 0,
            });
            t0 += duration;
            if !switched {
                break;
            }
            let next = &route.stages[si + 1];
            handovers.push(Handover {
                t: t0,
                from: stage.chart,
                to: next.chart,
                at: end.x,
                local_goal: stage.goal,
                ball: stage.ball,
            });
            state = match robot.model {
                crate::scene::RobotModel::Dynamic => Start {
                    position: end.x,
                    velocity: end.v,
                },
                _ => Start::from(end.x),
            };
        }
        Ok(self.join(index, robot, route.clone(), stages, handovers, out_of_time))
    }

    /// Joins the stages of one robot into a [`ChartedRun`].
    fn join(
        &self,
        index: usize,
        robot: RobotSpec,
        route: Route,
        mut stages: Vec<StageRun>,
        handovers: Vec<Handover>,
        out_of_time: bool,
    ) -> ChartedRun {
        let mut samples = Vec::new();
        let mut poses = Vec::new();
        let mut charts = Vec::new();
        for (si, stage) in stages.iter_mut().enumerate() {
            let record = &stage.run.record;
            let skip = usize::from(si > 0);
            stage.first_sample = samples.len();
            for s in record.samples.iter().skip(skip) {
                samples.push(Sample {
                    t: s.t + stage.t_start,
                    ..*s
                });
                charts.push(stage.chart);
            }
            poses.extend(record.poses.iter().skip(skip).copied());
        }
        let last = stages.last().expect("a route has at least one stage");
        let end = &last.run.record;
        let sum = |f: fn(&RunRecord) -> usize| stages.iter().map(|s| f(&s.run.record)).sum();
        let min_clearance = stages
            .iter()
            .map(|s| s.run.record.overall_min_clearance())
            .fold(f64::INFINITY, f64::min);
        let final_x = samples.last().map_or(robot.start, |s: &Sample| s.x);
        let record = RunRecord {
            start: Start::from(robot.start),
            goal: self.goal,
            stop: if out_of_time {
                StopReason::TimeLimit
            } else {
                end.stop
            },
            final_distance: (final_x - self.goal).norm(),
            min_clearance: vec![min_clearance],
            final_time: last.t_start + end.final_time,
            accepted_steps: sum(|r| r.accepted_steps),
            rejected_steps: sum(|r| r.rejected_steps),
            unsafe_steps: sum(|r| r.unsafe_steps),
            evaluations: sum(|r| r.evaluations),
            samples,
            poses,
        };
        let reached = stages.len() == route.stages.len() && end.reached_goal();
        let mut summary = RunSummary::of(&record, self.params.lyapunov_rtol);
        summary.reached_goal = reached;
        summary.clearance.clear();
        summary.lyapunov = worst_check(stages.iter().map(|s| &s.run.summary.lyapunov));
        let closest_to_blocked = closest_to_blocked(self.atlas, &record.samples);
        ChartedRun {
            run: RobotRun {
                index,
                robot,
                record,
                summary,
            },
            charts,
            route,
            stages,
            handovers,
            closest_to_blocked,
        }
    }
}

/// φ∘T on `chart` towards `goal`: the scene's function; for Koditschek–Rimon the scene's k if
/// its critical-point check passes on this chart, else the smallest larger candidate that does.
pub(crate) fn stage_navigation(
    atlas: &Atlas,
    chart: usize,
    goal: C64,
    function: FunctionKind,
    k: u32,
) -> Result<StageNavigation<'_>, MissionError> {
    let map = &atlas.charts[chart].map;
    let params = CriticalPointParams::default();
    let mut nav = PulledBack::with_function(map, goal, function, k)?;
    let mut critical = check_critical_points(nav.sphere_function(), &params);
    if !critical.ok && function == FunctionKind::KoditschekRimon {
        let larger: Vec<u32> = EXPONENT_CANDIDATES
            .iter()
            .copied()
            .filter(|&c| c > k)
            .collect();
        let choice = choose_exponent(map.sphere_world(), nav.goal_image().w, &larger, &params)?;
        if let Some(better) = choice.exponent {
            nav.set_exponent(better)?;
            critical = check_critical_points(nav.sphere_function(), &params);
        }
    }
    Ok(StageNavigation {
        chart,
        goal,
        nav,
        critical,
    })
}

/// The check that failed (the largest increase relative to its tolerance), else the last.
fn worst_check<'c>(checks: impl Iterator<Item = &'c LyapunovCheck>) -> LyapunovCheck {
    let mut worst: Option<&LyapunovCheck> = None;
    for c in checks {
        let score =
            |c: &LyapunovCheck| (!c.non_increasing, c.max_increase / c.tolerance.max(1e-300));
        worst = match worst {
            Some(w) if score(w) >= score(c) => Some(w),
            _ => Some(c),
        };
    }
    worst.cloned().expect("a run has at least one stage")
}

/// The smallest distance from the path through `samples` (densified to a quarter cell) to a
/// blocked cell of the atlas's map.
fn closest_to_blocked(atlas: &Atlas, samples: &[Sample]) -> f64 {
    let step = 0.25 * atlas.grid.resolution();
    let mut closest = samples
        .first()
        .map_or(f64::INFINITY, |s| atlas.field.distance_to_blocked(s.x));
    for pair in samples.windows(2) {
        let (a, b) = (pair[0].x, pair[1].x);
        let n = ((b - a).norm() / step).ceil().max(1.0) as usize;
        for j in 1..=n {
            let p = a + (b - a) * (j as f64 / n as f64);
            closest = closest.min(atlas.field.distance_to_blocked(p));
        }
    }
    closest
}
