"""conav.Atlas on the shipped three-room building: the charts agree with `conav map --json`,
eval answers with the chart and agrees bit for bit with `conav eval`, save/load round-trips,
the robots arrive through the doors and keep the robot radius from every occupied cell, and
their typed runs are `conav simulate`'s summary.json and trajectories.csv."""

import json
import subprocess

import numpy as np
import pytest

import conav
from conftest import SCENES

BUILDING = SCENES / "three-rooms" / "three-rooms.toml"


@pytest.fixture(scope="module")
def building():
    scene = conav.Scene.load(BUILDING)
    return scene, conav.Atlas.build(scene)


def test_report_matches_the_cli(building, cli):
    scene, atlas = building
    report = atlas.report
    assert report["atlas"] is True and report["converged"] is True
    assert len(atlas) == len(report["charts"]) >= 4
    out = subprocess.run([cli, "map", str(BUILDING), "--json"], capture_output=True, check=True)
    cli_report = json.loads(out.stdout)
    assert [c["sweeps"] for c in report["charts"]] == [c["sweeps"] for c in cli_report["charts"]]
    assert [c["nodes"] for c in report["charts"]] == [c["nodes"] for c in cli_report["charts"]]
    for c in report["charts"]:
        assert c["best_change"] < 1e-13
    assert "charts" in repr(atlas)


def test_eval_names_the_chart_and_agrees_with_the_cli(building, cli, tmp_path):
    _, atlas = building
    z = np.array([1.5 + 1.0j, 2.5 + 7.5j, 13.0 + 8.0j, 5.0 + 5.0j])
    chart, w, dw = atlas.eval(z)
    assert chart.dtype == np.int64 and chart.shape == (4,)
    assert (chart[:3] >= 0).all() and chart[3] == -1
    assert np.isnan(w[3]) and np.isnan(dw[3])
    assert (np.abs(w[:3]) < 1).all()
    points = tmp_path / "p.csv"
    points.write_text("x,y\n" + "".join(f"{p.real},{p.imag}\n" for p in z[:3]))
    out = subprocess.run(
        [cli, "eval", str(BUILDING), "--points", str(points)], capture_output=True, check=True
    )
    rows = [line.split(",") for line in out.stdout.decode().splitlines()[1:]]
    for k, row in enumerate(rows):
        assert int(row[2]) == chart[k]
        assert float(row[3]) == w[k].real and float(row[4]) == w[k].imag
        assert float(row[5]) == dw[k].real and float(row[6]) == dw[k].imag
    # (N, 2) real input gives (N, 2) real answers.
    pairs = np.stack([z.real, z.imag], axis=-1)
    chart2, w2, _ = atlas.eval(pairs)
    assert (chart2 == chart).all() and w2.shape == (4, 2)


def test_save_and_load_round_trip(building, tmp_path):
    scene, atlas = building
    path = tmp_path / "building.atlas.json"
    atlas.save(path)
    loaded = conav.Atlas.load(path, scene)
    z = np.array([1.5 + 1.0j, 7.0 + 5.0j, 12.0 + 2.0j])
    for a, b in zip(atlas.eval(z), loaded.eval(z)):
        assert (a == b).all()
    path.write_text(path.read_text()[:1000])
    with pytest.raises(conav.MapError, match="not a saved atlas"):
        conav.Atlas.load(path, scene)


@pytest.fixture(scope="module")
def runs(building):
    _, atlas = building
    return atlas.simulate()


def test_robots_arrive_through_the_doors(building, runs):
    _, atlas = building
    route = atlas.route(1.5 + 1.0j, 13.0 + 8.0j)
    assert len(route["charts"]) >= 3 and route["local_goals"][-1] == 13.0 + 8.0j
    assert len(runs) == 4 and runs.verified
    for run in runs:
        assert run.summary["reached_goal"], run.summary["stop"]
        assert run.summary["verified"], run.summary
        assert run.closest_to_blocked >= 0.2
        assert len(run.switch_times) == len(run.route["charts"]) - 1
        assert run.t.shape == run.chart.shape == run.x.shape == run.phi.shape
        # The chart column follows the route.
        seen = [int(c) for k, c in enumerate(run.chart) if k == 0 or c != run.chart[k - 1]]
        assert seen == run.route["charts"]


