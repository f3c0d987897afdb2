//! [`Scene`]: a scene file turned into validated library types — the workspace [`Region`],
//! map settings, the navigation goal, robots and simulation limits.
//!
//! Parsing happens once, here: TOML → `spec` structs (unknown keys and shapes are
//! errors listing what is allowed) → checked values. Every number must be finite; sizes,
//! gains, masses, speeds and times positive; damping ≥ 0; k ≥ 1; the map centre, the goal and
//! every robot start strictly inside the workspace.

use super::error::{SceneError, SceneProblem};
use super::grid::{grid_params, grid_region, grid_region_of};
use super::grown::grown_region;
use super::shapes::to_shape;
use super::spec::{
    AtlasName, FunctionName, LawName, ModelName, RobotTable, SceneFile, ShapeTable, parse_table,
};
use crate::C64;
use crate::geometry::{BoundaryName, Region};
use crate::navigation::FunctionKind;
use crate::occupancy::{GridParams, GridWorkspace, OccupancyGrid};
use crate::transform::{BoundaryRole, Location};
use std::path::Path;
use std::sync::Arc;

/// Default speed (workspace units per time unit) of a kinematic robot that names no `law`: it
/// drives with the speed-normalised law at this speed (0.5 m/s on a map in metres, a typical
/// indoor robot; about 3 s across the paper's unit-size scenes).
pub const DEFAULT_SPEED: f64 = 0.5;

/// Default exponent k of the Koditschek–Rimon navigation function (the paper's value).
pub const DEFAULT_K: f64 = 6.0;
/// Default controller gain K.
pub const DEFAULT_GAIN: f64 = 1.0;
/// Default robot mass m (dynamic robots).
pub const DEFAULT_MASS: f64 = 1.0;
/// Default damping λ (dynamic robots on the plain law; the normalised law damps by itself and
/// adds `damping`, default 0); the paper's examples use 3.2 and 5.
pub const DEFAULT_DAMPING: f64 = 1.0;
/// Default simulated time limit.
pub const DEFAULT_T_MAX: f64 = 200.0;
/// Default distance to the goal at which a robot has arrived.
pub const DEFAULT_GOAL_TOLERANCE: f64 = 1e-6;
/// Smallest `workspace.nodes` accepted.
pub const MIN_NODES: usize = 16;
/// Largest `workspace.nodes` accepted.
pub const MAX_NODES: usize = crate::conformal::nodes::MAX_NODES;

/// A validated scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The workspace; `region.shape(role).kind()` names each boundary's shape.
    pub region: Region,
    /// For scenes on a grid map (`workspace.occupancy_map`): how the map became the region —
    /// the free space, the smoothing and the clearance kept from every blocked cell.
    pub occupancy: Option<Box<GridWorkspace>>,
    /// For scenes on a grid map: the map as read, with the tracing options the scene sets —
    /// what an atlas of charts is built from ([`crate::mission::atlas`]).
    pub grid: Option<Arc<SceneGrid>>,
    /// Whether the workspace may be covered by several charts (`workspace.atlas`).
    pub atlas: AtlasChoice,
    /// The robot radius r (`workspace.robot_radius`): `region` is then the free space of the
    /// robot's centre — every obstacle grown by r, the outer boundary shrunk by r.
    pub robot_radius: Option<f64>,
    /// The map centre z_c (`workspace.center`), strictly inside the workspace; `None`: use
    /// [`Region::default_center`].
    pub center: Option<C64>,
    /// The stopping tolerance of the map iteration (`workspace.tolerance`), in (0, 1); `None`:
    /// the map's default (1e-13).
    pub tolerance: Option<f64>,
    /// Expert override of the nodes per boundary (`workspace.nodes`), a power of two in
    /// [`MIN_NODES`]..=[`MAX_NODES`]; `None`: the solver chooses.
    pub nodes: Option<usize>,
    /// The goal and navigation-function exponent, if the scene navigates.
    pub navigation: Option<NavigationSpec>,
    /// The robots, in file order.
    pub robots: Vec<RobotSpec>,
    /// Simulation limits (defaults if the table is absent).
    pub simulation: SimulationSpec,
}

/// A scene's grid map and how the scene traces it.
#[derive(Clone, Debug)]
pub struct SceneGrid {
    /// The map as read (before speck removal).
    pub grid: OccupancyGrid,
    /// `workspace.smoothing`, `min_speck_cells` and `open_border`.
    pub params: GridParams,
}

