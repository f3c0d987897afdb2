"""The examples run and report what they promise (safe paths, arrival); figures are not drawn
here (fig2.py needs matplotlib and is run only when it is installed)."""

import importlib.util
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run(name, *args):
    out = subprocess.run([sys.executable, str(EXAMPLES / name), *args], check=True,
                         capture_output=True, text=True, timeout=600)
    return out.stdout


def test_unicycle_control_loop():
    out = run("unicycle_control.py")
    lines = [l for l in out.splitlines() if "commands at 50 Hz" in l]
    assert len(lines) == 2, out
    for line in lines:
        assert "inside the free space throughout: True" in line, line
        assert "rose in 0 of" in line, line
    assert "final heading -0.00" in lines[1] or "final heading +0.00" in lines[1], lines[1]


def test_occupancy_control_loop():
    out = run("occupancy_control.py")
    assert "always inside the free space: True" in out, out
    distance = float(out.split("final distance ")[1].split(" m")[0])
    assert distance < 0.02, out


@pytest.mark.skipif(importlib.util.find_spec("matplotlib") is None, reason="needs matplotlib")
def test_fig2(tmp_path):
    out = run("fig2.py", str(tmp_path / "fig2.png"))
    assert "all verified: True" in out and (tmp_path / "fig2.png").stat().st_size > 10_000
