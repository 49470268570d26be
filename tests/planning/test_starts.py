"""The B-spline plan's two starts: the lower objective is kept, and every solve is counted."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.model import Limits
from zonetraj.planning import (
    Objective,
    PlanOptions,
    SolverOptions,
    ZoneConstraint,
    ZoneModeOptions,
    plan,
    straight_line,
)
from zonetraj.planning import _bspline_starts as starts
from zonetraj.planning._nlp import NLPProblem

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
SPANS = 80


def _problem(robot, zone) -> NLPProblem:
    limits = Limits.for_robot(robot)
    return NLPProblem(robot=robot, start=START, goal=GOAL, intervals=SPANS, duration_s=2.0, limits=limits,
                      objective=Objective.for_limits("energy", limits.effort),
                      zone_constraint=ZoneConstraint.of(zone, "inside", ZoneModeOptions(), START, GOAL),
                      guess=straight_line(START, GOAL, 2.0, "bspline", SPANS))


def test_the_lower_objective_of_the_two_starts_is_kept_with_every_solve_counted(rpr3, rpr3_zone, monkeypatch):
    problem = _problem(rpr3, rpr3_zone)
    solves = []
    real_solve = starts.solve_exact
    monkeypatch.setattr(starts, "solve_exact", lambda p: solves.append((p, real_solve(p))) or solves[-1][1])
    kept, how = starts.solve_bspline(problem, starts.STRAIGHT_LINE)
    # the direct start, then the coarse start: smoothed at half the spans, refined exactly at SPANS
    assert [p.intervals for p, _ in solves] == [SPANS, starts.coarse_spans(SPANS), SPANS]
    assert solves[0][0] is problem and solves[2][0].smoothing_W is None
    assert solves[1][0].smoothing_W == starts.smoothing_W(rpr3, problem.guess) > 0
    assert solves[2][0].guess is solves[1][1].motion
    direct, refined = solves[0][1], solves[2][1]
    assert kept.objective == min(direct.objective, refined.objective)
    assert kept.motion is (direct if direct.objective <= refined.objective else refined).motion
    assert kept.iterations == sum(s.iterations for _, s in solves)
    assert kept.wall_time_s == pytest.approx(sum(s.wall_time_s for _, s in solves), rel=1e-12)  # bookkeeping only
    assert "the lower objective" in how and "two starts" in how


@pytest.mark.parametrize("chosen, spans", [(("direct",), [SPANS]), (("coarse",), [SPANS // 2, SPANS])])
def test_one_start_runs_its_solves_only(rpr3, rpr3_zone, monkeypatch, chosen, spans):
    problem = _problem(rpr3, rpr3_zone)
    solves = []
    real_solve = starts.solve_exact
    monkeypatch.setattr(starts, "solve_exact", lambda p: solves.append(p) or real_solve(p))
    kept, how = starts.solve_bspline(problem, starts.STRAIGHT_LINE, chosen)
    assert [p.intervals for p in solves] == spans and "two starts" not in how
    assert kept.success and how == (starts.STRAIGHT_LINE if chosen == ("direct",) else f"a {SPANS // 2}-span plan "
                                    "from the straight line")


@pytest.mark.parametrize("chosen", [(), ("direct", "direct"), ("sideways",)])
def test_bad_starts_are_refused(chosen):
    with pytest.raises(InputError, match="must be distinct values of direct, coarse"):
        SolverOptions(starts=chosen)


def test_a_guess_is_solved_once_from_the_guess(rpr3, rpr3_zone, monkeypatch):
    problem = _problem(rpr3, rpr3_zone)
    solves = []
    real_solve = starts.solve_exact
    monkeypatch.setattr(starts, "solve_exact", lambda p: solves.append(p) or real_solve(p))
    _, how = starts.solve_bspline(problem, "a guess plan")
    assert len(solves) == 1 and solves[0] is problem and how == "a guess plan"


def test_the_default_runs_the_direct_start_alone(rpr3, rpr3_zone):
    result = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0)
    assert result.representation == "bspline" and result.start_from == starts.STRAIGHT_LINE


def test_a_plan_from_the_straight_line_says_which_start_won(rpr3, rpr3_zone):
    result = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0,
                  options=PlanOptions(solver=SolverOptions(starts=("direct", "coarse"))))
    assert result.representation == "bspline"
    assert result.start_from.startswith(("the straight line, the lower", f"a {starts.coarse_spans(SPANS)}-span plan"))