/// `workspace.atlas`: one conformal chart or as many as the free space needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtlasChoice {
    /// A workspace whose free space has narrow places (doors, corridor necks) or long channels
    /// is covered by several overlapping charts; one that does not stays one chart (the
    /// default for grid maps; workspaces of curves are decomposed only when asked).
    Auto,
    /// Always one chart (`atlas = "off"`; the default for workspaces of curves).
    Off,
}

/// `[navigation]`: where robots go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavigationSpec {
    /// The goal q_d, strictly inside the workspace.
    pub goal: C64,
    /// The exponent k ≥ 1 of the navigation function (default [`DEFAULT_K`]).
    pub k: f64,
    /// Which navigation function (`function`, default Koditschek–Rimon; k is its parameter and
    /// unused by the harmonic one).
    pub function: FunctionKind,
}

/// Which feedback law drives a robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotModel {
    /// ẋ = −K conj(T′(x)) ∇φ(T(x)) (optionally speed-normalised).
    Kinematic,
    /// m ẍ = −K conj(T′(x)) ∇φ(T(x)) − λ ẋ.
    Dynamic,
    /// Differential drive: ẋ = v e^{iθ}, θ̇ = ω ([`crate::control::unicycle`]).
    Unicycle,
}

impl RobotModel {
    /// The scene-file name: `kinematic` or `dynamic`.
    pub fn name(self) -> &'static str {
        match self {
            RobotModel::Kinematic => "kinematic",
            RobotModel::Dynamic => "dynamic",
            RobotModel::Unicycle => "unicycle",
        }
    }
}

/// `[[robots]]`: one robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotSpec {
    pub model: RobotModel,
    /// The start, strictly inside the workspace.
    pub start: C64,
    /// The gain K > 0 (default [`DEFAULT_GAIN`]).
    pub gain: f64,
    /// The mass m > 0 (dynamic robots; [`DEFAULT_MASS`] and unused for kinematic ones).
    pub mass: f64,
    /// The damping λ ≥ 0 (dynamic robots; [`DEFAULT_DAMPING`] and unused for kinematic ones).
    pub damping: f64,
    /// Kinematic and dynamic robots: drive with the speed-normalised law at this speed > 0
    /// (workspace units per time unit). `None` is the paper's plain gradient law. In a scene
    /// file the default for both is `law = "normalised"` at [`DEFAULT_SPEED`];
    /// `law = "gradient"` asks for the plain law.
    pub speed: Option<f64>,
    /// Unicycle robots: heading, limits, direction and final heading (`None` otherwise).
    pub unicycle: Option<UnicycleSpec>,
}

/// Default top speed of a unicycle (`max_speed`, workspace units per second).
pub const DEFAULT_MAX_SPEED: f64 = 0.5;
/// Default turn-rate limit of a unicycle (`max_turn_rate`, rad/s).
pub const DEFAULT_MAX_TURN_RATE: f64 = 2.0;

/// The unicycle part of a `[[robots]]` entry with `model = "unicycle"`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnicycleSpec {
    /// Initial heading θ (`heading`, radians; default 0: facing +x).
    pub heading: f64,
    /// |v| ≤ this (`max_speed` > 0, default [`DEFAULT_MAX_SPEED`]).
    pub max_speed: f64,
    /// |ω| ≤ this (`max_turn_rate` > 0, default [`DEFAULT_MAX_TURN_RATE`]).
    pub max_turn_rate: f64,
    /// |v̇| ≤ this (`max_acceleration` > 0; default none).
    pub max_acceleration: Option<f64>,
    /// May drive backwards (`reverse`, default false).
    pub reverse: bool,
    /// Arrive with this heading (`final_heading`, radians; default: any).
    pub final_heading: Option<f64>,
}

