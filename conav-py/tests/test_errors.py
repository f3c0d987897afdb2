"""Every error path raises a conav.Error subclass (or TypeError/ValueError for bad Python
arguments) with the library's message; nothing crashes the interpreter."""

import numpy as np
import pytest

import conav
from conftest import scene_path

BASE = """
[workspace]
boundary = { shape = "circle", center = [0, 0], radius = 1.0 }
[[obstacles]]
shape = "circle"
center = [0.4, 0.0]
radius = 0.2
"""


def test_hierarchy():
    for cls in [conav.SceneError, conav.MapError, conav.EvalError, conav.InverseError,
                conav.NavigationError, conav.ControlError, conav.SimulationError]:
        assert issubclass(cls, conav.Error) and issubclass(cls, Exception)


@pytest.mark.parametrize(
    "text, message",
    [
        ("[workspace", "TOML|expected|invalid"),
        (BASE + "[navigation]\ngoal = [0.4, 0.0]\n", r"navigation\.goal"),
        (BASE + "[navigation]\ngoal = [0.0, 0.5]\nk = 0\n", r"navigation\.k"),
        (BASE + "[bogus]\nx = 1\n", "bogus"),
        (BASE.replace("radius = 0.2", "radius = 0.7"), "obstacles|boundary|intersect|overlap|outside"),
        (BASE + "[[robots]]\nmodel = \"kinematic\"\nstart = [0.0, 0.5]\nmass = 2.0\n", r"robots\[0\]\.mass"),
    ],
)
def test_scene_errors(text, message):
    with pytest.raises(conav.SceneError, match=message):
        conav.Scene.from_toml(text, name="test.toml")


def test_scene_file_errors(tmp_path):
    with pytest.raises(conav.SceneError, match="cannot read"):
        conav.Scene.load(tmp_path / "missing.toml")


def test_map_errors(fig2_scene, tmp_path):
    with pytest.raises(conav.MapError, match="cannot|No such|read"):
        conav.Map.load(tmp_path / "missing.json", fig2_scene)
    other = conav.Scene.from_toml(BASE)
    T = conav.Map.build(other)
    T.save(tmp_path / "other.json")
    with pytest.raises(conav.MapError, match="fingerprint|geometry|obstacles"):
        conav.Map.load(tmp_path / "other.json", fig2_scene)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(conav.MapError):
        conav.Map.load(tmp_path / "bad.json", other)
    with pytest.raises(conav.MapError):
        T.save(tmp_path / "no" / "such" / "dir" / "m.json")
    with pytest.raises(conav.MapError, match="converge|sweeps"):
        conav.Map.build(fig2_scene, max_sweeps=1)
    with pytest.raises(ValueError, match="tolerance"):
        conav.Map.build(other, tolerance=2.0)


def test_navigation_and_control_errors(fig2):
    with pytest.raises(conav.NavigationError, match="goal"):
        fig2.navigation(goal=5.0 + 0j)
    with pytest.raises(conav.NavigationError):
        fig2.navigation(goal=0j, k=0)
    with pytest.raises(conav.NavigationError):
        conav.SphereNavigation([[0.0, 0.0, 0.5]], 0.1 + 0j)
    nav = fig2.navigation()
    with pytest.raises(conav.ControlError, match="gain"):
        conav.Kinematic(nav, gain=-1.0)
    with pytest.raises(conav.ControlError, match="speed"):
        conav.Kinematic(nav, speed=0.0)
    with pytest.raises(conav.ControlError, match="damping"):
        conav.Dynamic(nav, damping=-1.0)
    with pytest.raises(conav.ControlError, match="mass"):
        conav.Dynamic(nav, mass=float("nan"))
    with pytest.raises(conav.EvalError, match=r"x: point \(9, 9\) is outside"):
        conav.Kinematic(nav).command(9 + 9j)
    with pytest.raises(ValueError, match="same form"):
        conav.Dynamic(nav).command(np.zeros(3, complex), np.zeros(2, complex))
    with pytest.raises(conav.EvalError):
        nav.value(np.array([0.1, np.nan + 0j]))
    assert np.isnan(nav.value(np.array([0.1, np.nan + 0j]), errors="nan")[1])


def test_simulation_errors():
    scene = conav.Scene.from_toml(BASE)
    with pytest.raises(conav.SimulationError, match="navigation"):
        conav.simulate(scene)
    with_nav = conav.Scene.from_toml(
        BASE + "[navigation]\ngoal = [-0.5, 0.0]\n[[robots]]\nmodel = \"kinematic\"\nstart = [0.0, 0.6]\n"
    )
    with pytest.raises(conav.SimulationError, match="rtol"):
        conav.simulate(with_nav, rtol=-1.0)
    with pytest.raises(conav.SimulationError, match="goal"):
        conav.simulate(with_nav, goal=0.4 + 0j)


def test_occupancy_argument_errors():
    free = np.zeros((20, 20), np.int8)
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = 100
    with pytest.raises(TypeError, match="integer"):
        conav.Scene.from_occupancy(free.astype(float), 0.1, (0, 0))
    with pytest.raises(ValueError, match="2-D"):
        conav.Scene.from_occupancy(free.ravel(), 0.1, (0, 0))
    bad = free.copy()
    bad[3, 4] = 101
    with pytest.raises(ValueError, match=r"data\[3, 4\] = 101"):
        conav.Scene.from_occupancy(bad, 0.1, (0, 0))
    with pytest.raises(ValueError, match="resolution"):
        conav.Scene.from_occupancy(free, 0.0, (0, 0))
    with pytest.raises(ValueError, match="origin"):
        conav.Scene.from_occupancy(free, 0.1, (0, 0, 0, 0))
    with pytest.raises(ValueError, match="thresh"):
        conav.Scene.from_occupancy(free, 0.1, (0, 0), free_thresh=0.9)
    with pytest.raises(ValueError, match="cells"):
        conav.Scene.from_occupancy(np.zeros((0, 5), np.int8), 0.1, (0, 0))
    with pytest.raises(conav.SceneError, match=r"navigation\.goal"):
        conav.Scene.from_occupancy(free, 0.1, (0, 0), goal=(5.0, 5.0))
    with pytest.raises(conav.SceneError, match=r"robots\[0\]\.gain"):
        conav.Scene.from_occupancy(
            free, 0.1, (0, 0), goal=(1.0, 1.0),
            robots=[{"model": "kinematic", "start": (1.5, 1.0), "gain": -2.0}],
        )
