"""Values agree bit for bit with the Rust library, through the `conav` CLI on the same points:
its own build of the map (the build is deterministic) and the map saved from Python."""

import json
import subprocess

import numpy as np
import pytest

import conav
from conftest import interior_points, scene_path


def write_points(path, z):
    # repr(float) is the shortest string that reads back to the same double, as Rust's parser does.
    path.write_text("x,y\n" + "".join(f"{float(p.real)!r},{float(p.imag)!r}\n" for p in z))


def cli_eval(cli, scene, points_file, *extra):
    out = subprocess.run(
        [str(cli), "eval", str(scene), "--points", str(points_file), *extra],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    rows = np.array(
        [[float(v) for v in line.split(",")] for line in out.splitlines()[1:]]
    )
    return rows[:, 2] + 1j * rows[:, 3], rows[:, 4] + 1j * rows[:, 5]


@pytest.mark.parametrize("name", ["paper-fig2", "twelve-ellipses", "office/office"])
def test_eval_matches_cli_bit_for_bit(cli, tmp_path, name):
    scene = conav.Scene.load(scene_path(name))
    T = conav.Map.build(scene)
    z = interior_points(scene, T, 300, seed=1)
    write_points(tmp_path / "z.csv", z)
    w, dw = T.eval(z)
    # The CLI builds its own map: the build and the evaluation are both reproduced exactly.
    w_cli, dw_cli = cli_eval(cli, scene_path(name), tmp_path / "z.csv")
    assert np.array_equal(w, w_cli), f"max |Δw| {np.abs(w - w_cli).max():.3e}"
    assert np.array_equal(dw, dw_cli), f"max |Δdw| {np.abs(dw - dw_cli).max():.3e}"
    # The map saved from Python, evaluated by the CLI.
    T.save(tmp_path / "map.json")
    w_saved, dw_saved = cli_eval(
        cli, scene_path(name), tmp_path / "z.csv", "--map", str(tmp_path / "map.json")
    )
    assert np.array_equal(w, w_saved) and np.array_equal(dw, dw_saved)
    # And the inverse at the images.
    write_points(tmp_path / "w.csv", w)
    zi, dzi = T.inverse(w)
    zi_cli, dzi_cli = cli_eval(
        cli, scene_path(name), tmp_path / "w.csv", "--inverse", "--map", str(tmp_path / "map.json")
    )
    assert np.array_equal(zi, zi_cli) and np.array_equal(dzi, dzi_cli)
    # T⁻¹ is accurate to about 1e-14/|T′(z)| (the map crushes cavities: |T′| ≪ 1 there).
    scaled = (np.abs(zi - z) * np.abs(dw)).max()
    assert scaled < 1e-12, f"round trip |Δz|·|T′| {scaled:.3e}"


def test_report_has_the_cli_fields(cli, fig2, fig2_scene):
    out = subprocess.run(
        [str(cli), "map", str(scene_path("paper-fig2")), "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    cli_report = json.loads(out)
    timing = {"eval_ns", "checked_eval_ns", "query_ns", "inverse_ns"}
    report = fig2.report
    assert set(report) == set(cli_report) - timing, (
        f"only in the CLI: {set(cli_report) - timing - set(report)}, "
        f"only in Python: {set(report) - set(cli_report)}"
    )
    assert set(fig2.timing()) == timing
    for key in ["converged", "termination", "sweeps", "history", "nodes", "center",
                "circularity", "circles", "compact", "c_spread"]:
        assert report[key] == cli_report[key], key
    assert report["converged"] is True and len(report["circles"]) == 4


def test_loaded_map_is_identical(fig2, fig2_scene, tmp_path):
    fig2.save(tmp_path / "m.json")
    loaded = conav.Map.load(tmp_path / "m.json", fig2_scene)
    z = interior_points(fig2_scene, fig2, 200, seed=2)
    for a, b in zip(fig2.eval(z), loaded.eval(z)):
        assert np.array_equal(a, b)
    assert np.array_equal(fig2.circles, loaded.circles)
