//! `conav.Scene`: a validated scene from a TOML file, TOML text, or an occupancy grid in memory
//! (the data and metadata of a ROS `nav_msgs/OccupancyGrid`).
//!
//! An in-memory grid becomes a scene through the library's own scene parser
//! ([`conav::scene::Scene::from_toml_with_grid`]): the keyword arguments are written as the
//! TOML tables a scene file would have (`[workspace]`, `[navigation]`, `[[robots]]`,
//! `[simulation]`), so they are checked, and named in messages, exactly as in a file.
//! Cell values follow map_server's raw mode (nav2's map_io): −1 is unknown, 0…100 an occupancy
//! percentage p, occupied if p/100 > occupied_thresh, free if p/100 < free_thresh, else unknown.

use crate::errors::{SceneError, raise};
use conav::C64;
use conav::occupancy::{Cell, OccupancyGrid};
use conav::scene::occupancy_file::{DEFAULT_FREE_THRESH, DEFAULT_OCCUPIED_THRESH};
use conav::scene::occupancy_image::{Classification, MAX_IMAGE_CELLS, MapMode};
use conav::scene::{RobotModel, Scene as LibScene};
use conav::transform::BoundaryRole;
use numpy::{
    PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyComplex, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::sync::Arc;

/// A validated scene: the workspace (outer boundary and obstacles, already grown by the robot
/// radius if one is set), the map settings, the navigation goal, robots and simulation limits.
///
/// Create one with `Scene.load(path)`, `Scene.from_toml(text)` or
/// `Scene.from_occupancy(data, resolution, origin, ...)`; invalid scenes raise
/// `conav.SceneError` with the field and boundary at fault.
#[pyclass(frozen, module = "conav", name = "Scene")]
pub struct Scene {
    pub inner: Arc<LibScene>,
}

#[pymethods]
impl Scene {
    /// Scene.load(path) -> Scene
    ///
    /// Reads and validates a scene file (TOML); files it names (SVG, occupancy maps) are read
    /// relative to the file's folder.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Scene> {
        let scene = py
            .detach(|| LibScene::load(&path))
            .map_err(|e| raise::<SceneError>(&e))?;
        Ok(Scene::from(scene))
    }

    /// Scene.from_toml(text, base_dir=None, name="<string>") -> Scene
    ///
    /// Parses and validates scene text; files it names are read relative to `base_dir`
    /// (default: the current directory); `name` names the text in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, name = "<string>"))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        base_dir: Option<std::path::PathBuf>,
        name: &str,
    ) -> PyResult<Scene> {
        let base = base_dir.unwrap_or_else(|| ".".into());
        let scene = py
            .detach(|| LibScene::from_toml_str_in(text, name, &base))
            .map_err(|e| raise::<SceneError>(&e))?;
        Ok(Scene::from(scene))
    }

    /// Scene.from_occupancy(data, resolution, origin, *, robot_radius=None, goal=None, k=None,
    /// function=None, center=None, robots=(), occupied_thresh=0.65, free_thresh=0.196,
    /// smoothing=None, min_speck_cells=None, tolerance=None, nodes=None, t_max=None,
    /// goal_tolerance=None, name="occupancy grid") -> Scene
    ///
    /// A scene on a grid map held in memory, e.g. a `nav_msgs/OccupancyGrid` message:
    /// `data` is the (height, width) integer array `np.reshape(msg.data, (h, w))` with row 0
    /// at the origin (the bottom of the map) and values −1 (unknown) or 0…100 (occupancy
    /// percentage); `resolution` the cell size (m); `origin` the lower-left corner of cell
    /// (0, 0) as (x, y) or (x, y, yaw). Occupied and unknown cells are obstacles; the free
    /// space around `goal`, `center` and every robot start is the workspace, traced at the
    /// robot radius and smoothed. `robots` is a sequence of dicts with the keys of a scene
    /// file's `[[robots]]` table (`model`, `start`, `gain`, `mass`, `damping`, `speed`, and
    /// for `model = "unicycle"` `heading`, `max_speed`, `max_turn_rate`, `max_acceleration`,
    /// `reverse`, `final_heading`);
    /// points may be (x, y) pairs or complex numbers. The other keywords are the scene file's
    /// keys of the same names. Invalid values raise `conav.SceneError` naming the key.
    #[staticmethod]
    #[pyo3(signature = (data, resolution, origin, *, robot_radius = None, goal = None, k = None,
        function = None, center = None, robots = None, occupied_thresh = DEFAULT_OCCUPIED_THRESH,
        free_thresh = DEFAULT_FREE_THRESH, smoothing = None, min_speck_cells = None,
        tolerance = None, nodes = None, t_max = None, goal_tolerance = None,
        name = "occupancy grid"))]
    #[allow(clippy::too_many_arguments)]
    fn from_occupancy(
        py: Python<'_>,
        data: &Bound<'_, PyAny>,
        resolution: f64,
        origin: Vec<f64>,
        robot_radius: Option<f64>,
        goal: Option<&Bound<'_, PyAny>>,
        k: Option<f64>,
        function: Option<&str>,
        center: Option<&Bound<'_, PyAny>>,
        robots: Option<&Bound<'_, PyAny>>,
        occupied_thresh: f64,
        free_thresh: f64,
        smoothing: Option<f64>,
        min_speck_cells: Option<i64>,
        tolerance: Option<f64>,
        nodes: Option<i64>,
        t_max: Option<f64>,
        goal_tolerance: Option<f64>,
        name: &str,
    ) -> PyResult<Scene> {
        let grid = read_grid(data, resolution, &origin, occupied_thresh, free_thresh)?;
        let mut workspace = toml::Table::new();
        workspace.insert("occupancy_map".into(), name.into());
        let put = |table: &mut toml::Table, key: &str, value: Option<toml::Value>| {
            if let Some(v) = value {
                table.insert(key.into(), v);
            }
        };
        put(&mut workspace, "robot_radius", robot_radius.map(Into::into));
        put(&mut workspace, "smoothing", smoothing.map(Into::into));
        put(
            &mut workspace,
            "min_speck_cells",
            min_speck_cells.map(Into::into),
        );
        put(&mut workspace, "tolerance", tolerance.map(Into::into));
        put(&mut workspace, "nodes", nodes.map(Into::into));
        put(
            &mut workspace,
            "center",
            center.map(point_value).transpose()?,
        );
        let mut root = toml::Table::new();
        root.insert("workspace".into(), workspace.into());
        if let Some(goal) = goal {
            let mut nav = toml::Table::new();
            nav.insert("goal".into(), point_value(goal)?);
            put(&mut nav, "k", k.map(Into::into));
            put(&mut nav, "function", function.map(Into::into));
            root.insert("navigation".into(), nav.into());
        } else if k.is_some() || function.is_some() {
            return Err(PyValueError::new_err("k and function need a goal"));
        }
        if let Some(robots) = robots {
            let list = robots
                .try_iter()?
                .map(|r| to_toml(&r?, "robots[...]"))
                .collect::<PyResult<Vec<_>>>()?;
            root.insert("robots".into(), toml::Value::Array(list));
        }
        let mut sim = toml::Table::new();
        put(&mut sim, "t_max", t_max.map(Into::into));
        put(&mut sim, "goal_tolerance", goal_tolerance.map(Into::into));
        if !sim.is_empty() {
            root.insert("simulation".into(), sim.into());
        }
        let text = toml::to_string(&root)
            .map_err(|e| PyValueError::new_err(format!("cannot write the scene: {e}")))?;
        let scene = py
            .detach(|| LibScene::from_toml_with_grid(&text, name, &grid))
            .map_err(|e| raise::<SceneError>(&e))?;
        Ok(Scene::from(scene))
    }

    /// Number of obstacles M.
    #[getter]
    fn obstacle_count(&self) -> usize {
        self.inner.region.obstacle_count()
    }

    /// The map centre z_c given by the scene (complex), or None (the map then picks one).
    #[getter]
    fn center(&self) -> Option<C64> {
        self.inner.center
    }

    /// The navigation goal (complex), or None if the scene has no [navigation] table.
    #[getter]
    fn goal(&self) -> Option<C64> {
        self.inner.navigation.map(|n| n.goal)
    }

    /// The navigation-function exponent k, or None without [navigation].
    #[getter]
    fn k(&self) -> Option<f64> {
        self.inner.navigation.map(|n| n.k)
    }

    /// The navigation function the scene asks for ("koditschek-rimon" or "harmonic", from
    /// `[navigation] function`), or None without [navigation].
    #[getter]
    fn function(&self) -> Option<&'static str> {
        self.inner.navigation.map(|n| n.function.name())
    }

    /// The robot radius the workspace was grown by, or None (a point robot).
    #[getter]
    fn robot_radius(&self) -> Option<f64> {
        self.inner.robot_radius
    }

    /// The robots as dicts: model, start (complex), gain, mass, damping (dynamic), speed (or
    /// None); unicycles also heading, max_speed, max_turn_rate, max_acceleration, reverse,
    /// final_heading.
    #[getter]
    fn robots<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .robots
            .iter()
            .map(|r| {
                let d = PyDict::new(py);
                d.set_item("model", r.model.name())?;
                d.set_item("start", r.start)?;
                d.set_item("gain", r.gain)?;
                if r.model == RobotModel::Dynamic {
                    d.set_item("mass", r.mass)?;
                    d.set_item("damping", r.damping)?;
                }
                d.set_item("speed", r.speed)?;
                if let Some(u) = &r.unicycle {
                    d.set_item("heading", u.heading)?;
                    d.set_item("max_speed", u.max_speed)?;
                    d.set_item("max_turn_rate", u.max_turn_rate)?;
                    d.set_item("max_acceleration", u.max_acceleration)?;
                    d.set_item("reverse", u.reverse)?;
                    d.set_item("final_heading", u.final_heading)?;
                }
                Ok(d)
            })
            .collect()
    }

    /// The simulated time limit of the scene's [simulation] table (default 200).
    #[getter]
    fn t_max(&self) -> f64 {
        self.inner.simulation.t_max
    }

    /// The arrival distance to the goal of the scene's [simulation] table (default 1e-6).
    #[getter]
    fn goal_tolerance(&self) -> f64 {
        self.inner.simulation.goal_tolerance
    }

    /// (xmin, ymin, xmax, ymax) of the workspace.
    #[getter]
    fn bounding_box(&self) -> (f64, f64, f64, f64) {
        let b = self.inner.region.bounding_box();
        (b.min.re, b.min.im, b.max.re, b.max.im)
    }

    /// The names of the boundaries, outer first then obstacles: e.g. "obstacles[1] (ellipse)".
    #[getter]
    fn boundary_names(&self) -> Vec<String> {
        self.inner
            .region
            .roles()
            .map(|role| self.inner.boundary_name(role).to_string())
            .collect()
    }

    /// boundaries(n=512) -> list[ndarray]
    ///
    /// Each boundary sampled at n equally spaced parameters, as complex arrays of length n:
    /// the outer boundary first (counter-clockwise), then the obstacles (clockwise).
    #[pyo3(signature = (n = 512))]
    fn boundaries<'py>(
        &self,
        py: Python<'py>,
        n: usize,
    ) -> PyResult<Vec<Bound<'py, PyArray1<C64>>>> {
        if n == 0 {
            return Err(PyValueError::new_err("n must be at least 1"));
        }
        let region = &self.inner.region;
        Ok(region
            .roles()
            .map(|role: BoundaryRole| {
                let curve = region.boundary(role);
                let zs: Vec<C64> = (0..n)
                    .map(|j| curve.point(std::f64::consts::TAU * j as f64 / n as f64))
                    .collect();
                PyArray1::from_vec(py, zs)
            })
            .collect())
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        format!(
            "Scene(obstacles={}, goal={}, robots={}, robot_radius={})",
            s.region.obstacle_count(),
            s.navigation.map_or("None".to_string(), |n| format!(
                "({}, {})",
                n.goal.re, n.goal.im
            )),
            s.robots.len(),
            s.robot_radius.map_or("None".to_string(), |r| r.to_string())
        )
    }
}