def test_runs_are_typed_like_one_map_runs(building, runs):
    """atlas.simulate() gives an AtlasSimulation of AtlasRuns: Runs (the arrays and names of
    conav.simulate) with the chart per sample, the route Atlas.route plans from the robot's
    start, hand-over times at the samples where the chart changes."""
    _, atlas = building
    assert isinstance(runs, conav.AtlasSimulation)
    assert runs.atlas is atlas and runs.goal == 13.0 + 8.0j
    assert [r.index for r in runs] == [0, 1, 2, 3]
    assert runs[-1] is runs.runs[-1] and [r.index for r in runs[1:3]] == [1, 2]
    with pytest.raises(IndexError):
        runs[4]
    assert repr(runs) == "AtlasSimulation(runs=4, goal=(13, 8), charts=6, verified=True)"
    starts = [1.5 + 1.0j, 2.5 + 7.5j, 7.5 + 6.0j, 14.0 + 1.0j]
    for run in runs:
        assert isinstance(run, conav.AtlasRun) and isinstance(run, conav.Run)
        n = len(run.t)
        assert run.chart.dtype == np.int64 and run.chart.shape == (n,)
        assert run.x.dtype == np.complex128 and run.v.shape == run.lyapunov.shape == (n,)
        assert run.xy.shape == (n, 2) and (run.xy[:, 0] == run.x.real).all()
        if run.model == "unicycle":
            assert run.theta.shape == run.speed.shape == run.omega.shape == (n,)
        else:
            assert run.theta is None and run.speed is None and run.omega is None
        # The route is the one Atlas.route plans from the robot's start.
        start = complex(*run.summary["start"])
        assert start == starts[run.index]
        planned = atlas.route(start, runs.goal)
        assert run.route["charts"] == planned["charts"], (run.index, run.route, planned)
        assert np.array_equal(run.route["local_goals"], planned["local_goals"])
        assert np.array_equal(run.route["balls"], planned["balls"])
        assert run.route["length"] == planned["length"]
        assert run.summary["route"]["charts"] == planned["charts"]
        # Hand-overs: strictly increasing, each at the last sample of a chart.
        times = run.switch_times
        assert (np.diff(times) > 0).all(), times
        changes = np.flatnonzero(np.diff(run.chart))
        assert np.array_equal(run.t[changes], times), (run.index, run.t[changes], times)
        assert [s["t"] for s in run.summary["switches"]] == list(times)
        assert [s["from"] for s in run.summary["switches"]] == list(run.chart[changes])
        assert [s["to"] for s in run.summary["switches"]] == list(run.chart[changes + 1])
        assert run.closest_to_blocked == run.summary["closest_to_blocked"]
        charts = ", ".join(str(c) for c in planned["charts"])
        switches = ", ".join(f"{t:.4f}" for t in times)
        assert repr(run) == (
            f"AtlasRun(index={run.index}, model={run.model}, samples={n}, route=[{charts}], "
            f"switch_times=[{switches}], stop=GoalReached, verified=True)"
        ), repr(run)


def test_simulation_agrees_with_the_cli(building, runs, cli, tmp_path):
    """The summary is the summary.json `conav simulate` writes for the scene (but the clock
    and `verified`), and the arrays are its trajectories.csv columns, bit for bit."""
    scene, atlas = building
    atlas.save(tmp_path / "building.atlas.json")
    out = tmp_path / "out"
    subprocess.run(
        [cli, "simulate", str(BUILDING), "--map", str(tmp_path / "building.atlas.json"),
         "--out", str(out)],
        capture_output=True,
        check=True,
    )
    cli_summary = json.loads((out / "summary.json").read_text())
    summary = dict(runs.summary)
    for s in (summary, cli_summary):
        assert s.pop("simulation_seconds") >= 0
    assert summary.pop("runs") == cli_summary.pop("runs")
    assert summary == cli_summary
    # Each run's summary is its entry, with `verified`.
    for run, entry in zip(runs, runs.summary["runs"]):
        assert {k: v for k, v in run.summary.items() if k != "verified"} == entry
        assert run.summary["verified"] is True
    rows = (out / "trajectories.csv").read_text().splitlines()
    header = rows[0].split(",")
    table = [[float(v) if v else np.nan for v in row.split(",")] for row in rows[1:]]
    table = np.array(table)
    col = {name: table[:, k] for k, name in enumerate(header)}
    for run in runs:
        mask = col["run"] == run.index
        assert np.array_equal(run.t, col["t"][mask])
        assert np.array_equal(run.x, col["x"][mask] + 1j * col["y"][mask])
        assert np.array_equal(run.v, col["vx"][mask] + 1j * col["vy"][mask])
        assert np.array_equal(run.phi, col["phi"][mask])
        assert np.array_equal(run.chart, col["chart"][mask].astype(np.int64))
        if run.model == "unicycle":
            assert np.array_equal(run.theta, col["theta"][mask])
            assert np.array_equal(run.speed, col["v"][mask])
            assert np.array_equal(run.omega, col["omega"][mask])


def test_a_scene_one_chart_serves_is_refused(building):
    scene = conav.Scene.load(SCENES / "paper-fig2.toml")
    with pytest.raises(ValueError, match="one chart serves"):
        conav.Atlas.build(scene)
    _, atlas = building
    # (5, 5) lies in the wall between two rooms.
    with pytest.raises(conav.SimulationError, match=r"\(5, 5\)"):
        atlas.route(1.5 + 1.0j, 5.0 + 5.0j)


