"""Python vs Rust on the same machine, in the same process, on the same points:

* map.eval on 10⁶ points (paper-fig2: 512 interior points cycled, as the criterion bench
  `shipped_paper-fig2_batch_1e6/eval` does) against the library's batch evaluation
  `ConformalMap::eval_into` timed inside Rust (conav._conav._rust_eval_seconds);
* one control command from Python (a complex position) against the Rust call of the same law
  (conav._conav._rust_command_seconds).

    python conav-py/bench/bench_eval.py [--repeats 7]
"""

import argparse
import os
import pathlib
import statistics
import time

import numpy as np

import conav
from conav import _conav

REPO = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--scene", default="paper-fig2")
    args = ap.parse_args()
    scene = conav.Scene.load(REPO / "scenes" / f"{args.scene}.toml")
    T = conav.Map.build(scene)
    # The criterion bench's points: a lattice kept where the region says inside, 512 of them.
    x0, y0, x1, y1 = scene.bounding_box
    k = np.arange(4000)
    lattice = (x0 + (k * 0.618034 % 1.0) * (x1 - x0)) + 1j * (y0 + (k * 0.754878 % 1.0) * (y1 - y0))
    loc, _ = T.locate(lattice)
    zs = lattice[loc == conav.INSIDE][:512]
    many = np.resize(zs, 1_000_000)
    xy = np.stack([many.real, many.imag], -1)

    T(many)  # warm up (threads, caches)
    # Interleaved, so a busy machine slows both sides alike.
    py_c, py_xy, rust = [], [], []
    for _ in range(args.repeats):
        t = time.perf_counter()
        T(many)
        py_c.append(time.perf_counter() - t)
        rust += _conav._rust_eval_seconds(T, many, 1)
        t = time.perf_counter()
        T(xy)
        py_xy.append(time.perf_counter() - t)
        rust += _conav._rust_eval_seconds(T, many, 1)

    nav = T.navigation()
    kin = conav.Kinematic(nav)
    x = complex(zs[7])
    n = 200_000
    for _ in range(1000):
        kin.command(x)
    xa = np.array([x.real, x.imag])
    cmd, cmd_arr, cmd_rust = [], [], []
    for _ in range(args.repeats):
        t = time.perf_counter()
        for _ in range(n):
            kin.command(x)
        cmd.append((time.perf_counter() - t) / n)
        cmd_rust.append(_conav._rust_command_seconds(kin, x, n))
        t = time.perf_counter()
        for _ in range(n // 4):
            kin.command(xa)
        cmd_arr.append((time.perf_counter() - t) / (n // 4))

    med = statistics.median
    print(f"scene {args.scene}, {len(many)} points, {args.repeats} repeats (medians), "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("| what | Python | Rust | Python / Rust |")
    print("|---|---|---|---|")
    print(f"| map.eval, 10⁶ complex points | {med(py_c) * 1e3:.1f} ms | {med(rust) * 1e3:.1f} ms | {med(py_c) / med(rust):.3f} |")
    print(f"| map.eval, 10⁶ points as (N, 2) floats | {med(py_xy) * 1e3:.1f} ms | {med(rust) * 1e3:.1f} ms | {med(py_xy) / med(rust):.3f} |")
    print(f"| Kinematic.command(complex) | {med(cmd) * 1e6:.2f} µs | {med(cmd_rust) * 1e6:.2f} µs | overhead {(med(cmd) - med(cmd_rust)) * 1e6:.2f} µs |")
    print(f"| Kinematic.command(ndarray (2,)) | {med(cmd_arr) * 1e6:.2f} µs | {med(cmd_rust) * 1e6:.2f} µs | overhead {(med(cmd_arr) - med(cmd_rust)) * 1e6:.2f} µs |")


if __name__ == "__main__":
    main()
