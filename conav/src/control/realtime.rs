//! [`Controller`]: the call a real robot's control loop makes — from the current state (pose
//! or position, velocity) to the command with the limits applied. Allocation-free and about a
//! microsecond per call (one evaluation of T and T′, and T″ for a unicycle), so a 1 kHz loop
//! spends ~0.1 % of its period here (measured in `benches/control.rs`).
//!
//! ```
//! use conav::C64;
//! use conav::control::{Command, Controller, Pose, RobotState, Unicycle};
//! use conav::navigation::{PulledBack, testing::EccentricAnnulus};
//!
//! let map = EccentricAnnulus::new(0.3, 0.4); // any Transformation: a ConformalMap in practice
//! let nav = PulledBack::new(&map, C64::new(-0.5, 0.3), 6)?;
//! let robot = Unicycle::new(0.5, 2.0)?;
//! let controller = Controller::new(&nav, robot.into())?;
//! let mut pose = Pose { position: C64::new(0.85, 0.01), heading: 0.0 };
//! let dt = 1e-3;
//! for _ in 0..1000 {
//!     let Command::Unicycle { v, omega } = controller.command(RobotState::Pose { pose, speed: 0.0 }, dt)?
//!     else { unreachable!() };
//!     assert!(v.abs() <= 0.5 && omega.abs() <= 2.0);
//!     pose.position += dt * v * C64::from_polar(1.0, pose.heading);
//!     pose.heading += dt * omega;
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::model::{Dynamic, Kinematic, RobotModel};
use super::unicycle::{Pose, UnicycleLaw};
use crate::C64;
use crate::navigation::PulledBack;
use crate::transform::{EvalError, Transformation};

/// A robot's measured state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RobotState {
    /// A point robot (kinematic or dynamic): position and velocity.
    Point { position: C64, velocity: C64 },
    /// A differential-drive robot: pose and current forward speed.
    Pose { pose: Pose, speed: f64 },
}

/// What to send to the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// Kinematic: the velocity ẋ.
    Velocity(C64),
    /// Dynamic: the force m ẍ.
    Force(C64),
    /// Unicycle: forward speed and turn rate.
    Unicycle { v: f64, omega: f64 },
}

/// A control call that cannot be answered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ControllerError {
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error("a {model} robot needs a {needs} state")]
    WrongState {
        model: &'static str,
        needs: &'static str,
    },
}

/// A robot model bound to a navigation function, answering [`Controller::command`].
#[derive(Debug)]
pub enum Controller<'n, 'a, T: Transformation + ?Sized> {
    Kinematic {
        nav: &'n PulledBack<'a, T>,
        law: Kinematic,
        /// |ẋ| is scaled down to at most this (a positive factor: same path, same guarantee).
        max_speed: Option<f64>,
    },
    Dynamic {
        nav: &'n PulledBack<'a, T>,
        law: Dynamic,
    },
    Unicycle(UnicycleLaw<'n, PulledBack<'a, T>>),
}

impl<'n, 'a, T: Transformation + ?Sized> Controller<'n, 'a, T> {
    /// Binds `model` to `nav` (for a unicycle with a final heading, measures the hand-over
    /// ball: a few dozen evaluations, and the first T″ evaluation builds its sum).
    pub fn new(nav: &'n PulledBack<'a, T>, model: RobotModel) -> Result<Self, EvalError> {
        Ok(match model {
            RobotModel::Kinematic(law) => Controller::Kinematic {
                nav,
                law,
                max_speed: None,
            },
            RobotModel::Dynamic(law) => Controller::Dynamic { nav, law },
            RobotModel::Unicycle(u) => {
                let law = u.bind(nav)?;
                // Build T″'s evaluator now, not in the first control period.
                nav.map().eval2(nav.goal())?;
                Controller::Unicycle(law)
            }
        })
    }

    /// A kinematic controller's speed limit (ignored by the other models).
    pub fn with_max_speed(mut self, limit: f64) -> Self {
        if let Controller::Kinematic { max_speed, .. } = &mut self {
            *max_speed = Some(limit);
        }
        self
    }

    /// The command for `state`; `dt` is the control period (used by a unicycle's acceleration
    /// limit). Allocation-free.
    #[inline]
    pub fn command(&self, state: RobotState, dt: f64) -> Result<Command, ControllerError> {
        match (self, state) {
            (
                Controller::Kinematic {
                    nav,
                    law,
                    max_speed,
                },
                RobotState::Point { position, .. },
            ) => {
                let mut u = law.query(nav, position)?.u;
                if let Some(limit) = max_speed {
                    let speed = u.norm();
                    if speed > *limit {
                        u *= limit / speed;
                    }
                }
                Ok(Command::Velocity(u))
            }
            (Controller::Dynamic { nav, law }, RobotState::Point { position, velocity }) => {
                Ok(Command::Force(law.query(nav, position, velocity)?.u))
            }
            (Controller::Unicycle(law), RobotState::Pose { pose, speed }) => {
                let c = law.command(pose, speed, dt)?;
                Ok(Command::Unicycle {
                    v: c.v,
                    omega: c.omega,
                })
            }
            (Controller::Unicycle(_), _) => Err(ControllerError::WrongState {
                model: "unicycle",
                needs: "pose",
            }),
            (Controller::Kinematic { .. }, _) => Err(ControllerError::WrongState {
                model: "kinematic",
                needs: "point",
            }),
            (Controller::Dynamic { .. }, _) => Err(ControllerError::WrongState {
                model: "dynamic",
                needs: "point",
            }),
        }
    }
}
