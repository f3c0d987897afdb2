//! Scene files (TOML) and occupancy maps (map_server YAML + image) parsed into validated
//! library types: the only place that reads external configuration.
//!
//! * `spec` (private) — the TOML schema as serde structs with unknown keys denied.
//! * `shapes` (private) — shape tables → [`crate::geometry::Shape`].
//! * [`model`] — [`Scene`] and its parts, [`Scene::load`] and [`Scene::from_toml_str`].
//! * [`error`] — [`SceneError`], naming the file, the field and the problem.
//! * `grid` (private) — `occupancy_map` scenes: the map's free space as the region.
//! * `grown` (private) — `robot_radius`: offset boundaries, merged on a grid where they meet.
//! * `svg` (private) — SVG path data or an SVG file's element flattened into a closed polyline.
//! * [`occupancy_file`] — [`load_occupancy_map`]: map_server YAML → [`crate::occupancy::OccupancyGrid`],
//!   with [`OccupancyFileError`].
//! * [`occupancy_image`] — PGM/PNG decoding and map_server's pixel classification.
//!
//! The format, with defaults (angles in radians, points as `[x, y]`):
//!
//! ```toml
//! [workspace]
//! boundary = { shape = "ellipse", center = [0, 0], semi_axes = [1.6, 1.3], angle = 0.0 }
//! # or, instead of `boundary` and [[obstacles]], a ROS map_server grid map:
//! # occupancy_map = "map.yaml"  # relative to the scene file; occupied and unknown cells are
//! #                             # obstacles; the free space around the goal, the starts and
//! #                             # `center` is the workspace, its contours smoothed
//! # smoothing = 0.2             # grid maps: smoothing width (default 4 cells)
//! # min_speck_cells = 4         # grid maps: blocked blobs of fewer cells are noise (0: keep all)
//! # open_border = "unknown"     # grid maps whose free space runs off the image (SLAM maps):
//! #                             # beyond the edge is unknown, so blocked (default), or "refuse"
//! atlas = "auto"        # rooms behind doors and long corridors get conformal charts of their
//!                       # own (default for grid maps; a workspace of curves is rasterised to
//!                       # find them, only when asked); "off": one map (default for curves)
//! center = [0.0, 0.0]   # optional map centre z_c (default: Region::default_center)
//! tolerance = 1e-13     # optional stopping tolerance of the map iteration
//! nodes = 512           # optional expert override: nodes per boundary, power of two, 16..=4096
//! robot_radius = 0.15   # optional: plan for a disk robot of this radius (obstacles grown,
//!                       # boundary shrunk by it; starts and goal must clear them by it)
//!
//! [[obstacles]]         # any number
//! shape = "letter_c"    # circle | ellipse | polar | fourier | inverted_ellipse | letter_c | polygon
//! center = [-0.4, -0.5]
//! radius = 0.25
//! half_width = 0.07
//! opening = 1.4
//! angle = 0.0           # optional, default 0
//!
//! [navigation]          # optional
//! goal = [0.0, 0.0]
//! k = 6                 # default 6, ≥ 1 (Koditschek–Rimon only)
//! function = "harmonic" # or "koditschek-rimon" (default): φ_H = e^{−2g}, no parameter
//!
//! [[robots]]            # optional, any number
//! model = "kinematic"   # or "dynamic" (required)
//! start = [1.0, 0.6]
//! gain = 1.0            # K, default 1
//! mass = 1.0            # m, dynamic only, default 1
//! damping = 3.2         # λ ≥ 0, dynamic only, default 1 (law "gradient"), 0 (added, "normalised")
//! speed = 0.5           # kinematic and dynamic, default 0.5: speed-normalised law at this speed
//! law = "gradient"      # or "normalised" (the default); "gradient" = the paper's law
//!
//! [[robots]]            # a differential-drive robot
//! model = "unicycle"
//! start = [1.0, 0.6]
//! heading = 3.14        # θ (radians), default 0
//! max_speed = 0.5       # |v| limit, default 0.5
//! max_turn_rate = 2.0   # |ω| limit (rad/s), default 2
//! max_acceleration = 1  # optional |v̇| limit
//! reverse = false       # may drive backwards, default false
//! final_heading = 0.0   # optional: arrive with this heading (radians)
//!
//! [simulation]          # optional
//! t_max = 200.0         # default 200
//! goal_tolerance = 1e-6 # default 1e-6
//! ```
//!
//! Shape tables: `circle {center, radius}`, `ellipse {center, semi_axes, angle?}`,
//! `polar {center, radius = [[k, a_k, b_k], …]}` (r(t) = a₀ + Σ a_k cos kt + b_k sin kt, the
//! k = 0 row gives a₀), `fourier {coefficients = [[k, re, im], …]}` (γ = Σ c_k e^{ikt}),
//! `inverted_ellipse {center, semi_axes, angle?}`,
//! `letter_c {center, radius, half_width, opening, angle?}`,
//! `polygon {vertices = [[x, y], …], corner_radius}` (simple polygon, corners rounded to about
//! `corner_radius`, at most half the shortest edge),
//! `svg {path = "M … Z"}` or `svg {file = "plan.svg", id = "wall"}` (one closed path: lines,
//! arcs, Béziers, in SVG user units, no y flip; `file` relative to the scene file; optional
//! `corner_radius`, default 1 % of the outline's size, and flattening `tolerance`, default
//! 1e-4); see [`crate::geometry`] for what
//! each parameter means.

pub mod error;
mod grid;
mod grown;
pub mod model;
pub mod occupancy_file;
pub mod occupancy_image;
mod pgm;
mod shapes;
mod spec;
mod svg;

pub use error::{SceneError, SceneProblem};
pub use model::{
    AtlasChoice, DEFAULT_DAMPING, DEFAULT_GAIN, DEFAULT_GOAL_TOLERANCE, DEFAULT_K, DEFAULT_MASS,
    DEFAULT_SPEED, DEFAULT_T_MAX, MAX_NODES, MIN_NODES, NavigationSpec, RobotModel, RobotSpec,
    Scene, SceneGrid, SimulationSpec,
};
pub use model::{DEFAULT_MAX_SPEED, DEFAULT_MAX_TURN_RATE, UnicycleSpec};
pub use occupancy_file::{
    DEFAULT_FREE_THRESH, DEFAULT_OCCUPIED_THRESH, OccupancyFileError, OccupancyFileProblem,
    load_occupancy_map,
};
pub use occupancy_image::{Classification, ImageProblem, MAX_IMAGE_CELLS, MAX_IMAGE_SIDE, MapMode};