impl From<LibScene> for Scene {
    fn from(scene: LibScene) -> Self {
        Scene {
            inner: Arc::new(scene),
        }
    }
}

/// The grid of a `nav_msgs/OccupancyGrid`-shaped array.
fn read_grid(
    data: &Bound<'_, PyAny>,
    resolution: f64,
    origin: &[f64],
    occupied_thresh: f64,
    free_thresh: f64,
) -> PyResult<OccupancyGrid> {
    let py = data.py();
    let array = py.import("numpy")?.getattr("asarray")?.call1((data,))?;
    let untyped = array.cast::<PyUntypedArray>()?;
    if !matches!(untyped.dtype().kind(), b'i' | b'u') {
        return Err(PyTypeError::new_err(format!(
            "data must be an integer array (values −1 or 0…100), got dtype {}",
            untyped.dtype()
        )));
    }
    let shape = untyped.shape().to_vec();
    let [height, width] = shape[..] else {
        return Err(PyValueError::new_err(format!(
            "data must be 2-D (height, width) with row 0 at the origin, got shape {shape:?}; reshape msg.data to (msg.info.height, msg.info.width)"
        )));
    };
    if width == 0 || height == 0 || (width as u64) * (height as u64) > MAX_IMAGE_CELLS {
        return Err(PyValueError::new_err(format!(
            "data has {height}×{width} cells: it must hold 1 to {MAX_IMAGE_CELLS} cells"
        )));
    }
    if !(resolution > 0.0 && resolution.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "resolution must be positive and finite, got {resolution}"
        )));
    }
    let (x, y, yaw) = match origin {
        [x, y] => (*x, *y, 0.0),
        [x, y, yaw] => (*x, *y, *yaw),
        _ => {
            return Err(PyValueError::new_err(format!(
                "origin must be (x, y) or (x, y, yaw), got {} numbers",
                origin.len()
            )));
        }
    };
    if !(x.is_finite() && y.is_finite() && yaw.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "origin ({x}, {y}, yaw {yaw}) must be finite"
        )));
    }
    if !(0.0..=1.0).contains(&free_thresh)
        || !(0.0..=1.0).contains(&occupied_thresh)
        || free_thresh > occupied_thresh
    {
        return Err(PyValueError::new_err(format!(
            "thresholds must satisfy 0 ≤ free_thresh ≤ occupied_thresh ≤ 1, got free_thresh {free_thresh}, occupied_thresh {occupied_thresh}"
        )));
    }
    let values = array.call_method1("astype", ("int64",))?;
    let values = values.cast::<PyArrayDyn<i64>>()?.to_owned_array();
    let classify = Classification {
        mode: MapMode::Raw,
        negate: false,
        occupied_thresh,
        free_thresh,
    };
    let mut cells = Vec::with_capacity(width * height);
    for (k, &v) in values.iter().enumerate() {
        let cell = match v {
            -1 => Cell::Unknown,
            0..=100 => classify.classify(&[v as u8]),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "data[{}, {}] = {v}: an occupancy grid holds −1 (unknown) or 0…100",
                    k / width,
                    k % width
                )));
            }
        };
        cells.push(cell);
    }
    Ok(OccupancyGrid::new(
        width,
        height,
        resolution,
        C64::new(x, y),
        yaw,
        cells,
    ))
}

