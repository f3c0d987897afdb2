"""The harmonic navigation function φ_H = exp(−2g) from Python: exact on the disk and the
concentric annulus, pulled back through the map bit for bit as the sphere-world function at
T(z), its harmonic measures and runs equal to `conav simulate`'s, and the Hessian of φ̃ (from
T″) for both navigation functions against finite differences."""

import json
import subprocess

import numpy as np
import pytest

import conav
from conftest import interior_points, scene_path


def harmonic_text():
    text = scene_path("paper-fig2").read_text()
    assert "[navigation]\ngoal = [0.0, 0.0]\nk = 6\n" in text
    return text.replace("k = 6\n", 'function = "harmonic"\n')


@pytest.fixture(scope="module")
def harmonic_scene():
    return conav.Scene.from_toml(harmonic_text(), name="paper-fig2-harmonic.toml")


def test_disk_is_the_mobius_map():
    # No obstacle: g = −log|(w − w₀)/(1 − w̄₀w)|, so φ_H = |(w − w₀)/(1 − w̄₀w)|².
    w0 = 0.3 + 0.1j
    sph = conav.SphereNavigation([], w0, function="harmonic")
    assert sph.function == "harmonic" and sph.k is None
    assert sph.harmonic_measures.shape == (0,)
    residual, terms = sph.green_residual
    assert residual < 1e-13 and terms >= 16
    rng = np.random.default_rng(21)
    w = np.sqrt(rng.uniform(0, 0.98, 200)) * np.exp(2j * np.pi * rng.uniform(0, 1, 200))
    m = (w - w0) / (1 - np.conj(w0) * w)
    assert np.abs(sph.value(w) - np.abs(m) ** 2).max() < 1e-14
    # ∇|m|² = 2 conj(conj(m) m′) as x + iy, m′ = (1 − |w₀|²)/(1 − w̄₀w)².
    dm = (1 - abs(w0) ** 2) / (1 - np.conj(w0) * w) ** 2
    grad = 2 * np.conj(np.conj(m) * dm)
    assert np.abs(sph.gradient(w) - grad).max() < 1e-13
    assert sph.goal_curvature == pytest.approx(2 / (1 - abs(w0) ** 2) ** 2, rel=1e-14)
    h = sph.hessian(w0)
    assert np.abs(h - sph.goal_curvature * np.eye(2)).max() < 1e-13


def test_concentric_annulus_harmonic_measure():
    # The harmonic measure of |w| = r seen from w₀ in r < |w| < 1 is log|w₀| / log r.
    for r, w0 in [(0.3, 0.6), (0.5, -0.2 + 0.6j), (0.1, 0.9j)]:
        sph = conav.SphereNavigation([[0.0, 0.0, r]], w0, function="harmonic")
        (a,) = sph.harmonic_measures
        assert abs(a - np.log(abs(w0)) / np.log(r)) < 1e-13, (r, w0, a)
        # φ_H = 1 on both circles, 0 at the goal.
        t = np.linspace(0, 2 * np.pi, 50)
        assert np.abs(sph.value(np.exp(1j * t)) - 1).max() < 1e-12
        assert np.abs(sph.value(r * np.exp(1j * t)) - 1).max() < 1e-12
        assert sph.value(w0) < 1e-28


def test_pulled_back_harmonic(fig2_scene, fig2):
    nav = fig2.navigation(function="harmonic")
    assert nav.function == "harmonic" and nav.k is None and "harmonic" in repr(nav)
    a = nav.harmonic_measures
    assert a.shape == (4,) and np.all((a > 0) & (a < 1)) and a.sum() < 1
    sph = nav.sphere
    assert sph.function == "harmonic" and np.array_equal(sph.harmonic_measures, a)
    assert sph.goal == nav.goal_image
    z = interior_points(fig2_scene, fig2, 300, seed=22)
    w, dw = fig2(z)
    assert np.array_equal(nav.value(z), sph.value(w))
    phi, grad = nav.eval(z)
    assert np.array_equal(phi, nav.value(z)) and np.array_equal(grad, nav.gradient(z))
    chain = np.conj(dw) * sph.gradient(w)
    assert np.abs(grad - chain).max() <= 1e-14 * np.abs(chain).max()
    assert np.all((phi > 0) & (phi < 1)) and nav.value(nav.goal) == 0.0
    # The Koditschek–Rimon function of the same map is another function with the same goal.
    kr = fig2.navigation()
    assert kr.function == "koditschek-rimon" and kr.harmonic_measures is None
    assert kr.sphere.harmonic_measures is None and kr.sphere.green_residual is None
    assert not np.array_equal(kr.value(z), phi)
    # The scene's function is the default; a Navigation built directly is the same.
    same = conav.Navigation(fig2, function="harmonic")
    assert np.array_equal(same.value(z), phi)