/// `[simulation]`: limits of the trajectory integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationSpec {
    /// The simulated time limit > 0 (default [`DEFAULT_T_MAX`]).
    pub t_max: f64,
    /// Arrival distance to the goal > 0 (default [`DEFAULT_GOAL_TOLERANCE`]).
    pub goal_tolerance: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            t_max: DEFAULT_T_MAX,
            goal_tolerance: DEFAULT_GOAL_TOLERANCE,
        }
    }
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let source_name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            source_name: source_name.clone(),
            problem: Box::new(SceneProblem::Io(e)),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str_in(&text, &source_name, base)
    }

    /// Parses and validates scene text; `source_name` names it in errors.
    /// Files the scene names (SVG, occupancy maps) are read relative to the current directory.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self, SceneError> {
        Self::from_toml_str_in(text, source_name, Path::new("."))
    }

    /// Parses and validates scene text; `source_name` names it in errors, and files it names
    /// are read relative to `base`.
    pub fn from_toml_str_in(
        text: &str,
        source_name: &str,
        base: &Path,
    ) -> Result<Self, SceneError> {
        Self::parse(text, base, None).map_err(|problem| SceneError {
            source_name: source_name.to_string(),
            problem: Box::new(problem),
        })
    }

    /// Parses and validates scene text whose `[workspace] occupancy_map` is `grid`, a map
    /// already in memory (e.g. a ROS `nav_msgs/OccupancyGrid` message): the text's
    /// `occupancy_map` value only names the grid in messages. Everything else — robot radius,
    /// smoothing, goal, robots — is read and checked as for a map file.
    pub fn from_toml_with_grid(
        text: &str,
        source_name: &str,
        grid: &OccupancyGrid,
    ) -> Result<Self, SceneError> {
        Self::parse(text, Path::new("."), Some(grid)).map_err(|problem| SceneError {
            source_name: source_name.to_string(),
            problem: Box::new(problem),
        })
    }

    /// The boundary in `role` with its shape kind, for messages (`obstacles[1] (ellipse)`).
    pub fn boundary_name(&self, role: BoundaryRole) -> BoundaryName {
        name_in(&self.region, role)
    }

    fn parse(
        text: &str,
        base: &Path,
        in_memory: Option<&OccupancyGrid>,
    ) -> Result<Self, SceneProblem> {
        let file: SceneFile =
            toml::from_str(text).map_err(|e| SceneProblem::Syntax(e.to_string()))?;
        let shape = |raw, field: &str| {
            let table: ShapeTable = parse_table(raw, field, text)?;
            to_shape(&table, field, base)
        };
        let robot_radius = file
            .workspace
            .robot_radius
            .map(|r| positive("workspace.robot_radius", r))
            .transpose()?;
        let robot_tables = file
            .robots
            .iter()
            .enumerate()
            .map(|(i, raw)| parse_table::<RobotTable>(raw, &format!("robots[{i}]"), text))
            .collect::<Result<Vec<_>, _>>()?;
        let seeds = seeds(&file, &robot_tables)?;
        if in_memory.is_some() && file.workspace.occupancy_map.is_none() {
            return Err(SceneProblem::Conflict {
                message: "a scene on an in-memory grid needs `occupancy_map` (naming the grid) \
                          in [workspace]"
                    .to_string(),
            });
        }
        let (region, occupancy, grid) =
            match (&file.workspace.boundary, &file.workspace.occupancy_map) {
                (Some(boundary), None) => {
                    if file.workspace.open_border.is_some() {
                        return Err(SceneProblem::Conflict {
                            message: "workspace.open_border is for grid maps \
                                      (workspace.occupancy_map); a boundary shape is closed"
                                .to_string(),
                        });
                    }
                    let outer = shape(boundary, "workspace.boundary")?;
                    let obstacles = file
                        .obstacles
                        .iter()
                        .enumerate()
                        .map(|(i, raw)| shape(raw, &format!("obstacles[{i}]")))
                        .collect::<Result<Vec<_>, _>>()?;
                    let (region, occupancy) = match robot_radius {
                        None => (
                            Region::new(outer, obstacles).map_err(SceneProblem::Geometry)?,
                            None,
                        ),
                        Some(r) => grown_region(outer, obstacles, r, &seeds)?,
                    };
                    (region, occupancy, None)
                }
                (None, Some(map)) => {
                    if !file.obstacles.is_empty() {
                        return Err(SceneProblem::Conflict {
                            message:
                                "[[obstacles]] cannot be combined with workspace.occupancy_map: \
                                  draw them into the map image"
                                    .to_string(),
                        });
                    }
                    let r = robot_radius.unwrap_or(0.0);
                    let (region, space, grid) = match in_memory {
                        Some(grid) => {
                            let (region, space) =
                                grid_region_of(grid, map, &file.workspace, r, &seeds)?;
                            (region, space, grid.clone())
                        }
                        None => grid_region(&base.join(map), &file.workspace, r, &seeds)?,
                    };
                    let params = grid_params(&file.workspace)?;
                    (
                        region,
                        Some(Box::new(space)),
                        Some(Arc::new(SceneGrid { grid, params })),
                    )
                }
                _ => {
                    return Err(SceneProblem::Conflict {
                        message: "[workspace] needs exactly one of `boundary` (a shape) and \
                              `occupancy_map` (a map_server YAML file)"
                            .to_string(),
                    });
                }
            };

        let workspace = &file.workspace;
        let center = workspace
            .center
            .map(|c| inside(&region, robot_radius, "workspace.center", c))
            .transpose()?;
        let tolerance = workspace
            .tolerance
            .map(|t| {
                finite("workspace.tolerance", t)?;
                in_range(
                    "workspace.tolerance",
                    t,
                    t > 0.0 && t < 1.0,
                    "must lie in (0, 1)",
                )
            })
            .transpose()?;
        let nodes = workspace.nodes.map(check_nodes).transpose()?;
        let navigation = file
            .navigation
            .as_ref()
            .map(|nav| -> Result<_, SceneProblem> {
                let goal = inside(&region, robot_radius, "navigation.goal", nav.goal)?;
                let k = nav.k.unwrap_or(DEFAULT_K);
                finite("navigation.k", k)?;
                in_range("navigation.k", k, k >= 1.0, "must be ≥ 1")?;
                let function = match nav.function {
                    None | Some(FunctionName::KoditschekRimon) => FunctionKind::KoditschekRimon,
                    Some(FunctionName::Harmonic) => FunctionKind::Harmonic,
                };
                Ok(NavigationSpec { goal, k, function })
            })
            .transpose()?;
        let robots = robot_tables
            .iter()
            .enumerate()
            .map(|(i, robot)| to_robot(&region, robot_radius, i, robot))
            .collect::<Result<Vec<_>, _>>()?;
        let simulation = match &file.simulation {
            None => SimulationSpec::default(),
            Some(sim) => SimulationSpec {
                t_max: positive("simulation.t_max", sim.t_max.unwrap_or(DEFAULT_T_MAX))?,
                goal_tolerance: positive(
                    "simulation.goal_tolerance",
                    sim.goal_tolerance.unwrap_or(DEFAULT_GOAL_TOLERANCE),
                )?,
            },
        };
        // Grid maps are decomposed by default; workspaces of curves (formula shapes, polygons,
        // SVG) when asked: the decomposition sees them only through a raster.
        let atlas = match (workspace.atlas, &grid) {
            (Some(AtlasName::Auto), _) | (None, Some(_)) => AtlasChoice::Auto,
            (Some(AtlasName::Off), _) | (None, None) => AtlasChoice::Off,
        };
        Ok(Self {
            region,
            occupancy,
            grid,
            atlas,
            robot_radius,
            center,
            tolerance,
            nodes,
            navigation,
            robots,
            simulation,
        })
    }
}

