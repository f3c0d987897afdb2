//! The TOML schema of a scene file, as serde structs that reject unknown keys. These hold raw
//! numbers; [`super::model`] turns them into validated library types.

use serde::Deserialize;
use toml::Spanned;

/// A table kept raw with its place in the file, deserialized on its own later so that errors
/// can name it (`obstacles[2]`): serde's internally tagged enums lose the position inside.
pub(crate) type RawTable = Spanned<toml::Table>;

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub workspace: WorkspaceTable,
    /// [`ShapeTable`]s.
    #[serde(default)]
    pub obstacles: Vec<RawTable>,
    pub navigation: Option<NavigationTable>,
    /// [`RobotTable`]s.
    #[serde(default)]
    pub robots: Vec<RawTable>,
    pub simulation: Option<SimulationTable>,
}

/// `[workspace]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct WorkspaceTable {
    /// A [`ShapeTable`]; exactly one of `boundary` and `occupancy_map`.
    pub boundary: Option<RawTable>,
    /// A map_server YAML file, relative to the scene file.
    pub occupancy_map: Option<String>,
    /// Smoothing width of grid contours (world units).
    pub smoothing: Option<f64>,
    /// Blocked components of fewer cells are noise (grid maps).
    pub min_speck_cells: Option<i64>,
    /// What the image border means where the free space reaches it (grid maps).
    pub open_border: Option<OpenBorderName>,
    /// Whether the workspace may be covered by several conformal charts.
    pub atlas: Option<AtlasName>,
    pub center: Option<[f64; 2]>,
    pub tolerance: Option<f64>,
    pub nodes: Option<i64>,
    pub robot_radius: Option<f64>,
}

/// `workspace.open_border`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum OpenBorderName {
    Unknown,
    Refuse,
}

/// `workspace.atlas`.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum AtlasName {
    Auto,
    Off,
}

/// A shape, `shape = "…"` selecting the kind; angles in radians.
#[derive(Debug, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub(crate) enum ShapeTable {
    Circle {
        center: [f64; 2],
        radius: f64,
    },
    Ellipse {
        center: [f64; 2],
        semi_axes: [f64; 2],
        #[serde(default)]
        angle: f64,
    },
    /// `radius = [[k, a_k, b_k], …]`.
    Polar {
        center: [f64; 2],
        radius: Vec<[f64; 3]>,
    },
    /// `coefficients = [[k, re, im], …]`.
    Fourier {
        coefficients: Vec<[f64; 3]>,
    },
    InvertedEllipse {
        center: [f64; 2],
        semi_axes: [f64; 2],
        #[serde(default)]
        angle: f64,
    },
    /// `vertices = [[x, y], …]`, corners rounded to about `corner_radius`.
    Polygon {
        vertices: Vec<[f64; 2]>,
        corner_radius: f64,
    },
    /// Either `path` (SVG path data) or `file` + `id`.
    Svg {
        path: Option<String>,
        file: Option<String>,
        id: Option<String>,
        corner_radius: Option<f64>,
        tolerance: Option<f64>,
    },
    LetterC {
        center: [f64; 2],
        radius: f64,
        half_width: f64,
        opening: f64,
        #[serde(default)]
        angle: f64,
    },
}

/// `[navigation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NavigationTable {
    pub goal: [f64; 2],
    pub k: Option<f64>,
    pub function: Option<FunctionName>,
}

/// The `function` of `[navigation]`.
#[derive(Clone, Copy, Debug, Deserialize)]
pub(crate) enum FunctionName {
    #[serde(rename = "koditschek-rimon")]
    KoditschekRimon,
    #[serde(rename = "harmonic")]
    Harmonic,
}

/// The `law` of a robot.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub(crate) enum LawName {
    Gradient,
    Normalised,
}

/// The `model` of a robot.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum ModelName {
    Kinematic,
    Dynamic,
    Unicycle,
}

/// `[[robots]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobotTable {
    pub model: ModelName,
    pub start: [f64; 2],
    pub gain: Option<f64>,
    pub mass: Option<f64>,
    pub damping: Option<f64>,
    pub speed: Option<f64>,
    pub law: Option<LawName>,
    /// Unicycle robots: initial heading θ (radians).
    pub heading: Option<f64>,
    pub max_speed: Option<f64>,
    pub max_turn_rate: Option<f64>,
    pub max_acceleration: Option<f64>,
    pub reverse: Option<bool>,
    pub final_heading: Option<f64>,
}

/// `[simulation]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SimulationTable {
    pub t_max: Option<f64>,
    pub goal_tolerance: Option<f64>,
}

/// Deserializes a raw table as `T`; errors name the table (`field`) and its line in `text`.
pub(crate) fn parse_table<T: serde::de::DeserializeOwned>(
    raw: &RawTable,
    field: &str,
    text: &str,
) -> Result<T, super::SceneProblem> {
    toml::Value::Table(raw.get_ref().clone())
        .try_into()
        .map_err(|e: toml::de::Error| super::SceneProblem::Table {
            field: field.to_string(),
            line: text[..raw.span().start.min(text.len())]
                .matches('\n')
                .count()
                + 1,
            message: e.message().to_string(),
        })
}
