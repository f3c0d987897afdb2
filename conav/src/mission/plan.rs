//! [`Mission`]: a scene's goal and robots on a built conformal map.
//!
//! ```text
//! ConformalMap (solved once) ──► PulledBack φ∘T (T(goal) once) ──► per robot, in parallel:
//!     RobotSpec ──► Kinematic (speed-normalised if `speed`) | Dynamic (m, λ) ──► Simulator::run
//!     ──► RunRecord + RunSummary (arrival, clearances, work, Lyapunov check)
//! ```
//!
//! Moving the goal re-evaluates T at the new goal only; the map is never rebuilt. The exponent k
//! of the scene is checked for spurious critical points on the sphere world with
//! [`Mission::check_critical_points`] (the paper's k = 6 is not universal, see MATH-NOTES).

use super::error::{MissionError, RobotError};
use super::outcome::{RobotRun, RunSummary};
use super::params::{MissionParams, exponent_from_spec};
use crate::C64;
use crate::conformal::ConformalMap;
use crate::control::{self, Dynamic, Kinematic, Pose, SpeedProfile, Unicycle};
use crate::navigation::{
    CriticalPointParams, CriticalPointReport, PulledBack, check_critical_points,
};
use crate::scene::{NavigationSpec, RobotModel, RobotSpec, Scene, SimulationSpec};
use crate::sim::{Flow, Progress, SimParams, Simulator, Start};
use rayon::prelude::*;

/// The robots of a scene, their controllers and the navigation function on one map.
#[derive(Debug)]
pub struct Mission<'m> {
    nav: PulledBack<'m, ConformalMap>,
    robots: Vec<RobotSpec>,
    controllers: Vec<control::RobotModel>,
    sim: SimParams,
    params: MissionParams,
}

impl<'m> Mission<'m> {
    /// The mission of `scene` on `map` (built from `scene.region`), with default
    /// [`MissionParams`]. An error if the scene has no `[navigation]` table.
    pub fn from_scene(map: &'m ConformalMap, scene: &Scene) -> Result<Self, MissionError> {
        let navigation = scene
            .navigation
            .as_ref()
            .ok_or(MissionError::NoNavigation)?;
        Self::new(map, navigation, &scene.robots, &scene.simulation)
    }

    /// The mission with default [`MissionParams`].
    pub fn new(
        map: &'m ConformalMap,
        navigation: &NavigationSpec,
        robots: &[RobotSpec],
        simulation: &SimulationSpec,
    ) -> Result<Self, MissionError> {
        Self::with_params(
            map,
            navigation,
            robots,
            simulation,
            MissionParams::default(),
        )
    }