/// The named points the free space must hold: the map centre, the goal and the starts.
fn seeds(file: &SceneFile, robots: &[RobotTable]) -> Result<Vec<(String, C64)>, SceneProblem> {
    let mut named: Vec<(String, [f64; 2])> = Vec::new();
    if let Some(c) = file.workspace.center {
        named.push(("workspace.center".to_string(), c));
    }
    if let Some(nav) = &file.navigation {
        named.push(("navigation.goal".to_string(), nav.goal));
    }
    for (i, robot) in robots.iter().enumerate() {
        named.push((format!("robots[{i}].start"), robot.start));
    }
    named
        .into_iter()
        .map(|(name, [x, y])| {
            finite(&format!("{name}[0]"), x)?;
            finite(&format!("{name}[1]"), y)?;
            Ok((name, C64::new(x, y)))
        })
        .collect()
}

fn to_robot(
    region: &Region,
    robot_radius: Option<f64>,
    i: usize,
    robot: &RobotTable,
) -> Result<RobotSpec, SceneProblem> {
    let field = |name: &str| format!("robots[{i}].{name}");
    let model = match robot.model {
        ModelName::Kinematic => RobotModel::Kinematic,
        ModelName::Dynamic => RobotModel::Dynamic,
        ModelName::Unicycle => RobotModel::Unicycle,
    };
    let only_for = |name: &str, value: Option<f64>, allowed: RobotModel| match value {
        Some(_) if model != allowed => Err(SceneProblem::NotForModel {
            field: field(name),
            allowed: allowed.name(),
            model: model.name(),
        }),
        _ => Ok(()),
    };
    only_for("mass", robot.mass, RobotModel::Dynamic)?;
    only_for("damping", robot.damping, RobotModel::Dynamic)?;
    if robot.speed.is_some() && model == RobotModel::Unicycle {
        return Err(SceneProblem::NotForModel {
            field: field("speed"),
            allowed: "kinematic and dynamic",
            model: model.name(),
        });
    }
    let law_field = field("law");
    let speed = match (robot.law, model) {
        (Some(_), RobotModel::Unicycle) => {
            return Err(SceneProblem::NotForModel {
                field: law_field,
                allowed: "kinematic and dynamic",
                model: model.name(),
            });
        }
        (Some(LawName::Gradient), _) if robot.speed.is_some() => {
            return Err(SceneProblem::SpeedWithGradientLaw {
                field: field("speed"),
            });
        }
        (Some(LawName::Gradient), _) | (None, RobotModel::Unicycle) => None,
        (None | Some(LawName::Normalised), RobotModel::Kinematic | RobotModel::Dynamic) => {
            Some(robot.speed.unwrap_or(DEFAULT_SPEED))
        }
    };
    for (name, value) in [
        ("heading", robot.heading),
        ("max_speed", robot.max_speed),
        ("max_turn_rate", robot.max_turn_rate),
        ("max_acceleration", robot.max_acceleration),
        ("final_heading", robot.final_heading),
        ("reverse", robot.reverse.map(f64::from)),
    ] {
        only_for(name, value, RobotModel::Unicycle)?;
    }
    if model == RobotModel::Unicycle && robot.gain.is_some() {
        return Err(SceneProblem::NotForModel {
            field: field("gain"),
            allowed: "kinematic and dynamic",
            model: model.name(),
        });
    }
    let unicycle = match model {
        RobotModel::Unicycle => Some(UnicycleSpec {
            heading: finite(&field("heading"), robot.heading.unwrap_or(0.0))?,
            max_speed: positive(
                &field("max_speed"),
                robot.max_speed.unwrap_or(DEFAULT_MAX_SPEED),
            )?,
            max_turn_rate: positive(
                &field("max_turn_rate"),
                robot.max_turn_rate.unwrap_or(DEFAULT_MAX_TURN_RATE),
            )?,
            max_acceleration: robot
                .max_acceleration
                .map(|a| positive(&field("max_acceleration"), a))
                .transpose()?,
            reverse: robot.reverse.unwrap_or(false),
            final_heading: robot
                .final_heading
                .map(|h| finite(&field("final_heading"), h))
                .transpose()?,
        }),
        _ => None,
    };
    // The normalised dynamic law damps by itself; `damping` then adds to it.
    let damping = robot.damping.unwrap_or(match (model, speed) {
        (RobotModel::Dynamic, Some(_)) => 0.0,
        _ => DEFAULT_DAMPING,
    });
    finite(&field("damping"), damping)?;
    in_range(&field("damping"), damping, damping >= 0.0, "must be ≥ 0")?;
    Ok(RobotSpec {
        model,
        start: inside(region, robot_radius, &field("start"), robot.start)?,
        gain: positive(&field("gain"), robot.gain.unwrap_or(DEFAULT_GAIN))?,
        mass: positive(&field("mass"), robot.mass.unwrap_or(DEFAULT_MASS))?,
        damping,
        speed: speed.map(|s| positive(&field("speed"), s)).transpose()?,
        unicycle,
    })
}

