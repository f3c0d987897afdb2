//! The reference paper's figures, built from a map, a navigation function and mission runs on
//! top of [`crate::plot`]. Every function returns plain figures; saving is the caller's job.
//!
//! * [`workspace`] — level sets of φ∘T, obstacles and trajectories in the workspace (Figs. 2, 4).
//! * [`sphere`] — level sets of φ and the trajectories mapped through T (Fig. 3).
//! * [`sweep`] — the boundaries after each step of the first Koebe sweep (Fig. 1).
//! * [`polar`] — a polar grid around z_c and its image under T.
//! * [`levels`] — contour levels that show the structure of a navigation function.
//! * [`trajectory`] — trajectories as smooth polylines (cubic Hermite between samples).
//! * [`set`] — [`FigureSet`]: several figures owned together, drawn as a [`crate::plot::Panel`].
//! * [`error`] — [`FigureError`].
//! * `draw` (private) — boundaries, markers and labels shared by the figures.

mod draw;
pub mod error;
pub mod levels;
pub mod polar;
pub mod set;
pub mod sphere;
pub mod sweep;
pub mod trajectory;
pub mod workspace;

pub use draw::robot_label;
pub use error::FigureError;
pub use levels::{DEFAULT_LEVEL_COUNT, navigation_levels};
pub use polar::{PolarGridParams, polar_grid};
pub use set::FigureSet;
pub use sphere::sphere_world_figure;
pub use sweep::{FirstSweep, SweepParams, SweepStep, first_sweep};
pub use trajectory::{densify, mapped_trajectory};
pub use workspace::{NavigationFigureParams, workspace_figure};
