"""Scene.from_occupancy: an OccupancyGrid-shaped array gives the same scene as the same map
written as a map_server PGM + YAML file (boundaries and map values bit for bit)."""

import numpy as np
import pytest

import conav


def room():
    """A 6 m × 4 m room at 5 cm (row 0 at the bottom) with walls, a desk and some unknown
    cells: the values a nav_msgs/OccupancyGrid holds."""
    h, w = 80, 120
    data = np.zeros((h, w), np.int8)
    data[:2, :] = data[-2:, :] = 100
    data[:, :2] = data[:, -2:] = 100
    data[30:45, 50:70] = 100  # desk
    data[60:64, 30:34] = -1  # an unseen patch
    data[10, 100] = 55  # between the thresholds: unknown
    return data


OPTS = dict(robot_radius=0.15, goal=(1.0, 1.0),
            robots=[{"model": "kinematic", "start": (5.0, 3.0), "speed": 0.5},
                    {"model": "dynamic", "start": 4.5 + 1.0j, "damping": 3.0}])


def write_map_server(tmp_path, data, res, origin):
    # map_server: the image's first row is the top of the map; trinary, dark = occupied.
    pixels = np.where(data == 100, 0, np.where(data == 0, 254, 205)).astype(np.uint8)[::-1]
    h, w = pixels.shape
    (tmp_path / "room.pgm").write_bytes(f"P5\n{w} {h}\n255\n".encode() + pixels.tobytes())
    (tmp_path / "room.yaml").write_text(
        f"image: room.pgm\nresolution: {res}\norigin: [{origin[0]}, {origin[1]}, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
    )
    (tmp_path / "room.toml").write_text(
        "[workspace]\noccupancy_map = \"room.yaml\"\nrobot_radius = 0.15\n"
        "[navigation]\ngoal = [1.0, 1.0]\n"
        "[[robots]]\nmodel = \"kinematic\"\nstart = [5.0, 3.0]\nspeed = 0.5\n"
        "[[robots]]\nmodel = \"dynamic\"\nstart = [4.5, 1.0]\ndamping = 3.0\n"
    )
    return tmp_path / "room.toml"


@pytest.fixture(scope="module")
def memory_scene():
    return conav.Scene.from_occupancy(room(), 0.05, (-0.5, -0.5), **OPTS)


def test_same_as_map_server_file(tmp_path, memory_scene):
    data = room()
    data[10, 100] = -1  # a PGM pixel is trinary: 55 % is unknown either way
    file_scene = conav.Scene.load(write_map_server(tmp_path, data, 0.05, (-0.5, -0.5)))
    assert memory_scene.obstacle_count == file_scene.obstacle_count == 2
    for a, b in zip(memory_scene.boundaries(256), file_scene.boundaries(256)):
        assert np.array_equal(a, b)
    assert memory_scene.robots == file_scene.robots
    assert memory_scene.robot_radius == 0.15 and memory_scene.goal == 1 + 1j


def test_grid_map_and_control_loop(memory_scene):
    T = conav.Map.build(memory_scene)
    rep = T.report
    assert rep["converged"] and rep["occupancy"]["width"] == 120 and rep["occupancy"]["height"] == 80
    assert rep["occupancy"]["clearance_kept"] >= 0.15
    nav = T.navigation()
    kin = conav.Kinematic(nav, speed=0.5)
    x, dt = complex(memory_scene.robots[0]["start"]), 0.05
    for _ in range(400):
        x += dt * kin.command(x)
    assert abs(x - nav.goal) < 0.05, abs(x - nav.goal)
    sim = conav.simulate(memory_scene, T)
    fast, dynamic = sim.runs
    assert fast.summary["verified"], fast.summary
    # The dynamic robot (speed-normalised by default, damping 3 added): safe, energy non-increasing.
    assert dynamic.summary["min_clearance"] > 0 and dynamic.summary["lyapunov"]["non_increasing"]


def test_thresholds_and_yaw():
    data = room()
    # 55 % is free with free_thresh 0.6: the same cells as writing 0 there.
    a = conav.Scene.from_occupancy(data, 0.05, (-0.5, -0.5), free_thresh=0.6, **OPTS)
    d2 = data.copy()
    d2[10, 100] = 0
    b = conav.Scene.from_occupancy(d2, 0.05, (-0.5, -0.5), **OPTS)
    for p, q in zip(a.boundaries(64), b.boundaries(64)):
        assert np.array_equal(p, q)
    # A rotated grid: the free space is rotated about the origin.
    yaw = 0.3
    rot = np.exp(1j * yaw)
    c = conav.Scene.from_occupancy(
        data, 0.05, (0.0, 0.0, yaw), robot_radius=0.15, goal=complex(1.5 + 1.5j) * rot
    )
    (x0, y0, x1, y1) = c.bounding_box
    corners = np.array([0, 6, 6 + 4j, 4j]) * rot
    assert x0 >= corners.real.min() and x1 <= corners.real.max()
    assert y0 >= corners.imag.min() and y1 <= corners.imag.max()
