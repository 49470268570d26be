"""The planner's NLP: assembled stage derivatives against CasADi's own AD, and compiled = VM."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from zonetraj.model import Limits
from zonetraj.planning import (Objective, ObjectiveOptions, TranscriptionOptions, ZoneConstraint, ZoneModeOptions,
                               objective_value, plan, straight_line_knots)
from zonetraj.planning._stage_nlp import StageFunctions
from zonetraj.planning._transcription import NLPProblem, PlanningNLP, Structure, parameters

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
INTERVALS = 3


def _problem(robot, zone, mode: str | None, objective: str, duration_s: float | None) -> NLPProblem:
    limits = Limits.for_robot(robot)
    constraint = None if mode is None else ZoneConstraint.of(zone, mode, ZoneModeOptions(), START, GOAL)
    return NLPProblem(robot=robot, start=START, goal=GOAL, intervals=INTERVALS, duration_s=duration_s, limits=limits,
                      objective=Objective.for_limits(objective, limits.effort), zone_constraint=constraint,
                      guess=straight_line_knots(START, GOAL, 2.0, INTERVALS))


@pytest.mark.parametrize("mode, objective, duration_s", [("inside", "energy", 2.0), ("outside", "time_energy", None),
                                                         (None, "effort", 2.0)])
def test_assembled_derivatives_equal_casadi_ad_of_the_whole_nlp(rpr3, rpr3_zone, monkeypatch, mode, objective,
                                                                duration_s):
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")  # CasADi's AD needs the symbolic stage functions
    problem = _problem(rpr3, rpr3_zone, mode, objective, duration_s)
    nlp = PlanningNLP(Structure.of(problem), INTERVALS, {})
    x, p, f, g = (nlp.nlp[k] for k in ("x", "p", "f", "g"))
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    reference = ca.Function("ad", [x, p, lam_f, lam_g],
                            [ca.gradient(f, x), ca.jacobian(g, x), ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), x)[0])])
    rng = np.random.default_rng(0)
    point = nlp.initial(problem) + 0.1 * rng.standard_normal(x.numel())
    weights = parameters(problem) * (1 + rng.random(p.numel()))
    multipliers = rng.standard_normal(g.numel())
    gradient, jacobian, hessian = (np.asarray(ca.DM(v).full()) for v in reference(point, weights, 0.7, multipliers))
    _, our_gradient = nlp.callbacks["grad_f"](point, weights)
    _, our_jacobian = nlp.callbacks["jac_g"](point, weights)
    our_hessian = nlp.callbacks["hess_lag"](point, weights, 0.7, multipliers)
    scale = lambda a: max(1.0, np.abs(a).max())
    np.testing.assert_allclose(np.asarray(our_gradient.full()), gradient, atol=1e-10 * scale(gradient))
    np.testing.assert_allclose(np.asarray(ca.DM(our_jacobian).full()), jacobian, atol=1e-10 * scale(jacobian))
    np.testing.assert_allclose(np.asarray(ca.DM(our_hessian).full()), hessian, atol=1e-10 * scale(hessian))


def test_compiled_and_virtual_machine_nlps_give_the_same_plan(rpr3, rpr3_zone, monkeypatch):
    structure = Structure.of(_problem(rpr3, rpr3_zone, "inside", "energy", 2.0))
    assert PlanningNLP.of(structure, 30, {}).compiled
    transcription = TranscriptionOptions(intervals=30)
    compiled = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0, transcription=transcription)
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    assert not PlanningNLP.of(structure, 30, {}).compiled
    interpreted = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0, transcription=transcription)
    assert interpreted.iterations == compiled.iterations
    np.testing.assert_allclose(interpreted.knots.q, compiled.knots.q, atol=1e-7)
    assert interpreted.objective_value == pytest.approx(compiled.objective_value, rel=1e-8)


@pytest.mark.parametrize("objective", ["energy", "effort", "time", "time_energy"])
def test_nlp_cost_is_the_objective_it_claims(rpr3, rpr3_zone, monkeypatch, objective):
    """At any motion (here the straight line) with the slacks at |τᵢq̇ᵢ|, the NLP's cost without
    regularization is the objective's value on the check points — and nothing else (an effort
    term that leaked into the time objective once moved its optimum from 0.91 s to 1.03 s)."""
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    limits = Limits.for_robot(rpr3)
    measure = Objective.for_limits(objective, limits.effort, ObjectiveOptions(regularization=0.0, energy_weight=0.3))
    guess = straight_line_knots(START, GOAL, 2.0, INTERVALS)
    duration = None if objective == "time" else 2.0
    problem = NLPProblem(robot=rpr3, start=START, goal=GOAL, intervals=INTERVALS, duration_s=duration,
                         limits=limits, objective=measure, zone_constraint=None, guess=guess)
    nlp = PlanningNLP(Structure.of(problem), INTERVALS, {})
    cost = ca.Function("f", [nlp.nlp["x"], nlp.nlp["p"]], [nlp.nlp["f"]])
    assert float(cost(nlp.initial(problem), parameters(problem))) == pytest.approx(
        objective_value(rpr3, measure, guess), rel=1e-12)



def test_a_cached_stage_library_is_loaded_without_deriving_again(rpr3, rpr3_zone, monkeypatch):
    # Deriving skew5's inside stages takes ~3 s per NLP; a warm cache must not pay it again.
    problem = _problem(rpr3, rpr3_zone, "inside", "energy", 2.0)
    assert PlanningNLP(Structure.of(problem), INTERVALS, {}).compiled

    def derive(cls, group):
        raise AssertionError(f"{group.core.name()} was derived again")

    monkeypatch.setattr(StageFunctions, "of", classmethod(derive))
    assert PlanningNLP(Structure.of(problem), INTERVALS + 1, {}).compiled
