"""Exact answers: the eccentric annulus {|z| < 1, |z − c| > r}, whose conformal map onto a
circle domain is a composition of two Möbius maps (MATH-NOTES), and the identities of the
navigation function and the control laws."""

import numpy as np
import pytest

import conav

C, R, ZC = 0.3, 0.4, -0.5
ANNULUS = f"""
[workspace]
boundary = {{ shape = "circle", center = [0, 0], radius = 1.0 }}
center = [{ZC}, 0.0]
[[obstacles]]
shape = "circle"
center = [{C}, 0.0]
radius = {R}
[navigation]
goal = [-0.5, 0.3]
[[robots]]
model = "kinematic"
start = [0.85, 0.01]
"""


def exact_map():
    s = 1 + C * C - R * R
    lam = (s - np.sqrt(s * s - 4 * C * C)) / (2 * C)
    m = lambda z: (z - lam) / (1 - lam * z)
    dm = lambda z: (1 - lam * lam) / (1 - lam * z) ** 2
    a = m(ZC).real
    b = lambda w: (w - a) / (1 - a * w)
    db = lambda w: (1 - a * a) / (1 - a * w) ** 2
    rho = abs(m(C + R))
    p, q = b(rho).real, b(-rho).real
    return (lambda z: b(m(z))), (lambda z: db(m(z)) * dm(z)), ((p + q) / 2, abs(p - q) / 2)


@pytest.fixture(scope="module")
def annulus():
    scene = conav.Scene.from_toml(ANNULUS)
    return scene, conav.Map.build(scene)


def test_annulus_map_is_the_exact_mobius_map(annulus):
    scene, T = annulus
    t, dt, (cx, r) = exact_map()
    rng = np.random.default_rng(3)
    rad = np.sqrt(rng.uniform(0, 1, 4000))
    z = rad * np.exp(2j * np.pi * rng.uniform(0, 1, 4000))
    z = z[(np.abs(z) < 0.999) & (np.abs(z - C) > R + 1e-3)]
    w, dw = T(z)
    err = np.abs(w - t(z)).max()
    derr = np.abs(dw - dt(z)).max()
    assert err < 1e-12, f"T error {err:.2e} over {len(z)} points"
    assert derr < 1e-10, f"T′ error {derr:.2e}"
    (circle,) = T.circles
    assert abs(circle[0] - cx) < 1e-12 and abs(circle[1]) < 1e-12 and abs(circle[2] - r) < 1e-12, circle
    w0, dw0 = T(ZC)
    assert abs(w0) < 1e-14 and dw0.real > 0 and abs(dw0.imag) < 1e-14, (w0, dw0)


def test_inverse_round_trip(annulus):
    _, T = annulus
    t, _, _ = exact_map()
    z = np.array([0.9j, -0.7 + 0.1j, 0.1 - 0.8j, 0.75 + 0.5j])
    zi, dzi = T.inverse(t(z))
    assert np.abs(zi - z).max() < 1e-12, np.abs(zi - z).max()
    _, dw = T(z)
    assert np.abs(dzi * dw - 1).max() < 1e-12


def test_navigation_identities(annulus):
    scene, T = annulus
    nav = T.navigation()
    assert nav.goal == scene.goal and nav.k == 6
    assert nav.value(scene.goal) == 0.0
    assert abs(nav.gradient(scene.goal)) < 1e-15
    # φ∘T through the map equals φ at T(z) on the sphere world; ∇ by the chain rule.
    z = np.array([0.2 + 0.5j, -0.8 + 0.1j, 0.0 - 0.7j])
    w, dw = T(z)
    assert np.array_equal(nav.value(z), nav.sphere.value(w))
    chain = np.conj(dw) * nav.sphere.gradient(w)
    assert np.abs(nav.gradient(z) - chain).max() < 1e-14 * np.abs(chain).max()
    phi, grad = nav.eval(z)
    assert np.array_equal(phi, nav.value(z)) and np.array_equal(grad, nav.gradient(z))
    assert np.all((phi > 0) & (phi < 1))


def test_sphere_hessian_by_finite_differences(annulus):
    _, T = annulus
    sph = T.navigation().sphere
    w = np.array([0.3 + 0.2j, -0.5 - 0.1j, 0.1 + 0.6j])
    h = sph.hessian(w)
    assert h.shape == (3, 2, 2) and np.array_equal(h[:, 0, 1], h[:, 1, 0])
    eps = 1e-6
    gx = (sph.gradient(w + eps) - sph.gradient(w - eps)) / (2 * eps)
    gy = (sph.gradient(w + 1j * eps) - sph.gradient(w - 1j * eps)) / (2 * eps)
    fd = np.stack([np.stack([gx.real, gx.imag], -1), np.stack([gy.real, gy.imag], -1)], -1)
    err = np.abs(fd - h).max() / np.abs(h).max()
    assert err < 1e-7, f"relative Hessian error {err:.2e}"
    # At the goal: 2/β^{1/k} times the identity.
    hg = sph.hessian(sph.goal)
    assert abs(hg[0, 1]) < 1e-14 and abs(hg[0, 0] - hg[1, 1]) < 1e-14 * abs(hg[0, 0])


def test_control_laws(annulus):
    _, T = annulus
    nav = T.navigation()
    z = np.array([0.2 + 0.5j, -0.8 + 0.1j, 0.85 + 0.01j])
    grad = nav.gradient(z)
    assert np.array_equal(conav.Kinematic(nav).command(z), -grad)
    assert np.array_equal(conav.Kinematic(nav, gain=2.5).command(z), -2.5 * grad)
    v = np.array([0.1, -0.2j, 0.3 + 0.3j])
    u = conav.Dynamic(nav, gain=2.0, mass=3.0, damping=0.5).command(z, v)
    assert np.abs(u - (-2.0 * grad - 0.5 * v)).max() < 1e-15
    # Speed-normalised: the same direction; |u| ≈ speed away from the goal.
    ks = conav.Kinematic(nav, speed=0.5)
    us = ks.command(z)
    assert np.abs(np.angle(us / -grad)).max() < 1e-12
    assert np.abs(np.abs(us) - 0.5).max() < 1e-3, np.abs(us)
    # Single points give Python complex numbers equal to the array answers.
    assert conav.Kinematic(nav).command(complex(z[0])) == -grad[0]
