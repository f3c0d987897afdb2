"""Type stubs of conav (the classes live in the compiled module conav._conav)."""

from os import PathLike
from typing import Any, Dict, Iterator, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

INSIDE: int
"""`Map.locate` code: in the open workspace."""
ON_BOUNDARY: int
"""`Map.locate` code: on a boundary (within the location tolerance)."""
OUTSIDE: int
"""`Map.locate` code: outside the closed workspace."""
MAX_EXPONENT: int
"""The largest exponent k a navigation function accepts."""

Complex = Union[complex, float, int]
"""A single point x + iy."""
Points = Union[npt.ArrayLike, complex]
"""Points: a complex number or array of any shape, or a real array of shape (..., 2)."""
Errors = Literal["raise", "nan"]
"""What a point that cannot be evaluated gives: an exception ("raise") or NaN answers."""
Function = Literal["koditschek-rimon", "harmonic"]
"""Which navigation function: Koditschek–Rimon (exponent k) or harmonic (no parameter)."""
Pose = Union[Tuple[float, float, float], Tuple[complex, float], npt.ArrayLike]
"""A unicycle pose (x, y, theta), (position, theta), or a real array of shape (3,) / (..., 3)."""
Path = Union[str, PathLike]

class Error(Exception):
    """Base class of every error conav raises."""

class SceneError(Error):
    """A scene (TOML text, file or occupancy grid) is malformed or invalid."""

class MapError(Error):
    """The conformal map could not be built, loaded or saved."""

class EvalError(Error):
    """A point is outside the workspace or not finite."""

class InverseError(Error):
    """T⁻¹ failed: the point is outside the sphere world or Newton's method did not converge."""

class NavigationError(Error):
    """The navigation function could not be built (goal outside the free space, bad k)."""

class ControlError(Error):
    """An invalid controller parameter (gain, mass, damping, speed, limits, dt)."""

class SimulationError(Error):
    """A mission could not be set up or a robot's run lost its guarantee."""

