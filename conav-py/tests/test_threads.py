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
