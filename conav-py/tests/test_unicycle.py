"""The unicycle robot and the real-time Controller: commands agree bit for bit with the Rust
library (the simulator's recorded θ, v, ω, and `conav simulate`'s trajectories.csv), obey the
law's formulas and limits, and every bad argument raises a clear error."""

import csv
import subprocess

import numpy as np
import pytest

import conav
from conftest import interior_points, scene_path


@pytest.fixture(scope="module")
def uni_scene():
    return conav.Scene.load(scene_path("unicycle"))


@pytest.fixture(scope="module")
def uni_map(uni_scene):
    return conav.Map.build(uni_scene)


@pytest.fixture(scope="module")
def uni_sim(uni_scene, uni_map):
    return conav.simulate(uni_scene, uni_map)


def robot_unicycle(nav, spec):
    """The Python Unicycle of a scene robot (the defaults are the scene's)."""
    return conav.Unicycle(
        nav, spec["max_speed"], spec["max_turn_rate"],
        max_acceleration=spec["max_acceleration"], reverse=spec["reverse"],
        final_heading=spec["final_heading"],
    )


def test_scene_robots_and_run_arrays(uni_scene, uni_sim):
    robots = uni_scene.robots
    assert [r["model"] for r in robots] == ["unicycle"] * 4
    assert robots[1]["max_acceleration"] == 1.0 and robots[1]["final_heading"] == 0.0
    assert robots[2]["reverse"] is True and robots[0]["heading"] == 3.5
    assert uni_sim.verified and len(uni_sim.runs) == 4
    for spec, run in zip(robots, uni_sim.runs):
        n = len(run.t)
        assert run.model == "unicycle"
        assert run.theta.shape == run.speed.shape == run.omega.shape == (n,)
        assert run.theta[0] == spec["heading"] and run.x[0] == spec["start"]
        assert np.all(np.abs(run.speed) <= spec["max_speed"] * (1 + 1e-15))
        assert np.all(np.abs(run.omega) <= spec["max_turn_rate"] * (1 + 1e-15))
        if not spec["reverse"]:
            assert np.all(run.speed >= 0)
        # ẋ = v e^{iθ}: the velocity array is the forward speed along the heading.
        assert np.abs(run.v - run.speed * np.exp(1j * run.theta)).max() < 1e-15
        u = run.summary["unicycle"]
        assert u["max_speed"] == spec["max_speed"] and u["max_v"] == np.abs(run.speed).max()
        assert u["final_theta"] == run.theta[-1]
        if spec["final_heading"] is not None:
            assert u["heading_error"] < 1e-3
    assert uni_sim.summary["navigation"] == {"function": "koditschek-rimon", "k": 6}


def test_point_robot_runs_have_no_pose_arrays(fig2_scene, fig2):
    run = conav.simulate(fig2_scene, fig2).runs[0]
    assert run.theta is None and run.speed is None and run.omega is None
    assert run.summary["unicycle"] is None


