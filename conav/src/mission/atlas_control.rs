//! [`AtlasController`]: the real-time controller of one robot on an [`Atlas`] — the call a
//! robot's control loop makes, from its measured state to its command and the chart in use,
//! handing over from chart to chart as [`super::AtlasMission`] does in simulation.
//!
//! ```text
//! AtlasStages::new(atlas, robot, navigation)       once (route + every stage's φ_i∘T_i)
//!     route: charts C₀ … C_n, local goals g_i, switching balls B(g_i, ρ_i)
//!     per stage: φ_i∘T_i towards g_i (AtlasMission's stage_navigation), the law of the stage
//!                (mission::stage: slow-down radius, speed floor)
//! stages.controller()                              once (a one-map Controller per stage)
//! controller.command(state, dt)                    every period:
//!     x in B(g_i, ρ_i), i < n  ⇒  i ← i + 1        (mission::stage::hands_over; never back)
//!     chart C_i's cell in the ChartIndex           (a state C_i cannot hold is an error)
//!     Controller_i.command(state, dt)              (today's one-map query)
//! ```
//!
//! The stage index only increases: a robot pushed out of its chart gets an error naming the
//! charts that do hold it, and the caller plans again from there ([`AtlasStages::replan`]),
//! which keeps the composition's guarantees (see [`crate::atlas`]).
//!
//! Cost: building the stages costs what [`super::AtlasMission`] spends per robot (a
//! navigation function and its critical-point check per stage, milliseconds each); a command
//! is one index lookup (a few nanoseconds) plus the one-map query (`benches/atlas.rs`).

use super::atlas::{StageNavigation, stage_navigation};
use super::error::MissionError;
use super::params::{MissionParams, exponent_from_spec};
use super::stage::{hands_over, stage_model};
use crate::C64;
use crate::atlas::{Atlas, AtlasError, Route};
use crate::conformal::ConformalMap;
use crate::control::{Command, ControlError, Controller, ControllerError, RobotModel, RobotState};
use crate::scene::{NavigationSpec, RobotSpec, Scene};
use crate::transform::EvalError;
use rayon::prelude::*;
use std::time::Instant;

/// Why an atlas controller could not be set up or answer.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AtlasControlError {
    /// The navigation settings or a stage's navigation function.
    #[error("{0}")]
    Mission(#[from] MissionError),
    /// No route from the start to the goal.
    #[error("route: {0}")]
    Route(AtlasError),
    /// The robot's settings are invalid for the law of a stage.
    #[error("stage {stage} (chart {chart}): controller: {error}")]
    Law {
        stage: usize,
        chart: usize,
        error: ControlError,
    },
    /// A unicycle's law could not be bound to a stage's navigation function.
    #[error("stage {stage} (chart {chart}): binding the unicycle law: {error}")]
    Bind {
        stage: usize,
        chart: usize,
        error: EvalError,
    },
    /// The measured state has a NaN or infinite component.
    #[error("the state is not finite: {state:?}")]
    NotFinite { state: RobotState },
    /// The position lies outside the current stage's chart.
    #[error(
        "position ({x}, {y}) is outside chart {chart}, the chart of stage {stage}; {where_}",
        x = .point.re,
        y = .point.im,
        where_ = describe_holding(.holding)
    )]
    OutsideChart {
        point: C64,
        stage: usize,
        chart: usize,
        /// The charts that hold the point (empty: outside every chart).
        holding: Vec<usize>,
    },
    /// The one-map controller of the stage refused the state (a state of the wrong kind).
    #[error("stage {stage} (chart {chart}): {error}")]
    Command {
        stage: usize,
        chart: usize,
        error: ControllerError,
    },
}

fn describe_holding(holding: &[usize]) -> String {
    if holding.is_empty() {
        "it is outside every chart of the atlas (outside the free space kept for the robot's radius)"
            .to_string()
    } else {
        format!("it lies in chart(s) {holding:?}: plan again from here (AtlasStages::replan)")
    }
}

