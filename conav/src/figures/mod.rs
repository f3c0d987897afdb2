//! The reference paper's figures, built from a map, a navigation function and mission runs on
//! top of [`crate::plot`]. Every function returns plain figures; saving is the caller's job.
//!
//! * [`workspace`] — level sets of φ∘T, labelled obstacles and trajectories in the workspace
//!   (Figs. 2, 4); on a grid map with its occupied cells.
//! * [`cells`] — a grid map's blocked cells drawn over a workspace figure.
//! * [`sphere`] — level sets of φ and the trajectories mapped through T (Fig. 3).
//! * [`sweep`] — the boundaries after each step of the first Koebe sweep (Fig. 1).
//! * [`polar`] — a polar grid around z_c and its image under T.
//! * [`levels`] — contour levels that show the structure of a navigation function.
//! * [`trajectory`] — trajectories as smooth polylines (cubic Hermite between samples).
//! * [`set`] — [`FigureSet`]: several figures owned together, drawn as a [`crate::plot::Panel`].
//! * [`error`] — [`FigureError`].
//! * `draw` (private) — boundaries, markers and labels shared by the figures.
//!
//! # Example
//!
//! ```
//! use conav::conformal::{ConformalMap, KoebeParams};
//! use conav::figures::*;
//! use conav::mission::Mission;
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
//! "#, "example")?;
//! // The first-sweep panel comes with the map it recorded.
//! let (map, sweep) = first_sweep(&scene.region, scene.center, &KoebeParams::default(), &SweepParams::default())?;
//! assert_eq!(sweep.figures.len(), 1 + 2);
//! let mission = Mission::from_scene(&map, &scene)?;
//! let runs = mission.run()?;
//! let params = NavigationFigureParams { grid: 120, ..Default::default() }.with_title("Workspace");
//! let workspace = workspace_figure(mission.navigation(), &runs, &params)?;
//! let sphere = sphere_world_figure(mission.navigation(), &runs, &params)?;
//! let grid = polar_grid(&map, &PolarGridParams::default())?;
//! assert!(workspace.to_svg_string()?.contains("kinematic"));
//! assert!(sphere.to_png_bytes()?.len() > 0 && grid.panel().to_svg_string().is_ok());
//! // Saving is the caller's: workspace.save(dir, "workspace"), sweep.save(dir, "sweep"), …
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod cells;
mod draw;
pub mod error;
pub mod levels;
pub mod polar;
pub mod set;
pub mod sphere;
pub mod sweep;
pub mod trajectory;
pub mod workspace;

pub use cells::blocked_cells;
pub use draw::robot_label;
pub use error::FigureError;
pub use levels::{DEFAULT_LEVEL_COUNT, navigation_levels};
pub use polar::{PolarGridParams, polar_grid};
pub use set::FigureSet;
pub use sphere::sphere_world_figure;
pub use sweep::{FirstSweep, SweepParams, SweepStep, first_sweep};
pub use trajectory::{densify, mapped_trajectory};
pub use workspace::{NavigationFigureParams, workspace_figure, workspace_figure_on_grid};