class Scene:
    """A validated scene: workspace, map settings, goal, robots, simulation limits."""

    @staticmethod
    def load(path: Path) -> Scene:
        """Reads and validates a scene file (TOML); named files are relative to its folder."""
    @staticmethod
    def from_toml(text: str, base_dir: Optional[Path] = None, name: str = "<string>") -> Scene:
        """Parses and validates scene text; named files are relative to `base_dir`."""
    @staticmethod
    def from_occupancy(
        data: npt.ArrayLike,
        resolution: float,
        origin: Sequence[float],
        *,
        robot_radius: Optional[float] = None,
        goal: Optional[Union[Sequence[float], complex]] = None,
        k: Optional[float] = None,
        function: Optional[Function] = None,
        center: Optional[Union[Sequence[float], complex]] = None,
        robots: Optional[Sequence[dict[str, Any]]] = None,
        occupied_thresh: float = 0.65,
        free_thresh: float = 0.196,
        smoothing: Optional[float] = None,
        min_speck_cells: Optional[int] = None,
        tolerance: Optional[float] = None,
        nodes: Optional[int] = None,
        t_max: Optional[float] = None,
        goal_tolerance: Optional[float] = None,
        name: str = "occupancy grid",
    ) -> Scene:
        """A scene on a nav_msgs/OccupancyGrid-shaped (height, width) integer array.

        Row 0 is at `origin` (the bottom of the map); values −1 (unknown) or 0…100 (occupied
        if value/100 > occupied_thresh, free if < free_thresh, else unknown).
        """
    @property
    def obstacle_count(self) -> int:
        """Number of obstacles M."""
    @property
    def center(self) -> Optional[complex]:
        """The scene's map centre z_c, or None (the map picks one)."""
    @property
    def goal(self) -> Optional[complex]:
        """The navigation goal, or None without [navigation]."""
    @property
    def k(self) -> Optional[float]:
        """The navigation-function exponent, or None without [navigation]."""
    @property
    def function(self) -> Optional[Function]:
        """The navigation function of [navigation] (default "koditschek-rimon"), or None."""
    @property
    def robot_radius(self) -> Optional[float]:
        """The robot radius the workspace was grown by, or None."""
    @property
    def robots(self) -> list[dict[str, Any]]:
        """The robots: model, start (complex), gain, mass, damping, speed; unicycle limits."""
    @property
    def t_max(self) -> float:
        """The simulated time limit."""
    @property
    def goal_tolerance(self) -> float:
        """The arrival distance to the goal."""
    @property
    def bounding_box(self) -> Tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the workspace."""
    @property
    def boundary_names(self) -> list[str]:
        """Boundary names, outer first: e.g. "obstacles[1] (ellipse)"."""
    def boundaries(self, n: int = 512) -> list[npt.NDArray[np.complex128]]:
        """Each boundary sampled at n parameters (outer first), as complex arrays."""

class Map:
    """The conformal map T: workspace → sphere world, T(z_c) = 0, T′(z_c) > 0."""

    @staticmethod
    def build(
        scene: Scene,
        *,
        nodes: Optional[int] = None,
        tolerance: Optional[float] = None,
        max_sweeps: Optional[int] = None,
    ) -> Map:
        """Builds the map of the scene's workspace (GIL released)."""
    @staticmethod
    def load(path: Path, scene: Scene) -> Map:
        """Loads a saved map, checked against the scene's geometry."""
    def save(self, path: Path) -> None:
        """Writes the map (versioned JSON with the geometry's fingerprint)."""
    @property
    def report(self) -> dict[str, Any]:
        """The fields of `conav map --json` (without timing)."""
    def timing(self) -> dict[str, float]:
        """Median eval/checked_eval/query/inverse times on this machine (ns)."""
    @property
    def center(self) -> complex:
        """The map centre z_c."""
    @property
    def circles(self) -> npt.NDArray[np.float64]:
        """The sphere-world obstacles, (M, 3) rows of (x, y, radius)."""
    @property
    def scene(self) -> Scene:
        """The scene the map belongs to."""
    @overload
    def eval(self, z: Complex, *, errors: Errors = "raise") -> Tuple[complex, complex]: ...
    @overload
    def eval(self, z: npt.ArrayLike, *, errors: Errors = "raise") -> Tuple[np.ndarray, np.ndarray]: ...
    def __call__(self, z: Points, *, errors: Errors = "raise") -> Tuple[Any, Any]:
        """The same as `eval`."""
    def inverse(self, w: Points, *, errors: Errors = "raise") -> Tuple[Any, Any]:
        """(T⁻¹(w), (T⁻¹)′(w)) for points of the closed sphere world."""
    def locate(self, z: Points) -> Tuple[Any, Any]:
        """(location, boundary) int64 arrays: INSIDE/ON_BOUNDARY/OUTSIDE and 0 outer, i+1 obstacle i, −1."""
    def navigation(
        self,
        goal: Optional[complex] = None,
        k: Optional[int] = None,
        *,
        function: Optional[Function] = None,
    ) -> Navigation:
        """φ∘T for the goal (default: the scene's), function and exponent (defaults: the scene's)."""

class Atlas:
    """Overlapping conformal charts covering a building's free space (rooms behind doors,
    long corridors), each with its own map onto its own sphere world."""

    @staticmethod
    def build(scene: Scene) -> Atlas:
        """Decomposes the free space and builds every chart (GIL released); ValueError if one
        chart serves the scene (use Map.build), MapError if no chart can be built."""
    @staticmethod
    def load(path: Path, scene: Scene) -> Atlas:
        """An atlas saved by `save` or `conav map --save`, checked against the scene's grid."""
    def save(self, path: Path) -> None:
        """Writes every chart's region and map into one versioned file, atomically."""
    @property
    def report(self) -> Dict[str, Any]:
        """The fields of `conav map --json` on an atlas: charts, not_built, doors, …"""
    @property
    def scene(self) -> Scene: ...
    def __len__(self) -> int:
        """The number of charts."""
    def eval(self, z: Points) -> Tuple[Any, Any, Any]:
        """(chart, T(z), T′(z)): the chart holding each point deepest (-1 outside every chart,
        then NaN values) and that chart's map, in the forms of Map.eval."""
    def route(self, start: complex, goal: complex) -> Dict[str, Any]:
        """charts, local_goals (complex), balls, length of the route from start to goal."""
    def simulate(self) -> AtlasSimulation:
        """The scene's robots run through the charts (GIL released): one AtlasRun per robot —
        a Run's arrays and summary, plus chart (per sample), route (as Atlas.route),
        switch_times, closest_to_blocked — and the summary.json of `conav simulate`.
        (It used to return a list of dicts: their reached_goal, stop and time are now in
        run.summary, their route (a list of charts) is run.route["charts"].)"""
    def controller(
        self,
        robot: int = 0,
        *,
        dt: Optional[float] = None,
        start: Optional[complex] = None,
    ) -> AtlasController:
        """The real-time controller of scene.robots[robot] through the charts towards the
        scene's goal, from start (default the robot's); IndexError for a robot the scene does
        not have, SimulationError without a route."""

