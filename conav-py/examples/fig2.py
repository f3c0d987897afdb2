"""The paper's Fig. 2 from Python: the workspace of scenes/paper-fig2.toml with its four
kinematic robots' trajectories and level sets of φ∘T (left), and the same on the sphere world
(right: the images T(x) of the trajectories and of the boundaries).

    python conav-py/examples/fig2.py [out.png]      # needs matplotlib (pip install matplotlib)
"""

import pathlib
import sys

import numpy as np

import conav

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # matplotlib is optional
    sys.exit("this example draws with matplotlib: pip install matplotlib")

REPO = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "fig2.png")

scene = conav.Scene.load(REPO / "scenes" / "paper-fig2.toml")
T = conav.Map.build(scene)
nav = T.navigation()
sim = conav.simulate(scene, T)
print(f"map: {T.report['sweeps']} sweeps, circularity {T.report['circularity']:.1e}; "
      f"{len(sim.runs)} robots, all verified: {sim.verified}")

# φ∘T on a grid of the workspace (NaN outside: errors="nan").
x0, y0, x1, y1 = scene.bounding_box
X, Y = np.meshgrid(np.linspace(x0, x1, 400), np.linspace(y0, y1, 340))
phi = nav.value(X + 1j * Y, errors="nan")

fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5.2))
left.contour(X, Y, phi, levels=np.linspace(0.02, 0.98, 25), cmap="viridis", linewidths=0.6)
boundaries = [np.append(b, b[:1]) for b in scene.boundaries(600)]
for b in boundaries[1:]:
    left.fill(b.real, b.imag, color="0.8", zorder=1)
for b in boundaries:
    left.plot(b.real, b.imag, "k", lw=1.2, zorder=2)
colors = ["tab:red", "tab:blue", "tab:green", "tab:orange"]
for run, c in zip(sim.runs, colors):
    left.plot(run.x.real, run.x.imag, color=c, lw=1.8, zorder=3,
              label=f"robot {run.index}: {run.summary['time']:.1f} s")
    left.plot(run.x[0].real, run.x[0].imag, "o", color=c, zorder=4)
left.plot(nav.goal.real, nav.goal.imag, "k*", ms=12, zorder=4)
left.set_title("workspace: trajectories and level sets of φ∘T")
left.set_aspect("equal")
left.legend(loc="lower right", fontsize=8)

# The sphere world: unit circle, the obstacle disks, the images of boundaries and paths.
t = np.linspace(0, 2 * np.pi, 400)
right.plot(np.cos(t), np.sin(t), "k", lw=1.2)
for cx, cy, r in T.circles:
    right.fill(cx + r * np.cos(t), cy + r * np.sin(t), color="0.8")
    right.plot(cx + r * np.cos(t), cy + r * np.sin(t), "k", lw=1.2)
for run, c in zip(sim.runs, colors):
    w, _ = T(run.x)
    right.plot(w.real, w.imag, color=c, lw=1.8)
    right.plot(w[0].real, w[0].imag, "o", color=c)
gw = nav.goal_image
right.plot(gw.real, gw.imag, "k*", ms=12)
W = np.linspace(-1, 1, 400)
WX, WY = np.meshgrid(W, W)
sph = nav.sphere.value(WX + 1j * WY)
sph[np.abs(WX + 1j * WY) > 1] = np.nan
right.contour(WX, WY, sph, levels=np.linspace(0.02, 0.98, 25), cmap="viridis", linewidths=0.6)
right.set_title("sphere world: T(trajectories) and level sets of φ")
right.set_aspect("equal")
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
