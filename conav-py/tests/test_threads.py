"""A map built in one thread serves several at once (the evaluation releases the GIL), with
the same answers as a single thread."""

import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import conav
from conftest import interior_points


def test_map_shared_by_threads(fig2_scene):
    built = {}
    t = threading.Thread(target=lambda: built.setdefault("map", conav.Map.build(fig2_scene)))
    t.start()
    t.join()
    T = built["map"]
    z = interior_points(fig2_scene, T, 20000, seed=9)
    w0, dw0 = T(z)
    nav = T.navigation()
    u0 = conav.Kinematic(nav).command(z[:500])
    kin = conav.Kinematic(nav)

    def work(i):
        part = np.roll(z, 37 * i)
        w, dw = T(part)
        u = kin.command(np.roll(z[:500], i))
        return (
            np.array_equal(w, np.roll(w0, 37 * i))
            and np.array_equal(dw, np.roll(dw0, 37 * i))
            and np.array_equal(u, np.roll(u0, i))
        )

    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(work, range(8)))
    assert all(results), results


def test_evaluation_releases_the_gil(fig2_scene, fig2):
    # While one thread evaluates many points, another keeps running Python code.
    z = interior_points(fig2_scene, fig2, 1000, seed=4)
    big = np.tile(z, 400)
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    fig2(big)
    done.set()
    t.join()
    assert len(ticks) > 5, f"only {len(ticks)} ticks while evaluating {len(big)} points"


def test_navigation_and_controllers_shared_by_threads(fig2_scene):
    # A fresh map (T″ not built yet): the first Hessian, Unicycle and Controller calls race to
    # build T″'s evaluator from several threads at once; every answer equals the serial one.
    T = conav.Map.build(fig2_scene)
    z = interior_points(fig2_scene, T, 300, seed=31)
    poses = np.stack([z.real, z.imag, np.linspace(-3, 3, 300)], -1)
    harmonic = T.navigation(function="harmonic")
    kr = T.navigation()
    barrier = threading.Barrier(4)

    def work(i):
        barrier.wait()
        nav = harmonic if i % 2 else kr
        uni = conav.Unicycle(nav, final_heading=0.5 * i)
        ctrl = conav.Controller(uni)
        h = nav.hessian(np.roll(z, i))
        v, w = uni.command(poses)
        one = [ctrl.command(tuple(p)) for p in poses[:20]]
        return i, h, v, w, one

    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(work, range(8)))
    for i, h, v, w, one in results:
        nav = harmonic if i % 2 else kr
        uni = conav.Unicycle(nav, final_heading=0.5 * i)
        v0, w0 = uni.command(poses)
        assert np.array_equal(h, np.roll(nav.hessian(z), i, axis=0))
        assert np.array_equal(v, v0) and np.array_equal(w, w0)
        assert one == [(v0[j], w0[j]) for j in range(20)]