class AtlasController:
    """A robot's real-time controller on an atlas: hands over to the next chart inside the
    switching ball of the current stage (never back), then the chart's one-map command."""

    @property
    def model(self) -> Literal["kinematic", "dynamic", "unicycle"]: ...
    @property
    def stage(self) -> int:
        """The current stage (index into route["charts"])."""
    @property
    def chart(self) -> int:
        """The chart of the current stage."""
    @property
    def dt(self) -> Optional[float]: ...
    @property
    def route(self) -> Dict[str, Any]:
        """charts, local_goals (complex), balls, length, as Atlas.route."""
    def command(
        self,
        state: Union[Complex, Pose, npt.ArrayLike],
        velocity: Optional[Union[Complex, float, npt.ArrayLike]] = None,
        *,
        dt: Optional[float] = None,
    ) -> Tuple[Any, int]:
        """(command, chart): kinematic velocity, dynamic force (complex or (2,) as the state),
        unicycle (v, omega); EvalError for a state outside the current chart or not finite."""
    def replan(self, start: complex) -> AtlasController:
        """A new controller for the same robot and goal from start, at its first stage."""

class Navigation:
    """A navigation function (Koditschek–Rimon or harmonic) pulled back to the workspace, φ∘T."""

    def __init__(
        self,
        map: Map,
        goal: Optional[complex] = None,
        k: Optional[int] = None,
        *,
        function: Optional[Function] = None,
    ) -> None: ...
    @property
    def goal(self) -> complex:
        """The workspace goal."""
    @property
    def k(self) -> Optional[int]:
        """The Koditschek–Rimon exponent k (None for the harmonic function)."""
    @property
    def function(self) -> Function:
        """Which navigation function."""
    @property
    def harmonic_measures(self) -> Optional[npt.NDArray[np.float64]]:
        """The harmonic function's a_k per obstacle (outer: 1 − their sum); None for Koditschek–Rimon."""
    @property
    def goal_image(self) -> complex:
        """T(goal)."""
    @property
    def goal_curvature(self) -> float:
        """The Hessian of φ∘T at the goal is this times the identity."""
    @property
    def map(self) -> Map:
        """The map T."""
    @property
    def sphere(self) -> SphereNavigation:
        """φ on the sphere world for the goal image."""
    def value(self, z: Points, *, errors: Errors = "raise") -> Any:
        """φ∘T at the points (floats of the points' shape)."""
    def gradient(self, z: Points, *, errors: Errors = "raise") -> Any:
        """∇(φ∘T) = conj(T′)·∇φ(T), in the points' form."""
    def eval(self, z: Points, *, errors: Errors = "raise") -> Tuple[Any, Any]:
        """(value, gradient) from one evaluation of T per point."""
    def hessian(self, z: Points, *, errors: Errors = "raise") -> npt.NDArray[np.float64]:
        """The Hessian of φ∘T (from T″): shape points' shape + (2, 2)."""