fn check_nodes(value: i64) -> Result<usize, SceneProblem> {
    usize::try_from(value)
        .ok()
        .filter(|n| n.is_power_of_two() && (MIN_NODES..=MAX_NODES).contains(n))
        .ok_or(SceneProblem::InvalidNodes { value })
}

fn finite(field: &str, value: f64) -> Result<f64, SceneProblem> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SceneProblem::NotFinite {
            field: field.to_string(),
            value,
        })
    }
}

fn in_range(
    field: &str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, SceneProblem> {
    if ok {
        Ok(value)
    } else {
        Err(SceneProblem::OutOfRange {
            field: field.to_string(),
            value,
            expected,
        })
    }
}

fn positive(field: &str, value: f64) -> Result<f64, SceneProblem> {
    finite(field, value)?;
    in_range(field, value, value > 0.0, "must be positive")
}

/// A point that must lie strictly inside the workspace.
/// With a robot radius, the region is the grown one and messages say so.
fn inside(
    region: &Region,
    robot_radius: Option<f64>,
    field: &str,
    [x, y]: [f64; 2],
) -> Result<C64, SceneProblem> {
    finite(&format!("{field}[0]"), x)?;
    finite(&format!("{field}[1]"), y)?;
    let point = C64::new(x, y);
    match region.locate(point) {
        Location::Inside => Ok(point),
        location @ (Location::OnBoundary(role) | Location::Outside(role)) => {
            Err(SceneProblem::Placement {
                field: field.to_string(),
                point,
                location,
                boundary: name_in(region, role),
                robot_radius,
            })
        }
    }
}

fn name_in(region: &Region, role: BoundaryRole) -> BoundaryName {
    BoundaryName {
        role,
        kind: region.shape(role).kind(),
    }
}
