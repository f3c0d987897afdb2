"""conav.Atlas on the shipped three-room building: the charts agree with `conav map --json`,
eval answers with the chart and agrees bit for bit with `conav eval`, save/load round-trips,
the robots arrive through the doors and keep the robot radius from every occupied cell."""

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


def test_robots_arrive_through_the_doors(building):
    _, atlas = building
    route = atlas.route(1.5 + 1.0j, 13.0 + 8.0j)
    assert len(route["charts"]) >= 3 and route["local_goals"][-1] == 13.0 + 8.0j
    for run in atlas.simulate():
        assert run["reached_goal"], run["stop"]
        assert run["closest_to_blocked"] >= 0.2
        assert len(run["switch_times"]) == len(run["route"]) - 1
        assert run["t"].shape == run["chart"].shape == run["x"].shape
        # The chart column follows the route.
        seen = [int(c) for k, c in enumerate(run["chart"]) if k == 0 or c != run["chart"][k - 1]]
        assert seen == run["route"]


def test_a_scene_one_chart_serves_is_refused(building):
    scene = conav.Scene.load(SCENES / "paper-fig2.toml")
    with pytest.raises(ValueError, match="one chart serves"):
        conav.Atlas.build(scene)
    _, atlas = building
    # (5, 5) lies in the wall between two rooms.
    with pytest.raises(conav.SimulationError, match=r"\(5, 5\)"):
        atlas.route(1.5 + 1.0j, 5.0 + 5.0j)