class SphereNavigation:
    """A navigation function (Koditschek–Rimon or harmonic) on a sphere world."""

    def __init__(
        self,
        circles: npt.ArrayLike,
        goal: complex,
        k: Optional[int] = None,
        *,
        function: Function = "koditschek-rimon",
    ) -> None: ...
    @property
    def goal(self) -> complex:
        """The goal q_d."""
    @property
    def k(self) -> Optional[int]:
        """The Koditschek–Rimon exponent k (None for the harmonic function)."""
    @property
    def function(self) -> Function:
        """Which navigation function."""
    @property
    def goal_curvature(self) -> float:
        """The Hessian of φ at the goal is this times the identity."""
    @property
    def harmonic_measures(self) -> Optional[npt.NDArray[np.float64]]:
        """The harmonic function's a_k per obstacle; None for Koditschek–Rimon."""
    @property
    def green_residual(self) -> Optional[Tuple[float, int]]:
        """The harmonic function's (boundary residual, Fourier modes per circle); None for Koditschek–Rimon."""
    def value(self, w: Points) -> Any:
        """φ at the points (1 on and beyond the boundaries; NaN for NaN)."""
    def gradient(self, w: Points) -> Any:
        """∇φ in the points' form."""
    def hessian(self, w: Points) -> npt.NDArray[np.float64]:
        """[[φ_xx, φ_xy], [φ_xy, φ_yy]]: shape points' shape + (2, 2)."""

class Kinematic:
    """ẋ = u = −K ∇(φ∘T)(x), optionally speed-normalised."""

    def __init__(
        self,
        nav: Navigation,
        gain: float = 1.0,
        speed: Optional[float] = None,
        slowdown_radius: Optional[float] = None,
    ) -> None: ...
    @property
    def gain(self) -> float:
        """The gain K."""
    @property
    def speed(self) -> Optional[float]:
        """The cruise speed, or None."""
    def command(self, x: Points, *, errors: Errors = "raise") -> Any:
        """The velocity command at the position(s) x, in the form of x."""

class Dynamic:
    """m ẍ = u = −K ∇(φ∘T)(x) − λ ẋ."""

    def __init__(self, nav: Navigation, gain: float = 1.0, mass: float = 1.0, damping: float = 1.0) -> None: ...
    @property
    def gain(self) -> float:
        """The gain K."""
    @property
    def mass(self) -> float:
        """The mass m."""
    @property
    def damping(self) -> float:
        """The damping λ."""
    def command(self, x: Points, v: Points, *, errors: Errors = "raise") -> Any:
        """The force at position(s) x and velocity(ies) v (acceleration = force / mass)."""

class Unicycle:
    """A differential-drive robot on a navigation function: (v, ω) with |v| ≤ max_speed, |ω| ≤ max_turn_rate."""

    def __init__(
        self,
        nav: Navigation,
        max_speed: float = 0.5,
        max_turn_rate: float = 2.0,
        *,
        max_acceleration: Optional[float] = None,
        reverse: bool = False,
        final_heading: Optional[float] = None,
        heading_gain: Optional[float] = None,
        slowdown_radius: Optional[float] = None,
        handover_radius: Optional[float] = None,
    ) -> None: ...
    @property
    def max_speed(self) -> float:
        """|v| ≤ max_speed."""
    @property
    def max_turn_rate(self) -> float:
        """|ω| ≤ max_turn_rate (rad/s)."""
    @property
    def max_acceleration(self) -> Optional[float]:
        """|v̇| ≤ max_acceleration, or None."""
    @property
    def reverse(self) -> bool:
        """Whether v < 0 is allowed."""
    @property
    def final_heading(self) -> Optional[float]:
        """The heading to arrive with (wrapped to (−π, π]), or None."""
    @property
    def heading_gain(self) -> float:
        """The heading gain k (1/s)."""
    @property
    def slowdown_radius(self) -> float:
        """r of σ = d/√(d² + r²)."""
    @property
    def handover_radius(self) -> Optional[float]:
        """The pose controller's ball around the goal (with a final heading), or None."""
    @property
    def heading_tolerance(self) -> float:
        """The arrival tolerance of the final heading (rad)."""
    @property
    def goal(self) -> complex:
        """The goal."""
    @overload
    def command(
        self, pose: Tuple[float, float, float], speed: Optional[float] = None, *, dt: Optional[float] = None, errors: Errors = "raise"
    ) -> Tuple[float, float]: ...
    @overload
    def command(
        self, pose: npt.ArrayLike, speed: Optional[npt.ArrayLike] = None, *, dt: Optional[float] = None, errors: Errors = "raise"
    ) -> Tuple[Any, Any]: ...
    def evaluate(self, pose: Pose) -> dict[str, Any]:
        """v, omega, phi, lyapunov and phase ("descent" / "final_pose") at one pose."""
    def arrived(self, pose: Pose, tolerance: Optional[float] = None) -> bool:
        """At the goal (and the final heading) within the tolerances."""