/// A robot's route through an atlas with every stage's navigation function and law, built once;
/// [`AtlasStages::controller`] binds the real-time controller to it.
#[derive(Debug)]
pub struct AtlasStages<'a> {
    atlas: &'a Atlas,
    robot: RobotSpec,
    navigation: NavigationSpec,
    params: MissionParams,
    route: Route,
    /// Per stage, in route order.
    navs: Vec<StageNavigation<'a>>,
    models: Vec<RobotModel>,
    build_seconds: f64,
}

impl<'a> AtlasStages<'a> {
    /// The stages of `robot` (from `robot.start`) towards `navigation.goal`: the route, the
    /// navigation function of every stage (built in parallel, as [`super::AtlasMission`] builds
    /// them) and its law; `params.slowdown_fraction` sets the last stage's slow-down radius.
    pub fn new(
        atlas: &'a Atlas,
        robot: &RobotSpec,
        navigation: &NavigationSpec,
        params: &MissionParams,
    ) -> Result<Self, AtlasControlError> {
        Self::planned(atlas, robot, navigation, params, &[])
    }

    /// The stages of `scene.robots[index]` towards the scene's goal, default [`MissionParams`].
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn from_scene(
        atlas: &'a Atlas,
        scene: &Scene,
        index: usize,
    ) -> Result<Self, AtlasControlError> {
        let navigation = scene
            .navigation
            .as_ref()
            .ok_or(MissionError::NoNavigation)?;
        Self::new(
            atlas,
            &scene.robots[index],
            navigation,
            &MissionParams::default(),
        )
    }