def test_controller_reproduces_the_simulated_commands(building, runs):
    """At every sample of a kinematic robot's simulated run, the controller's velocity is the
    one the Rust simulator recorded, bit for bit, from the same chart; at each hand-over sample
    (the last of a stage, inside its ball) the controller has switched to the next chart."""
    scene, atlas = building
    kinematic = [r for r in runs if r.model == "kinematic"]
    assert len(kinematic) >= 2
    for run in kinematic:
        ctrl = atlas.controller(run.index)
        assert ctrl.model == "kinematic" and ctrl.stage == 0
        assert ctrl.route["charts"] == run.route["charts"]
        route = run.route["charts"]
        switched = 0
        for x, v, chart in zip(run.x, run.v, run.chart):
            u, used = ctrl.command(complex(x))
            if used == chart:
                assert u == complex(v), (x, u, v)
            else:
                # The sample where the simulated stage stopped inside its ball.
                assert route.index(used) == route.index(int(chart)) + 1, (x, used, chart)
                switched += 1
        assert switched == len(run.switch_times) == len(route) - 1
        assert ctrl.stage == len(route) - 1 and ctrl.chart == route[-1]
        # Real pairs in, a real pair out.
        u, _ = ctrl.command(np.array([run.x[-1].real, run.x[-1].imag]))
        assert u.shape == (2,)


def test_unicycle_controller_reproduces_the_simulated_turn_rates(building, runs):
    """The unicycle's turn rate at every sample of its simulated run is the controller's, bit
    for bit (its forward speed to rounding: the record's is Re(v e^{iθ} e^{−iθ}))."""
    _, atlas = building
    (run,) = [r for r in runs if r.model == "unicycle"]
    assert run.theta.shape == run.omega.shape == run.t.shape
    ctrl = atlas.controller(run.index)
    route = run.route["charts"]
    switched = 0
    for x, theta, speed, omega, chart in zip(run.x, run.theta, run.speed, run.omega, run.chart):
        (v, w), used = ctrl.command((x.real, x.imag, theta))
        if used == chart:
            assert w == omega and abs(v - speed) <= 1e-15 * max(abs(v), 1e-300), (x, v, w)
        else:
            assert route.index(used) == route.index(int(chart)) + 1
            switched += 1
    assert switched == len(route) - 1
    assert all(r.theta is None for r in runs if r.model != "unicycle")


def test_controller_drives_every_robot_to_the_goal(building):
    """A fixed-step loop in Python: every robot of the scene arrives through the charts."""
    scene, atlas = building
    goal = 13.0 + 8.0j
    dt = 2e-3
    mass = 1.0  # the scene's dynamic robot has the default mass
    for index in range(4):
        ctrl = atlas.controller(index, dt=dt)
        route = ctrl.route["charts"]
        start = [1.5 + 1.0j, 2.5 + 7.5j, 7.5 + 6.0j, 14.0 + 1.0j][index]
        x, v, theta = start, 0j, 1.57
        charts = []
        for _ in range(60_000):
            if abs(x - goal) < 2e-2:
                break
            if ctrl.model == "unicycle":
                (s, omega), chart = ctrl.command((x.real, x.imag, theta))
                x += dt * s * complex(np.cos(theta), np.sin(theta))
                theta += dt * omega
            elif ctrl.model == "dynamic":
                f, chart = ctrl.command(x, v)
                v += dt * f / mass
                x += dt * v
            else:
                u, chart = ctrl.command(x)
                x += dt * u
            if not charts or charts[-1] != chart:
                charts.append(chart)
        assert abs(x - goal) < 2e-2, (index, ctrl.model, x)
        assert charts == route, (index, charts, route)


def test_controller_errors_are_clear(building):
    _, atlas = building
    ctrl = atlas.controller(1)
    with pytest.raises(conav.EvalError, match="not finite"):
        ctrl.command(complex(float("nan"), 1.0))
    with pytest.raises(conav.EvalError, match=r"\(5, 6\).*outside every chart"):
        ctrl.command(5.0 + 6.0j)
    with pytest.raises(conav.EvalError, match="plan again"):
        ctrl.command(13.0 + 8.0j)
    with pytest.raises((TypeError, ValueError)):
        ctrl.command((2.5, 7.5, 0.0))  # a pose for a kinematic robot
    assert ctrl.stage == 0
    again = ctrl.replan(13.0 + 8.0j)
    assert again.route["charts"] == atlas.route(13.0 + 8.0j, 13.0 + 8.0j)["charts"]
    with pytest.raises(IndexError, match="4 robots"):
        atlas.controller(7)
    with pytest.raises(conav.SimulationError, match=r"\(5, 5\)"):
        atlas.controller(0, start=5.0 + 5.0j)
    with pytest.raises(conav.ControlError, match="dt"):
        atlas.controller(0, dt=-1.0)