def test_commands_match_the_simulator_bit_for_bit(uni_scene, uni_map, uni_sim):
    # The simulator records ω of the law at every accepted pose and v as Re(v e^{iθ} e^{−iθ});
    # the law called from Python at those poses gives the same numbers. Robots with an
    # acceleration limit carry v as a state, so only ω (and the law's v) is compared there.
    nav = uni_map.navigation()
    for spec, run in zip(uni_scene.robots, uni_sim.runs):
        uni = robot_unicycle(nav, spec)
        poses = np.stack([run.x.real, run.x.imag, run.theta], -1)
        v, omega = uni.command(poses)
        if spec["max_acceleration"] is None:
            assert np.array_equal(omega, run.omega), np.abs(omega - run.omega).max()
            assert np.abs(v - run.speed).max() <= 4e-16
        # One pose at a time through the Controller: the same numbers as the batch.
        ctrl = conav.Controller(uni, dt=1e-3)
        for j in [0, len(run.t) // 3, len(run.t) // 2, len(run.t) - 1]:
            pose = (run.x[j].real, run.x[j].imag, run.theta[j])
            if spec["max_acceleration"] is None:
                assert ctrl.command(pose) == (v[j], omega[j])
                assert uni.command(pose) == (v[j], omega[j])
            else:
                # v is a state: the heading feed-forward uses the measured speed, as the
                # simulator's does (which records ω at its own stage's speed: ≤ 1e-12 apart).
                vj, wj = ctrl.command(pose, run.speed[j])
                assert abs(wj - run.omega[j]) <= 1e-12 * max(1.0, abs(run.omega[j]))
                a_dt = spec["max_acceleration"] * 1e-3
                assert vj == min(max(v[j], run.speed[j] - a_dt), run.speed[j] + a_dt)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def test_simulate_matches_cli_trajectories(cli, tmp_path, uni_scene, uni_map, uni_sim):
    uni_map.save(tmp_path / "map.json")
    subprocess.run(
        [str(cli), "simulate", str(scene_path("unicycle")), "--out", str(tmp_path / "out"),
         "--map", str(tmp_path / "map.json")],
        check=True, capture_output=True, text=True,
    )
    rows = read_csv(tmp_path / "out" / "trajectories.csv")
    for run in uni_sim.runs:
        mine = [r for r in rows if int(r["run"]) == run.index]
        assert len(mine) == len(run.t)
        for key, arr in [("t", run.t), ("theta", run.theta), ("v", run.speed),
                         ("omega", run.omega), ("phi", run.phi)]:
            cli_values = np.array([float(r[key]) for r in mine])
            assert np.array_equal(cli_values, arr), (run.index, key)
        assert np.array_equal(np.array([float(r["x"]) for r in mine]), run.x.real)


def law_by_formula(nav, uni, pose):
    """(v, ω) of the descent law written out from ∇φ̃ and its Hessian (NAVIGATION-NOTES §3)."""
    x, y, theta = pose
    z = complex(x, y)
    g = complex(nav.gradient(z))
    h = nav.hessian(z)
    theta_d = np.angle(-g)
    e = (theta - theta_d + np.pi) % (2 * np.pi) - np.pi
    d = abs(z - uni.goal)
    sigma = d / np.hypot(d, uni.slowdown_radius)
    v = uni.max_speed * sigma * max(np.cos(e), 0.0)
    direction = np.array([np.cos(theta), np.sin(theta)])
    hd = h @ direction
    turning = (complex(hd[0], hd[1]) / g).imag
    omega = -uni.heading_gain * e + v * turning
    s = min(1.0, uni.max_speed / abs(v) if v else np.inf,
            uni.max_turn_rate / abs(omega) if omega else np.inf)
    return v * s, omega * s


def test_law_formula_and_limits(uni_scene, uni_map):
    nav = uni_map.navigation()
    uni = conav.Unicycle(nav, 0.4, 1.2, heading_gain=3.0, slowdown_radius=0.3)
    assert (uni.max_speed, uni.max_turn_rate, uni.heading_gain, uni.slowdown_radius) == (0.4, 1.2, 3.0, 0.3)
    assert uni.final_heading is None and uni.handover_radius is None and uni.reverse is False
    z = interior_points(uni_scene, uni_map, 40, seed=11)
    headings = np.linspace(-3, 3, 40)
    for p, th in zip(z, headings):
        pose = (p.real, p.imag, th)
        v, omega = uni.command(pose)
        v0, w0 = law_by_formula(nav, uni, pose)
        assert abs(v - v0) <= 1e-12 and abs(omega - w0) <= 1e-11 * max(1.0, abs(w0)), (pose, v, v0, omega, w0)
        assert 0 <= v <= 0.4 and abs(omega) <= 1.2
    # φ̃ never rises: ∇φ̃ · ẋ = v ∇φ̃ · e^{iθ} ≤ 0 at every pose.
    v, omega = uni.command(np.stack([z.real, z.imag, headings], -1))
    g = nav.gradient(z)
    assert np.all(v * (g.real * np.cos(headings) + g.imag * np.sin(headings)) <= 0)
    info = uni.evaluate((z[0].real, z[0].imag, headings[0]))
    assert info["phase"] == "descent" and info["v"] == v[0] and info["omega"] == omega[0]
    assert info["phi"] == info["lyapunov"]
    assert abs(info["phi"] - nav.eval(z[0])[0]) < 1e-14


def test_final_pose_phase_and_arrival(uni_map):
    nav = uni_map.navigation()
    uni = conav.Unicycle(nav, 0.5, 2.0, final_heading=4.0)
    assert uni.final_heading == pytest.approx(4.0 - 2 * np.pi, abs=1e-15)
    r = uni.handover_radius
    assert 0 < r <= 4 * 0.02 * 2 * 1.6 + 1e-12
    info = uni.evaluate((0.5 * r, 0.0, 0.0))
    assert info["phase"] == "final_pose" and info["lyapunov"] < info["phi"]
    assert uni.arrived((0.0, 0.0, uni.final_heading)) and not uni.arrived((0.0, 0.0, 0.0))
    assert uni.arrived((1e-7, 0.0, uni.final_heading), tolerance=1e-6)
    assert not uni.arrived((1e-5, 0.0, uni.final_heading))


def test_acceleration_limit_and_dt(uni_map):
    nav = uni_map.navigation()
    uni = conav.Unicycle(nav, 0.5, 2.0, max_acceleration=2.0)
    pose = (1.0, 0.6, 3.5)
    v_law, w_law = uni.command(pose)
    ctrl = conav.Controller(uni, dt=0.01)
    assert ctrl.dt == 0.01 and ctrl.model == "unicycle" and ctrl.robot is uni
    for speed in [0.0, 0.2, v_law, 0.49]:
        v, w = ctrl.command(pose, speed)
        assert (v, w) == uni.command(pose, speed, dt=0.01)
        assert v == min(max(v_law, speed - 2.0 * 0.01), speed + 2.0 * 0.01)
    # The heading feed-forward uses the measured speed: at the law's own speed, the law's ω.
    assert ctrl.command(pose, v_law)[1] == w_law
    assert ctrl.command(pose, 0.0)[1] != w_law
    # dt per call overrides the period; Unicycle.command applies the limit only with dt.
    assert ctrl.command(pose, 0.0, dt=0.1)[0] == min(v_law, 0.2)
    assert uni.command(pose, 0.0, dt=0.01) == ctrl.command(pose, 0.0)
    assert uni.command(pose, 0.0) == (v_law, w_law)
    v, _ = uni.command(np.array([pose, pose]), np.array([0.0, 0.3]), dt=0.01)
    assert list(v) == [0.02, min(max(v_law, 0.3 - 2.0 * 0.01), 0.3 + 2.0 * 0.01)]


def test_point_robot_controllers(fig2_scene, fig2):
    nav = fig2.navigation()
    z = interior_points(fig2_scene, fig2, 30, seed=12)
    kin, dyn = conav.Kinematic(nav), conav.Dynamic(nav, gain=2.0, mass=3.0, damping=0.5)
    ck, cd = conav.Controller(kin), conav.Controller(dyn)
    limited = conav.Controller(kin, max_speed=0.05)
    assert limited.max_speed == 0.05 and ck.max_speed is None and ck.model == "kinematic"
    u = kin.command(z)
    vel = 0.1 * np.exp(1j * np.arange(30))
    f = dyn.command(z, vel)
    for j in range(30):
        assert ck.command(complex(z[j])) == u[j]
        assert cd.command(complex(z[j]), complex(vel[j])) == f[j]
        ul = limited.command(complex(z[j]))
        if abs(u[j]) > 0.05:
            assert abs(abs(ul) - 0.05) < 1e-16 and abs(np.angle(ul / u[j])) < 1e-15
        else:
            assert ul == u[j]
    # Real (x, y) states give (2,) arrays.
    out = ck.command(np.array([z[0].real, z[0].imag]))
    assert out.shape == (2,) and out[0] == u[0].real and out[1] == u[0].imag
    assert np.array_equal(cd.command((z[1].real, z[1].imag), (vel[1].real, vel[1].imag)),
                          [f[1].real, f[1].imag])


def test_controller_errors(fig2):
    nav = fig2.navigation()
    uni = conav.Unicycle(nav)
    ctrl = conav.Controller(uni)
    with pytest.raises(conav.ControlError, match="max_speed` = 0 is invalid"):
        conav.Unicycle(nav, 0.0)
    with pytest.raises(conav.ControlError, match="max_turn_rate` = -1"):
        conav.Unicycle(nav, 0.5, -1.0)
    with pytest.raises(conav.ControlError, match="max_acceleration"):
        conav.Unicycle(nav, max_acceleration=0.0)
    with pytest.raises(conav.ControlError, match="final_heading` = NaN is invalid: it must be finite"):
        conav.Unicycle(nav, final_heading=float("nan"))
    with pytest.raises(conav.ControlError, match="final_heading"):
        conav.Unicycle(nav, final_heading=float("inf"))
    for key in ["heading_gain", "slowdown_radius", "handover_radius"]:
        with pytest.raises(conav.ControlError, match=key):
            conav.Unicycle(nav, **{key: -1.0})
    with pytest.raises(conav.ControlError, match="dt` = 0 is invalid"):
        conav.Controller(uni, dt=0.0)
    with pytest.raises(conav.ControlError, match="dt"):
        conav.Controller(uni, dt=float("nan"))
    with pytest.raises(conav.ControlError, match="max_speed` = -1"):
        conav.Controller(conav.Kinematic(nav), max_speed=-1.0)
    with pytest.raises(ValueError, match="kinematic robot only"):
        conav.Controller(uni, max_speed=1.0)
    with pytest.raises(ValueError, match="needs dt"):
        conav.Controller(conav.Unicycle(nav, max_acceleration=1.0))
    with pytest.raises(TypeError, match="Kinematic, conav.Dynamic or conav.Unicycle, got Navigation"):
        conav.Controller(nav)
    with pytest.raises(conav.ControlError, match="dt"):
        ctrl.command((0.1, 0.1, 0.0), dt=-1.0)
    # States: not finite, outside, wrong kind, wrong shape.
    with pytest.raises(conav.EvalError, match=r"state: point \(NaN, 0.1\) is not a finite number"):
        ctrl.command((float("nan"), 0.1, 0.0))
    with pytest.raises(conav.EvalError, match="heading NaN is not finite"):
        ctrl.command((0.1, 0.1, float("nan")))
    with pytest.raises(conav.EvalError, match="speed inf is not finite"):
        ctrl.command((0.1, 0.1, 0.0), float("inf"))
    with pytest.raises(conav.EvalError, match=r"\(9, 9\) is outside"):
        ctrl.command((9.0, 9.0, 0.0))
    with pytest.raises(TypeError, match="pose"):
        ctrl.command(0.1 + 0.1j)
    with pytest.raises(ValueError, match="one pose"):
        ctrl.command(np.zeros((2, 3)))
    with pytest.raises(TypeError, match="forward speed"):
        conav.Controller(conav.Unicycle(nav, max_acceleration=1.0), dt=0.01).command((0.1, 0.1, 0.0))
    ck, cd = conav.Controller(conav.Kinematic(nav)), conav.Controller(conav.Dynamic(nav))
    with pytest.raises(TypeError, match="needs its velocity"):
        cd.command(0.1 + 0.1j)
    with pytest.raises(conav.EvalError, match=r"velocity \(NaN, 0\) is not finite"):
        cd.command(0.1 + 0.1j, complex(np.nan, 0))
    with pytest.raises(ValueError, match="one state"):
        ck.command(np.zeros(3, complex))
    with pytest.raises(conav.EvalError, match="not a finite number"):
        ck.command(complex(np.inf, 0))
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        ck.command((0.1, 0.1, 0.0))


def test_unicycle_command_arrays_and_errors(fig2_scene, fig2):
    nav = fig2.navigation()
    uni = conav.Unicycle(nav)
    z = interior_points(fig2_scene, fig2, 12, seed=13)
    poses = np.stack([z.real, z.imag, np.linspace(0, 6, 12)], -1)
    v, w = uni.command(poses)
    assert v.shape == w.shape == (12,)
    v2, w2 = uni.command(poses.reshape(3, 4, 3))
    assert v2.shape == (3, 4) and np.array_equal(v2.ravel(), v) and np.array_equal(w2.ravel(), w)
    # Non-contiguous arrays, lists and (position, heading) tuples give the same answers.
    assert np.array_equal(uni.command(np.asfortranarray(poses))[1], w)
    assert uni.command(list(poses[3])) == (v[3], w[3])
    assert uni.command((complex(z[3]), poses[3, 2])) == (v[3], w[3])
    bad = poses.copy()
    bad[4, 2] = np.nan
    bad[7, 0] = np.nan
    with pytest.raises(conav.EvalError, match=r"pose\[4\]: heading NaN is not finite"):
        uni.command(bad)
    vn, wn = uni.command(bad, errors="nan")
    good = np.ones(12, bool)
    good[[4, 7]] = False
    assert np.isnan(vn[~good]).all() and np.isnan(wn[~good]).all()
    assert np.array_equal(vn[good], v[good]) and np.array_equal(wn[good], w[good])
    with pytest.raises(ValueError, match=r"\(3,\) or \(\.\.\., 3\)"):
        uni.command(np.zeros((4, 2)))
    with pytest.raises(TypeError, match="dtype"):
        uni.command(np.zeros((4, 3), complex))
    with pytest.raises(TypeError, match="dtype"):
        uni.command(np.array(["a", "b", "c"]))
    with pytest.raises(ValueError, match=r"speed must be a float or have the poses' shape \[12\]"):
        uni.command(poses, np.zeros(5))
    with pytest.raises(ValueError, match=r"speed\[2\] = NaN is not finite"):
        uni.command(poses, np.array([0.0, 0.0, np.nan] + [0.0] * 9))
    with pytest.raises(ValueError, match="errors"):
        uni.command(poses, errors="skip")
    with pytest.raises(ValueError, match="one pose"):
        uni.evaluate(poses)
    with pytest.raises(conav.EvalError, match="outside"):
        uni.evaluate((9.0, 9.0, 0.0))
