"""The energy slacks' bound: above every |s τᵢq̇ᵢ| the limits allow, so it cuts no feasible motion."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from zonetraj.model import Limits
from zonetraj.planning import Objective, _nlp, plan, straight_line
from zonetraj.planning._nlp import NLPProblem, point_bounds, point_layout

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
SPANS = 8
TOL = _nlp.IPOPT_OPTIONS["tol"]


def _problem(robot, duration_s: float, limits: Limits) -> NLPProblem:
    return NLPProblem(robot=robot, start=START, goal=GOAL, intervals=SPANS, duration_s=duration_s, limits=limits,
                      objective=Objective.for_limits("energy", limits.effort), zone_constraint=None,
                      guess=straight_line(START, GOAL, duration_s, "bspline", SPANS))


@pytest.mark.parametrize("duration_s", [2.0, 60.0])  # s = 1, and s = 6 (a long motion's scaled slacks)
def test_the_slack_bound_is_above_every_power_the_limits_allow(rpr3, duration_s):
    """The largest |s τᵢq̇ᵢ| over the corners of the box |τ| ≤ τ_max, |q̇| ≤ q̇_max (where a
    bilinear function has its extremes) is under the bound of p⁺ and of p⁻."""
    limits = Limits.for_robot(rpr3, velocity=np.array([2.0, 1.5, 3.0]))
    problem = _problem(rpr3, duration_s, limits)
    point, rows = point_layout(rpr3.n, power=True, slack=False)
    low, high = point_bounds(problem, point, rows, points=5)
    scale = _nlp.duration_scale(problem)
    for j in range(rpr3.n):
        corners = itertools.product((-1, 1), repeat=2)
        largest = max(abs(scale * a * limits.effort[j] * b * limits.velocity[j]) for a, b in corners)
        for name in ("p_plus", "p_minus"):
            assert np.all(low[point[name]][j] == 0)
            assert np.all(high[point[name]][j] >= largest)
    assert np.array_equal(high[point["tau"]][:, 0], limits.effort)


def test_an_unlimited_joint_leaves_its_slacks_unbounded(rpr3):
    limits = Limits.for_robot(rpr3, velocity=np.array([2.0, np.inf, 3.0]))
    point, rows = point_layout(rpr3.n, power=True, slack=False)
    _, high = point_bounds(_problem(rpr3, 2.0, limits), point, rows, points=3)
    assert np.isinf(high[point["p_plus"]][1]).all() and np.isfinite(high[point["p_plus"]][[0, 2]]).all()


def test_the_slack_bound_keeps_the_energy_optimum(rpr3, rpr3_zone, monkeypatch):
    """README's plan solved without the bound, then with it from that optimum: it ends no higher
    (within IPOPT's tol), so the bound cut nothing there, and the optimum's |s τᵢq̇ᵢ| lies below
    the bound at every check point."""
    monkeypatch.setattr(_nlp, "SLACK_BOUND_FACTOR", np.inf)
    unbounded = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0)
    monkeypatch.undo()
    bounded = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0, guess=unbounded)
    assert bounded.objective_value <= unbounded.objective_value * (1 + TOL)
    law, limits = unbounded.time_law, Limits.for_robot(rpr3)
    assert np.all(np.abs(law.tau * law.qd) < _nlp.SLACK_BOUND_FACTOR * limits.effort * limits.velocity)