    /// Builds φ∘T for the goal (one evaluation of T) and every robot's controller; errors name
    /// the robot.
    pub fn with_params(
        map: &'m ConformalMap,
        navigation: &NavigationSpec,
        robots: &[RobotSpec],
        simulation: &SimulationSpec,
        params: MissionParams,
    ) -> Result<Self, MissionError> {
        params.validate()?;
        let sim = params.sim_params(simulation);
        sim.validate().map_err(MissionError::Simulation)?;
        let k = exponent_from_spec(navigation.k)?;
        let nav = PulledBack::with_function(map, navigation.goal, navigation.function, k)?;
        let slowdown_radius = params.slowdown_fraction * map.region().diameter();
        let controllers = robots
            .iter()
            .enumerate()
            .map(|(index, robot)| {
                controller(robot, slowdown_radius).map_err(|error| MissionError::Robot {
                    index,
                    error: error.into(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        // Unicycles need T″: build its evaluator here, not lazily inside the parallel runs
        // (a lazy build that itself runs on rayon, awaited by other rayon tasks, could block).
        if robots.iter().any(|r| r.unicycle.is_some()) {
            map.prepare_second_derivative();
        }
        Ok(Mission {
            nav,
            robots: robots.to_vec(),
            controllers,
            sim,
            params,
        })
    }

    /// Moves the goal: one evaluation of T at `goal`, the map is reused. On error the previous
    /// goal is kept.
    pub fn set_goal(&mut self, goal: C64) -> Result<(), MissionError> {
        Ok(self.nav.set_goal(goal)?)
    }

    /// The pulled-back navigation function φ∘T for the current goal.
    pub fn navigation(&self) -> &PulledBack<'m, ConformalMap> {
        &self.nav
    }

    /// The map T.
    pub fn map(&self) -> &'m ConformalMap {
        self.nav.map()
    }

    /// The workspace goal x_d.
    pub fn goal(&self) -> C64 {
        self.nav.goal()
    }

    /// The robots, in scene order.
    pub fn robots(&self) -> &[RobotSpec] {
        &self.robots
    }

    /// The controller driving `robots[index]`.
    ///
    /// # Panics
    /// If `index` is out of range.
    pub fn controller(&self, index: usize) -> control::RobotModel {
        self.controllers[index]
    }

    /// The simulator settings every robot runs with.
    pub fn sim_params(&self) -> &SimParams {
        &self.sim
    }

    pub fn params(&self) -> &MissionParams {
        &self.params
    }

    /// Runs every robot (in parallel across robots) and returns one [`RobotRun`] per robot in
    /// scene order; the first failing robot in scene order is the error.
    pub fn run(&self) -> Result<Vec<RobotRun>, MissionError> {
        self.run_observed(&|_, _| Flow::Continue)
    }

    /// [`Self::run`], reporting every accepted step of `robots[i]` as `observer(i, progress)`
    /// (called from several threads; [`Flow::Stop`] ends that robot's run as `Cancelled`).
    pub fn run_observed(
        &self,
        observer: &(dyn Fn(usize, &Progress<'_>) -> Flow + Sync),
    ) -> Result<Vec<RobotRun>, MissionError> {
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
    pub fn run_robot(&self, index: usize) -> Result<RobotRun, MissionError> {
        self.run_robot_observed(index, &|_, _| Flow::Continue)
    }

    fn run_robot_observed(
        &self,
        index: usize,
        observer: &(dyn Fn(usize, &Progress<'_>) -> Flow + Sync),
    ) -> Result<RobotRun, MissionError> {
        let robot = self.robots[index];
        let fail = |error: RobotError| MissionError::Robot { index, error };
        let sim = Simulator::new(&self.nav, self.controllers[index], self.sim.clone())
            .map_err(|e| fail(e.into()))?;
        let mut observe = |p: &Progress<'_>| observer(index, p);
        let record = match robot.unicycle {
            Some(u) => sim.run_pose_observed(
                Pose {
                    position: robot.start,
                    heading: u.heading,
                },
                0.0,
                &mut observe,
            ),
            None => sim.run_observed(Start::from(robot.start), &mut observe),
        }
        .map_err(|e| fail(e.into()))?;
        let summary = RunSummary::of(&record, self.params.lyapunov_rtol);
        Ok(RobotRun {
            index,
            robot,
            record,
            summary,
        })
    }

    /// The critical points of φ on the sphere world for the current goal image and exponent:
    /// whether T(goal) is the only minimum (see [`check_critical_points`]).
    pub fn check_critical_points(&self, params: &CriticalPointParams) -> CriticalPointReport {
        check_critical_points(self.nav.sphere_function(), params)
    }
}

/// The controller of one scene robot; `slowdown_radius` for a speed-normalised one.
pub(crate) fn controller(
    robot: &RobotSpec,
    slowdown_radius: f64,
) -> Result<control::RobotModel, control::ControlError> {
    controller_with_floor(robot, slowdown_radius, None)
}

/// [`controller`] with the speed-normalised kinematic law's floor η set (`None`: the default):
/// an atlas stage that ends in a hand-over runs at full speed wherever |∇φ̃| > η c r, however
/// flat its chart's function is near a door.
pub(crate) fn controller_with_floor(
    robot: &RobotSpec,
    slowdown_radius: f64,
    floor: Option<f64>,
) -> Result<control::RobotModel, control::ControlError> {
    Ok(match robot.model {
        RobotModel::Kinematic => {
            let law = Kinematic::new(robot.gain)?;
            match robot.speed {
                None => law.into(),
                Some(speed) => {
                    let mut profile = SpeedProfile::new(speed, slowdown_radius)?;
                    if let Some(floor) = floor {
                        profile = profile.with_floor(floor)?;
                    }
                    law.with_speed(profile).into()
                }
            }
        }
        RobotModel::Dynamic => {
            let law = Dynamic::new(robot.gain, robot.mass, robot.damping)?;
            match robot.speed {
                None => law.into(),
                Some(speed) => law
                    .with_speed(SpeedProfile::new(speed, slowdown_radius)?)
                    .into(),
            }
        }
        RobotModel::Unicycle => {
            let spec = robot.unicycle.ok_or(control::ControlError {
                name: "unicycle",
                value: f64::NAN,
                requirement: "given for a unicycle robot",
            })?;
            let mut law = Unicycle::new(spec.max_speed, spec.max_turn_rate)?
                .reversing(spec.reverse)
                .with_handover_radius(4.0 * slowdown_radius)?;
            if let Some(a) = spec.max_acceleration {
                law = law.with_max_acceleration(a)?;
            }
            if let Some(h) = spec.final_heading {
                law = law.with_final_heading(h)?;
            }
            law.into()
        }
    })
}
