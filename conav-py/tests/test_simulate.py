"""simulate(scene): per-run arrays consistent with the summary, every paper-fig2 robot
verified; the outcome is a sequence of its runs; a moved goal reuses the map."""

import numpy as np

import conav


def test_fig2_simulation(fig2_scene, fig2):
    sim = conav.simulate(fig2_scene, fig2)
    assert len(sim.runs) == 4 and sim.verified and sim.k == 6 and sim.goal == 0j
    assert sim.summary["critical_points"]["ok"] is True
    assert sim.summary["map"]["sweeps"] == fig2.report["sweeps"]
    for robot, run in zip(fig2_scene.robots, sim.runs):
        n = len(run.t)
        assert run.x.shape == run.v.shape == run.phi.shape == run.lyapunov.shape == (n,)
        assert run.x[0] == robot["start"] and run.t[0] == 0.0
        assert np.all(np.diff(run.t) > 0)
        assert abs(run.x[-1] - sim.goal) <= fig2_scene.goal_tolerance
        assert run.summary["reached_goal"] and run.summary["verified"]
        assert run.summary["steps"] == n - 1, (run.summary["steps"], n)
        assert np.all(np.diff(run.lyapunov) <= 1e-10 * run.lyapunov[0])
        # The recorded φ is φ∘T at the recorded positions.
        nav = fig2.navigation()
        assert np.abs(nav.value(run.x[:-1]) - run.phi[:-1]).max() < 1e-15
        assert run.xy.shape == (n, 2) and np.array_equal(run.xy[:, 1], run.x.imag)
    # A sequence of its runs, as atlas.simulate()'s AtlasSimulation is.
    assert len(sim) == 4 and list(sim) == sim.runs
    assert sim[0] is sim.runs[0] and sim[-1] is sim.runs[3] and sim[1:3] == sim.runs[1:3]
    assert repr(sim[0]).startswith("Run(index=0, model=")


def test_moved_goal(fig2_scene, fig2):
    sim = conav.simulate(fig2_scene, fig2, goal=-0.2 + 0.9j)
    assert sim.goal == -0.2 + 0.9j and sim.map is fig2
    for run in sim.runs:
        assert run.summary["min_clearance"] > 0