    /// The stages from a new start (the robot's other settings, the goal and the parameters
    /// kept), reusing the navigation functions of stages the new route shares with this one.
    pub fn replan(&self, start: C64) -> Result<AtlasStages<'a>, AtlasControlError> {
        let mut robot = self.robot;
        robot.start = start;
        Self::planned(
            self.atlas,
            &robot,
            &self.navigation,
            &self.params,
            &self.navs,
        )
    }

    fn planned(
        atlas: &'a Atlas,
        robot: &RobotSpec,
        navigation: &NavigationSpec,
        params: &MissionParams,
        built: &[StageNavigation<'a>],
    ) -> Result<Self, AtlasControlError> {
        let t0 = Instant::now();
        params.validate()?;
        let k = exponent_from_spec(navigation.k)?;
        let route = atlas
            .route(robot.start, navigation.goal)
            .map_err(AtlasControlError::Route)?;
        let models = (0..route.stages.len())
            .map(|i| {
                stage_model(atlas, &route, i, robot, params.slowdown_fraction).map_err(|error| {
                    AtlasControlError::Law {
                        stage: i,
                        chart: route.stages[i].chart,
                        error,
                    }
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        if matches!(models[0], RobotModel::Unicycle(_)) {
            for s in &route.stages {
                atlas.charts[s.chart].map.prepare_second_derivative();
            }
        }
        let navs = route
            .stages
            .par_iter()
            .map(|s| {
                match built
                    .iter()
                    .find(|n| n.chart == s.chart && n.goal == s.goal)
                {
                    Some(n) => Ok(StageNavigation {
                        chart: n.chart,
                        goal: n.goal,
                        nav: n.nav.clone(),
                        critical: n.critical.clone(),
                    }),
                    None => stage_navigation(atlas, s.chart, s.goal, navigation.function, k),
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(AtlasStages {
            atlas,
            robot: *robot,
            navigation: *navigation,
            params: params.clone(),
            route,
            navs,
            models,
            build_seconds: t0.elapsed().as_secs_f64(),
        })
    }

    pub fn atlas(&self) -> &'a Atlas {
        self.atlas
    }

    pub fn robot(&self) -> &RobotSpec {
        &self.robot
    }

    pub fn route(&self) -> &Route {
        &self.route
    }

    /// The navigation function of every stage, in route order.
    pub fn stage_navigations(&self) -> &[StageNavigation<'a>] {
        &self.navs
    }

    /// The law of every stage, in route order.
    pub fn models(&self) -> &[RobotModel] {
        &self.models
    }

    /// Wall time of [`AtlasStages::new`] (route and navigation functions).
    pub fn build_seconds(&self) -> f64 {
        self.build_seconds
    }

    /// The real-time controller on these stages, at the first stage (a one-map controller per
    /// stage; for a unicycle each binding measures its final-pose ball).
    pub fn controller(&self) -> Result<AtlasController<'_, 'a>, AtlasControlError> {
        let controllers = self
            .navs
            .iter()
            .zip(&self.models)
            .enumerate()
            .map(|(i, (n, &model))| {
                Controller::new(&n.nav, model).map_err(|error| AtlasControlError::Bind {
                    stage: i,
                    chart: n.chart,
                    error,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(AtlasController {
            stages: self,
            controllers,
            stage: 0,
        })
    }
}

/// What [`AtlasController::command`] answers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtlasCommand {
    pub command: Command,
    /// The chart whose navigation function gave the command (index into [`Atlas::charts`]).
    pub chart: usize,
    /// The stage of the route (index into [`Route::stages`]).
    pub stage: usize,
    /// Whether this call handed over from the previous stage.
    pub switched: bool,
}

/// One robot's real-time controller on an atlas: the current stage and a one-map
/// [`Controller`] per stage (see the module doc).
#[derive(Debug)]
pub struct AtlasController<'s, 'a> {
    stages: &'s AtlasStages<'a>,
    controllers: Vec<Controller<'s, 'a, ConformalMap>>,
    stage: usize,
}

impl<'s, 'a> AtlasController<'s, 'a> {
    /// The current stage (index into the route's stages).
    pub fn stage(&self) -> usize {
        self.stage
    }

    /// The chart of the current stage.
    pub fn chart(&self) -> usize {
        self.stages.route.stages[self.stage].chart
    }

    pub fn stages(&self) -> &'s AtlasStages<'a> {
        self.stages
    }

    /// The command for `state` (`dt` the control period, as [`Controller::command`]): hands
    /// over to the next stage first if the position is in the current stage's switching ball
    /// (at most one hand-over per call), then answers with the current stage's controller.
    /// Allocation-free except on errors.
    #[inline]
    pub fn command(
        &mut self,
        state: RobotState,
        dt: f64,
    ) -> Result<AtlasCommand, AtlasControlError> {
        let x = match state {
            RobotState::Point { position, velocity } => {
                if !(finite(position) && finite(velocity)) {
                    return Err(AtlasControlError::NotFinite { state });
                }
                position
            }
            RobotState::Pose { pose, speed } => {
                if !(finite(pose.position) && pose.heading.is_finite() && speed.is_finite()) {
                    return Err(AtlasControlError::NotFinite { state });
                }
                pose.position
            }
        };
        let route = &self.stages.route;
        let switched = hands_over(route, self.stage, x);
        if switched {
            self.stage += 1;
        }
        let stage = self.stage;
        let chart = route.stages[stage].chart;
        let atlas = self.stages.atlas;
        let outside = || AtlasControlError::OutsideChart {
            point: x,
            stage,
            chart,
            holding: atlas.charts_at(x).into_iter().map(|(c, _)| c).collect(),
        };
        // The index rules out cells the chart does not reach; in the others the map's checked
        // evaluation decides (exactly, near the boundary).
        match atlas.index.cover(x, chart) {
            None => return Err(outside()),
            Some(None) if atlas.charts[chart].clearance(x) <= 0.0 => return Err(outside()),
            Some(_) => {}
        }
        let command = match self.controllers[stage].command(state, dt) {
            Ok(command) => command,
            Err(ControllerError::Eval(EvalError::OutsideWorkspace { .. })) => {
                return Err(outside());
            }
            Err(error) => {
                return Err(AtlasControlError::Command {
                    stage,
                    chart,
                    error,
                });
            }
        };
        Ok(AtlasCommand {
            command,
            chart,
            stage,
            switched,
        })
    }
}

fn finite(z: C64) -> bool {
    z.re.is_finite() && z.im.is_finite()
}
