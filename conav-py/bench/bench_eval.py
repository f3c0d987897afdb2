"""Python vs Rust on the same machine, in the same process, on the same points:

* map.eval on 10⁶ points (paper-fig2: 512 interior points cycled, as the criterion bench
  `shipped_paper-fig2_batch_1e6/eval` does) against the library's batch evaluation
  `ConformalMap::eval_into` timed inside Rust (conav._conav._rust_eval_seconds);
* the binding's own conversions of those points (read into Rust memory, two answers handed to
  numpy, no evaluation: conav._conav._convert_seconds), for where the difference goes;
* one control command from Python (a complex position) against the Rust call of the same law
  (conav._conav._rust_command_seconds), and one `Controller.command` per robot model
  (kinematic, dynamic, unicycle) against `conav::control::Controller::command` timed in Rust
  (conav._conav._rust_controller_seconds).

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
    py_c, py_xy, rust, conv_c, conv_xy = [], [], [], [], []
    for _ in range(args.repeats):
        t = time.perf_counter()
        T(many)
        py_c.append(time.perf_counter() - t)
        rust += _conav._rust_eval_seconds(T, many, 1)
        t = time.perf_counter()
        T(xy)
        py_xy.append(time.perf_counter() - t)
        rust += _conav._rust_eval_seconds(T, many, 1)
        conv_c += _conav._convert_seconds(many, 1)
        conv_xy += _conav._convert_seconds(xy, 1)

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

    # The real-time Controller, one state per call, for each robot model.
    ctrl_rows = []
    v0 = 0.05 - 0.02j
    pose = (x.real, x.imag, 0.3)
    for name, robot, kw, state, vel in [
        ("kinematic", conav.Kinematic(nav), {}, x, 0j),
        ("kinematic, max_speed", conav.Kinematic(nav), {"max_speed": 0.2}, x, 0j),
        ("dynamic", conav.Dynamic(nav), {}, x, v0),
        ("unicycle", conav.Unicycle(nav), {}, pose, 0.0),
        ("unicycle, max_acceleration", conav.Unicycle(nav, max_acceleration=1.0), {"dt": 1e-3}, pose, 0.1),
    ]:
        ctrl = conav.Controller(robot, **kw)
        velocity = None if name.startswith("kinematic") else vel
        for _ in range(1000):
            ctrl.command(state, velocity)
        m = n // 4
        py_t, rust_t = [], []
        for _ in range(args.repeats):
            t = time.perf_counter()
            for _ in range(m):
                ctrl.command(state, velocity)
            py_t.append((time.perf_counter() - t) / m)
            rust_t.append(_conav._rust_controller_seconds(ctrl, state, vel, m))
        ctrl_rows.append((name, py_t, rust_t))

    med = statistics.median
    print(f"scene {args.scene}, {len(many)} points, {args.repeats} repeats (medians), "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print("| what | Python | Rust | Python / Rust |")
    print("|---|---|---|---|")
    # Minima too: on a loaded machine they are the runs least disturbed by other processes.
    print(f"| map.eval, 10⁶ complex points | {med(py_c) * 1e3:.1f} ms (min {min(py_c) * 1e3:.1f}) | {med(rust) * 1e3:.1f} ms (min {min(rust) * 1e3:.1f}) | {med(py_c) / med(rust):.3f} (min/min {min(py_c) / min(rust):.3f}) |")
    print(f"| map.eval, 10⁶ points as (N, 2) floats | {med(py_xy) * 1e3:.1f} ms (min {min(py_xy) * 1e3:.1f}) | {med(rust) * 1e3:.1f} ms (min {min(rust) * 1e3:.1f}) | {med(py_xy) / med(rust):.3f} (min/min {min(py_xy) / min(rust):.3f}) |")
    print(f"| conversions alone, complex | {med(conv_c) * 1e3:.1f} ms | – | {med(conv_c) / med(rust):.3f} of the Rust batch |")
    print(f"| conversions alone, (N, 2) | {med(conv_xy) * 1e3:.1f} ms | – | {med(conv_xy) / med(rust):.3f} of the Rust batch |")
    print(f"| Kinematic.command(complex) | {med(cmd) * 1e6:.2f} µs | {med(cmd_rust) * 1e6:.2f} µs | overhead {(med(cmd) - med(cmd_rust)) * 1e6:.2f} µs |")
    print(f"| Kinematic.command(ndarray (2,)) | {med(cmd_arr) * 1e6:.2f} µs | {med(cmd_rust) * 1e6:.2f} µs | overhead {(med(cmd_arr) - med(cmd_rust)) * 1e6:.2f} µs |")
    for name, py_t, rust_t in ctrl_rows:
        print(f"| Controller.command, {name} | {med(py_t) * 1e6:.2f} µs | {med(rust_t) * 1e6:.2f} µs | overhead {(med(py_t) - med(rust_t)) * 1e6:.2f} µs |")


if __name__ == "__main__":
    main()
