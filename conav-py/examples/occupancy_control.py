"""A grid map straight from memory and a fixed-rate control loop, as an rclpy node would run
it: a nav_msgs/OccupancyGrid-shaped array (row 0 at the origin, −1 unknown, 0…100 occupancy)
→ Scene.from_occupancy → Map.build → Kinematic(speed=0.4).command at 20 Hz, integrating
ẋ = u with the command held over each period (what a real base does).

    python conav-py/examples/occupancy_control.py [out.png]   # the figure needs matplotlib
"""

import sys
import time

import numpy as np

import conav

# A 7 m × 5 m floor at 5 cm: walls, a wall with a door, a table, and a patch the sensor has
# not seen (unknown). Row 0 is the bottom row, as in the message.
RES, ORIGIN = 0.05, (-0.5, -0.5, 0.0)
h, w = 100, 140
grid = np.zeros((h, w), np.int8)
grid[:2, :] = grid[-2:, :] = 100
grid[:, :2] = grid[:, -2:] = 100
grid[:, 68:72] = 100  # a dividing wall ...
grid[40:60, 68:72] = 0  # ... with a 1 m door
grid[15:30, 20:45] = 100  # a table
grid[70:85, 100:115] = -1  # unseen

goal, start = (0.8, 3.6), (5.8, 0.6)
t0 = time.perf_counter()
scene = conav.Scene.from_occupancy(
    grid, RES, ORIGIN, robot_radius=0.2, goal=goal,
    robots=[{"model": "kinematic", "start": start, "speed": 0.4}],
)
T = conav.Map.build(scene)
print(f"map from a {w}×{h} grid in {time.perf_counter() - t0:.2f} s: "
      f"{scene.obstacle_count} obstacles, circularity {T.report['circularity']:.1e}, "
      f"clearance kept {T.report['occupancy']['clearance_kept']:.3f} m ≥ 0.2 m")

nav = T.navigation()
robot = conav.Kinematic(nav, speed=0.4)
RATE = 20.0  # Hz
x = complex(*start)
path, latencies = [x], []
for step in range(int(60 * RATE)):
    tick = time.perf_counter()
    u = robot.command(x)  # one control command: T, T′, ∇φ, u
    latencies.append(time.perf_counter() - tick)
    x += u / RATE
    path.append(x)
    if abs(x - nav.goal) < 0.02:
        break
path = np.array(path)
loc, _ = T.locate(path)
print(f"{len(path) - 1} commands at {RATE:.0f} Hz ({(len(path) - 1) / RATE:.1f} s): final distance "
      f"{abs(path[-1] - nav.goal):.3f} m, median command {1e6 * np.median(latencies):.1f} µs, "
      f"always inside the free space: {bool(np.all(loc == conav.INSIDE))}")

if len(sys.argv) > 1:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6))
    extent = (ORIGIN[0], ORIGIN[0] + w * RES, ORIGIN[1], ORIGIN[1] + h * RES)
    shade = np.where(grid == 100, 0.0, np.where(grid == -1, 0.6, 1.0))
    ax.imshow(shade, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1)
    for b in scene.boundaries(800):
        b = np.append(b, b[:1])
        ax.plot(b.real, b.imag, "tab:blue", lw=1, label=None)
    ax.plot(path.real, path.imag, "tab:red", lw=2, label="robot (20 Hz commands)")
    ax.plot(*start, "o", color="tab:red")
    ax.plot(*goal, "k*", ms=12)
    ax.set_title("OccupancyGrid → conav: free space at robot radius 0.2 m and the path")
    ax.legend(loc="upper right")
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=100)
    print(f"wrote {sys.argv[1]}")