/// A point as the TOML pair [x, y]: from a complex number or a sequence of two numbers.
fn point_value(obj: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyComplex>() {
        let z: C64 = obj.extract()?;
        return Ok(toml::Value::Array(vec![z.re.into(), z.im.into()]));
    }
    let pair: Vec<f64> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err("a point must be (x, y) or a complex number"))?;
    match pair[..] {
        [x, y] => Ok(toml::Value::Array(vec![x.into(), y.into()])),
        _ => Err(PyValueError::new_err(format!(
            "a point must be (x, y), got {} numbers",
            pair.len()
        ))),
    }
}

/// A Python value (dict, list, str, bool, int, float, complex point) as a TOML value.
fn to_toml(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(obj.extract()?));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if obj.is_instance_of::<PyComplex>() {
        return point_value(obj);
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (key, value) in d.iter() {
            let key: String = key
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{what}: keys must be strings")))?;
            let v = to_toml(&value, &format!("{what}.{key}"))?;
            table.insert(key, v);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>()
        || obj.is_instance_of::<PyTuple>()
        || obj.hasattr("__array__")?
    {
        let items = obj
            .try_iter()?
            .map(|item| to_toml(&item?, what))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if let Ok(x) = obj.extract::<f64>() {
        // numpy scalars
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{what}: cannot use a value of type {} in a scene",
        obj.get_type().name()?
    )))
}
