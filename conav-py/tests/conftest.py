"""Shared fixtures: the repository's scenes, maps built once per session, and the `conav` CLI
(the Rust binary) for bit-for-bit comparisons."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import conav

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENES = REPO / "scenes"


def scene_path(name: str) -> pathlib.Path:
    return SCENES / f"{name}.toml"


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The conav binary: $CONAV_CLI, else target/release/conav (built by `cargo test --release
    --workspace` in CI), else built here with cargo."""
    env = os.environ.get("CONAV_CLI")
    if env:
        return pathlib.Path(env)
    path = REPO / "target" / "release" / "conav"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "conav-cli"], cwd=REPO, check=True
        )
    return path


@pytest.fixture(scope="session")
def fig2_scene() -> conav.Scene:
    return conav.Scene.load(scene_path("paper-fig2"))


@pytest.fixture(scope="session")
def fig2(fig2_scene) -> conav.Map:
    return conav.Map.build(fig2_scene)


def interior_points(scene: conav.Scene, T: conav.Map, n: int, seed: int = 0) -> np.ndarray:
    """n random points strictly inside the workspace (complex), from a fixed seed."""
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = scene.bounding_box
    out = []
    while sum(len(o) for o in out) < n:
        z = rng.uniform(x0, x1, 4 * n) + 1j * rng.uniform(y0, y1, 4 * n)
        loc, _ = T.locate(z)
        out.append(z[loc == conav.INSIDE])
    return np.concatenate(out)[:n]
