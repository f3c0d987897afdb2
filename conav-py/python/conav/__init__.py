"""conav — conformal navigation transformations for robot navigation in 2-D workspaces.

A workspace (a bounded region with M smooth obstacles) is mapped conformally onto a sphere
world (the unit disk minus M disks); a navigation function (Koditschek–Rimon or harmonic)
pulled back through the map drives kinematic, dynamic and differential-drive (unicycle) robots
to a goal without touching an obstacle.
This package is the Rust library itself, compiled (PyO3); arrays are evaluated in parallel in
Rust with the GIL released.

Typical use::

    import numpy as np, conav
    scene = conav.Scene.load("scenes/paper-fig2.toml")
    T = conav.Map.build(scene)               # the expensive solve, once
    w, dw = T(np.array([0.1 + 0.2j, -0.3j])) # T and T′ at any array of points
    nav = T.navigation()                     # φ∘T for the scene's goal
    u = conav.Kinematic(nav).command(0.1 + 0.2j)
    ctrl = conav.Controller(conav.Unicycle(nav, max_speed=0.5, max_turn_rate=2.0))
    v, omega = ctrl.command((0.5, 0.2, 1.0)) # pose (x, y, θ) → command, limits applied
    sim = conav.simulate(scene, T)           # the scene's robots, as numpy arrays

A building (a grid map with rooms behind doors) is covered by an atlas of charts::

    atlas = conav.Atlas.build(conav.Scene.load("scenes/three-rooms/three-rooms.toml"))
    chart, w, dw = atlas.eval(np.array([1.5 + 1j]))  # the chart of each point, its T and T′
    sim = atlas.simulate()                    # AtlasRuns: a Run's arrays, chart, route, switch_times
    ctrl = atlas.controller(0)                # robots[0]'s real-time controller on the charts
    u, chart = ctrl.command(1.5 + 1j)         # state → command and the chart that gave it

Points are complex numbers or arrays (any shape), or real arrays of shape (..., 2); answers
come back in the same form. A point outside the workspace or not finite raises
``conav.EvalError`` (or gives NaN answers with ``errors="nan"``). Every error conav raises is a
``conav.Error``; bad array shapes and dtypes raise ``ValueError`` / ``TypeError``.
"""

from ._conav import (
    INSIDE,
    Atlas,
    AtlasController,
    AtlasRun,
    AtlasSimulation,
    MAX_EXPONENT,
    ON_BOUNDARY,
    OUTSIDE,
    ControlError,
    Controller,
    Dynamic,
    Error,
    EvalError,
    InverseError,
    Kinematic,
    Map,
    MapError,
    Navigation,
    NavigationError,
    Run,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
    SphereNavigation,
    Unicycle,
    __version__,
    simulate,
)

__all__ = [
    "Atlas",
    "AtlasController",
    "AtlasRun",
    "AtlasSimulation",
    "ControlError",
    "Controller",
    "Dynamic",
    "Error",
    "EvalError",
    "INSIDE",
    "InverseError",
    "Kinematic",
    "MAX_EXPONENT",
    "Map",
    "MapError",
    "Navigation",
    "NavigationError",
    "ON_BOUNDARY",
    "OUTSIDE",
    "Run",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "SphereNavigation",
    "Unicycle",
    "__version__",
    "simulate",
]
