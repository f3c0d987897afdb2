"""A differential-drive robot's control loop at a fixed rate, as an rclpy node would run it: the
real-time `conav.Controller` turns the measured pose (x, y, θ) and forward speed into the
command (v, ω) with the limits applied, 50 times a second; the base holds each command for one
period (here integrated exactly: an arc of a circle per period). Two robots in the workspace
of scenes/unicycle.toml: one forward-only, one with an acceleration limit and a final heading.

    python conav-py/examples/unicycle_control.py [out.png] [--realtime]

`--realtime` sleeps to the 50 Hz clock as a robot would (otherwise the loop runs as fast as it
can, in simulated time); the figure needs matplotlib.
"""

import math
import pathlib
import sys
import time

import numpy as np

import conav

REPO = pathlib.Path(__file__).resolve().parents[2]
RATE = 50.0  # Hz
DT = 1.0 / RATE
realtime = "--realtime" in sys.argv
args = [a for a in sys.argv[1:] if a != "--realtime"]

scene = conav.Scene.load(REPO / "scenes" / "unicycle.toml")
T = conav.Map.build(scene)
nav = T.navigation()
print(f"map: {T.report['sweeps']} sweeps, circularity {T.report['circularity']:.1e}; goal {nav.goal}")

robots = [
    ("forward-only", conav.Unicycle(nav, max_speed=0.5, max_turn_rate=2.0), (1.0, 0.6, 3.5)),
    ("accel-limited, final heading east",
     conav.Unicycle(nav, max_speed=0.4, max_turn_rate=1.5, max_acceleration=1.0, final_heading=0.0),
     (-1.0, 0.6, 0.8)),
]


def hold(pose, v, omega, dt):
    """The pose after driving (v, ω) for dt: an arc (a straight segment when ω = 0)."""
    x, y, th = pose
    if abs(omega) < 1e-12:
        return (x + v * dt * math.cos(th), y + v * dt * math.sin(th), th)
    r = v / omega
    th1 = th + omega * dt
    return (x + r * (math.sin(th1) - math.sin(th)), y - r * (math.cos(th1) - math.cos(th)), th1)


paths = []
for name, robot, pose in robots:
    ctrl = conav.Controller(robot, dt=DT)
    speed = 0.0  # the measured forward speed (the acceleration-limited robot needs it)
    samples, latencies = [pose], []
    next_tick = time.perf_counter()
    for step in range(int(120 * RATE)):
        tick = time.perf_counter()
        v, omega = ctrl.command(pose, speed)  # one call: state → command, limits applied
        latencies.append(time.perf_counter() - tick)
        pose, speed = hold(pose, v, omega, DT), v
        samples.append(pose)
        if robot.arrived(pose, tolerance=0.01):
            break
        if realtime:
            next_tick += DT
            time.sleep(max(0.0, next_tick - time.perf_counter()))
    p = np.array(samples)
    z = p[:, 0] + 1j * p[:, 1]
    loc, _ = T.locate(z)
    phi = nav.value(z)
    heading = f", final heading {math.remainder(p[-1, 2], 2 * math.pi):+.3f} rad" if robot.final_heading is not None else ""
    print(f"{name}: {len(p) - 1} commands at {RATE:.0f} Hz ({(len(p) - 1) / RATE:.1f} s), final distance "
          f"{abs(z[-1] - nav.goal):.4f}{heading}; median command {1e6 * np.median(latencies):.1f} µs; "
          f"inside the free space throughout: {bool(np.all(loc == conav.INSIDE))}; "
          f"φ∘T from {phi[0]:.3f} to {phi[-1]:.2e}, rose in {int(np.sum(np.diff(phi) > 1e-12))} of {len(p) - 1} periods")
    paths.append((name, p))

if args:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("the figure needs matplotlib: pip install matplotlib")
    fig, ax = plt.subplots(figsize=(8, 6.8))
    x0, y0, x1, y1 = scene.bounding_box
    X, Y = np.meshgrid(np.linspace(x0, x1, 320), np.linspace(y0, y1, 280))
    phi = nav.value(X + 1j * Y, errors="nan")
    ax.contour(X, Y, phi, levels=np.linspace(0.05, 0.95, 19), cmap="viridis", linewidths=0.5)
    for i, b in enumerate(scene.boundaries(600)):  # outer boundary first, then obstacles
        b = np.append(b, b[:1])
        if i > 0:
            ax.fill(b.real, b.imag, color="0.85", zorder=0)
        ax.plot(b.real, b.imag, "k", lw=1)
    for (name, p), color in zip(paths, ["tab:red", "tab:blue"]):
        ax.plot(p[:, 0], p[:, 1], color=color, lw=1.6, label=f"{name} ({len(p) - 1} commands)")
        k = np.arange(0, len(p), max(1, len(p) // 25))
        ax.quiver(p[k, 0], p[k, 1], np.cos(p[k, 2]), np.sin(p[k, 2]), color=color,
                  scale=28, width=0.004, headwidth=4)
        ax.plot(p[0, 0], p[0, 1], "o", color=color)
    ax.plot(nav.goal.real, nav.goal.imag, "k*", ms=12)
    ax.set_title(f"Unicycles driven by conav.Controller at {RATE:.0f} Hz (arrows: heading)")
    ax.legend(loc="lower left", fontsize=8)
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(args[0], dpi=100)
    print(f"wrote {args[0]}")