class Controller:
    """The real-time controller: one measured state → one command, limits applied."""

    def __init__(
        self,
        robot: Union[Kinematic, Dynamic, Unicycle],
        *,
        dt: Optional[float] = None,
        max_speed: Optional[float] = None,
    ) -> None: ...
    @property
    def robot(self) -> Union[Kinematic, Dynamic, Unicycle]:
        """The robot this controller drives."""
    @property
    def model(self) -> Literal["kinematic", "dynamic", "unicycle"]:
        """The robot model."""
    @property
    def dt(self) -> Optional[float]:
        """The control period, or None."""
    @property
    def max_speed(self) -> Optional[float]:
        """A kinematic robot's speed limit, or None."""
    def command(
        self,
        state: Union[Complex, Pose, npt.ArrayLike],
        velocity: Optional[Union[Complex, float, npt.ArrayLike]] = None,
        *,
        dt: Optional[float] = None,
    ) -> Any:
        """Kinematic: velocity; dynamic: force (complex or (2,) as the state); unicycle: (v, omega)."""

class Run:
    """One robot's run: arrays of the samples and the summary (with `verified`)."""

    index: int
    model: str
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.complex128]
    v: npt.NDArray[np.complex128]
    theta: Optional[npt.NDArray[np.float64]]
    speed: Optional[npt.NDArray[np.float64]]
    omega: Optional[npt.NDArray[np.float64]]
    phi: npt.NDArray[np.float64]
    lyapunov: npt.NDArray[np.float64]
    summary: dict[str, Any]
    @property
    def xy(self) -> npt.NDArray[np.float64]:
        """Positions as (N, 2)."""

class AtlasRun(Run):
    """One robot's run through an atlas: a Run (phi is the navigation function of the chart in
    use, lyapunov each stage's own; summary has the fields of a run in `conav simulate`'s
    summary.json for an atlas scene: verdict, route, switches, stages, …) and the charts."""

    chart: npt.NDArray[np.int64]
    """The chart of every sample, shape (N,)."""
    route: Dict[str, Any]
    """The route planned from the robot's start: charts, local_goals, balls, length, as
    Atlas.route."""
    switch_times: npt.NDArray[np.float64]
    """Hand-over times, increasing; each is the time of the last sample on the chart handed
    over from (len(route["charts"]) - 1 of them for a run that arrived)."""
    closest_to_blocked: float
    """The path's smallest distance to an occupied, unknown or outside cell."""

class AtlasSimulation:
    """The outcome of `Atlas.simulate`: a sequence of its runs (len, indexing, iteration)."""

    runs: list[AtlasRun]
    goal: complex
    atlas: Atlas
    summary: dict[str, Any]
    """goal, navigation, atlas (report), simulation_seconds, runs: `conav simulate`'s
    summary.json."""
    @property
    def verified(self) -> bool:
        """Every run reached the goal safely with a non-increasing Lyapunov function on every
        stage."""
    @overload
    def __getitem__(self, index: int) -> AtlasRun: ...
    @overload
    def __getitem__(self, index: slice) -> list[AtlasRun]: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[AtlasRun]: ...

class Simulation:
    """The outcome of `simulate`: a sequence of its runs (len, indexing, iteration)."""

    runs: list[Run]
    goal: complex
    k: Optional[int]
    map: Map
    summary: dict[str, Any]
    @property
    def verified(self) -> bool:
        """Every run reached the goal safely with a non-increasing Lyapunov function."""
    @overload
    def __getitem__(self, index: int) -> Run: ...
    @overload
    def __getitem__(self, index: slice) -> list[Run]: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[Run]: ...

def simulate(
    scene: Scene,
    map: Optional[Map] = None,
    *,
    goal: Optional[complex] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    max_steps: Optional[int] = None,
) -> Simulation:
    """Runs the scene's robots to the goal on the map (built if None)."""