def test_scene_function_is_the_default(harmonic_scene):
    assert harmonic_scene.function == "harmonic"
    T = conav.Map.build(harmonic_scene)
    nav = T.navigation()
    assert nav.function == "harmonic"
    assert T.navigation(function="koditschek-rimon", k=4).k == 4


@pytest.mark.parametrize("function", ["koditschek-rimon", "harmonic"])
def test_workspace_hessian_by_finite_differences(fig2_scene, fig2, function):
    nav = fig2.navigation(function=function)
    z = interior_points(fig2_scene, fig2, 40, seed=23)
    h = nav.hessian(z)
    assert h.shape == (40, 2, 2) and np.array_equal(h[:, 0, 1], h[:, 1, 0])
    eps = 1e-6
    gx = (nav.gradient(z + eps) - nav.gradient(z - eps)) / (2 * eps)
    gy = (nav.gradient(z + 1j * eps) - nav.gradient(z - 1j * eps)) / (2 * eps)
    fd = np.stack([np.stack([gx.real, gx.imag], -1), np.stack([gy.real, gy.imag], -1)], -1)
    err = np.abs(fd - h).max() / np.abs(h).max()
    assert err < 1e-6, f"relative Hessian error {err:.2e}"
    hg = nav.hessian(nav.goal)
    assert np.abs(hg - nav.goal_curvature * np.eye(2)).max() < 1e-10 * nav.goal_curvature
    assert nav.hessian(z.reshape(4, 10)).shape == (4, 10, 2, 2)
    xy = np.stack([z.real, z.imag], -1)
    assert np.array_equal(nav.hessian(xy), h)


def test_harmonic_matches_cli(cli, tmp_path, harmonic_scene):
    (tmp_path / "h.toml").write_text(harmonic_text())
    T = conav.Map.build(harmonic_scene)
    T.save(tmp_path / "map.json")
    subprocess.run(
        [str(cli), "simulate", str(tmp_path / "h.toml"), "--out", str(tmp_path / "out"),
         "--map", str(tmp_path / "map.json")],
        check=True, capture_output=True, text=True,
    )
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    nav = T.navigation()
    assert summary["navigation"]["function"] == "harmonic"
    assert summary["navigation"]["harmonic_measures"] == list(nav.harmonic_measures)
    assert summary["navigation"]["green_residual"] == nav.sphere.green_residual[0]
    sim = conav.simulate(harmonic_scene, T)
    assert sim.k is None and sim.summary["navigation"] == summary["navigation"]
    rows = (tmp_path / "out" / "trajectories.csv").read_text().splitlines()[1:]
    table = np.array([[float(v) for v in r.split(",")[:7]] for r in rows])
    for run in sim.runs:
        mine = table[table[:, 0] == run.index]
        assert np.array_equal(mine[:, 1], run.t)
        assert np.array_equal(mine[:, 2] + 1j * mine[:, 3], run.x)
        assert np.array_equal(mine[:, 6], run.phi)
    assert sim.verified


def test_harmonic_errors(fig2):
    with pytest.raises(ValueError, match="no parameter"):
        fig2.navigation(k=4, function="harmonic")
    with pytest.raises(ValueError, match="no parameter"):
        conav.SphereNavigation([[0.0, 0.0, 0.3]], 0.5 + 0j, 4, function="harmonic")
    with pytest.raises(ValueError, match='"koditschek-rimon" or "harmonic", got "green"'):
        fig2.navigation(function="green")
    with pytest.raises(conav.NavigationError, match="goal"):
        fig2.navigation(goal=5 + 0j, function="harmonic")
    with pytest.raises(conav.NavigationError):
        conav.SphereNavigation([[0.0, 0.0, 0.3], [0.2, 0.0, 0.3]], 0.6j, function="harmonic")
    with pytest.raises(conav.NavigationError):
        conav.SphereNavigation([[0.0, 0.0, 0.3]], 0.1 + 0j, function="harmonic")
    nav = fig2.navigation(function="harmonic")
    with pytest.raises(conav.EvalError, match=r"z\[1\]: point \(NaN, 0\)"):
        nav.value(np.array([0.1, complex(np.nan, 0)]))
    with pytest.raises(conav.EvalError, match=r"z\[1\]"):
        nav.hessian(np.array([0.1, complex(np.nan, 0)]))
    h = nav.hessian(np.array([0.1, complex(np.nan, 0)]), errors="nan")
    assert np.isnan(h[1]).all() and np.isfinite(h[0]).all()
    sph = nav.sphere
    w = np.array([complex(np.nan, 0), complex(np.inf, 0), 0.1 + 0j])
    assert np.isnan(sph.value(w)[:2]).all() and np.isnan(sph.gradient(w)[:2]).all()
    assert np.isnan(sph.hessian(w)[:2]).all() and np.isfinite(sph.value(w)[2])
