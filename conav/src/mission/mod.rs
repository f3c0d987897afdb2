//! Missions: a scene's robots driven to its goal on one conformal map, with the checks that
//! make the result trustworthy.
//!
//! * [`params`] — [`MissionParams`]: integration and verification settings with defaults.
//! * [`error`] — [`MissionError`], naming the robot (`robots[2]`).
//! * [`lyapunov`] — [`LyapunovCheck`]: is V non-increasing along the samples, up to a tolerance.
//! * [`outcome`] — [`RobotRun`] and [`RunSummary`]: one robot's record and its summary.
//! * [`arrival`] — [`Verdict`]: how a run that did not arrive ended (time limit, flat field,
//!   saddle, spurious minimum) and what to change in the scene.
//! * [`atlas`] — [`AtlasMission`]: the same robots through an atlas of charts, stage by stage
//!   (rooms behind doors, long corridors), [`ChartedRun`] with the chart of every sample.
//! * [`stage`] — one stage on an atlas: its law and the hand-over rule (one copy for both).
//! * [`atlas_control`] — [`AtlasController`]: the real-time controller on an atlas (state →
//!   command and chart, hand-overs), on [`AtlasStages`] (route + every stage's function).
//! * [`plan`] — [`Mission`]: the navigation function built once, robots run in parallel,
//!   the critical-point check of the exponent.
//! * [`paths`] — [`PathReport`]: path length vs the shortest path, time vs shortest / speed.
//! * [`timing`] — self-measurement of (T, T′), control-query and inverse times on this machine.
//!
//! # Example
//!
//! ```
//! use conav::conformal::{ConformalMap, KoebeParams};
//! use conav::mission::Mission;
//! use conav::navigation::CriticalPointParams;
//! use conav::scene::Scene;
//!
//! let scene = Scene::from_toml_str(r#"
//!     [workspace]
//!     boundary = { shape = "ellipse", center = [0, 0], semi_axes = [1.5, 1.0] }
//!     center = [0.0, 0.0]
//!     [[obstacles]]
//!     shape = "ellipse"
//!     center = [0.5, 0.0]
//!     semi_axes = [0.1, 0.3]
//!     [navigation]
//!     goal = [0.0, 0.0]
//!     [[robots]]
//!     model = "kinematic"
//!     start = [1.0, 0.1]
//!     [[robots]]
//!     model = "dynamic"
//!     start = [1.0, 0.1]
//!     damping = 3.2
//!     [[robots]]
//!     model = "kinematic"
//!     start = [1.0, 0.1]
//!     speed = 0.5
//! "#, "example")?;
//! let map = ConformalMap::compute(&scene.region, scene.center, &KoebeParams::default(), &mut |_| {})?;
//! let mut mission = Mission::from_scene(&map, &scene)?;
//! let critical = mission.check_critical_points(&CriticalPointParams::default());
//! assert!(critical.ok && critical.saddles.len() == 1);
//! for run in mission.run()? {
//!     let s = &run.summary;
//!     assert!(s.reached_goal && s.min_clearance > 0.0 && s.lyapunov.non_increasing);
//! }
//! // Another goal: T is evaluated there once, the map is reused. Behind the obstacle, φ is
//! // flat near 1 at the start (k = 6): the speed-normalised robot arrives in about 5 time
//! // units; on the plain gradient law (`law = "gradient"`; a kinematic robot with no `law`
//! // is speed-normalised) a kinematic and the dynamic robot would need about 300 and 1000.
//! mission.set_goal(conav::C64::new(-0.6, 0.3))?;
//! assert!(mission.run_robot(2)?.summary.verified());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod arrival;
pub mod atlas;
pub mod atlas_control;
pub mod error;
pub mod lyapunov;
pub mod outcome;
pub mod params;
pub mod paths;
pub mod plan;
pub mod stage;
pub mod timing;

pub use arrival::{Ending, Verdict, passing_exponent};
pub use atlas::{AtlasMission, ChartedRun, Handover, StageRun};
pub use atlas_control::{AtlasCommand, AtlasControlError, AtlasController, AtlasStages};
pub use error::{MissionError, RobotError};
pub use lyapunov::LyapunovCheck;
pub use outcome::{BoundaryClearance, RobotRun, RunSummary};
pub use params::{
    DEFAULT_LYAPUNOV_RTOL, DEFAULT_SLOWDOWN_FRACTION, MissionParams, exponent_from_spec,
};
pub use paths::{DEFAULT_SHORTEST_FRACTION, PathReport, path_length};
pub use plan::Mission;
pub use timing::{Timing, TimingParams};
