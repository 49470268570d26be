"""The planner's two NLPs: assembled stage derivatives against CasADi's own AD, compiled = VM, and
the NLP's cost is the objective it claims."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from zonetraj.model import Limits
from zonetraj.planning import (Objective, ObjectiveOptions, PlanOptions, TranscriptionOptions, ZoneConstraint,
                               ZoneModeOptions, objective_value, plan, straight_line)
from zonetraj.planning._bspline_nlp import BSplineNLP
from zonetraj.planning._hermite_simpson_nlp import HermiteSimpsonNLP
from zonetraj.planning._nlp import NLPProblem, Structure, parameters
from zonetraj.planning._stage_nlp import StageFunctions

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
INTERVALS = 3
TRANSCRIPTIONS = {"hermite_simpson": HermiteSimpsonNLP, "bspline": BSplineNLP}


def _problem(robot, zone, representation: str, mode: str | None, objective: str, duration_s: float | None,
             smoothing_W: float | None = None, options: ObjectiveOptions = ObjectiveOptions()) -> NLPProblem:
    """``mode`` a zone mode, "line" (the B-spline held on the segment) or None (free)."""
    limits = Limits.for_robot(robot)
    zone_mode = mode if mode in ("inside", "outside") else None
    constraint = None if zone_mode is None else ZoneConstraint.of(zone, zone_mode, ZoneModeOptions(), START, GOAL)
    return NLPProblem(robot=robot, start=START, goal=GOAL, intervals=INTERVALS, duration_s=duration_s, limits=limits,
                      objective=Objective.for_limits(objective, limits.effort, options), zone_constraint=constraint,
                      guess=straight_line(START, GOAL, 2.0, representation, INTERVALS), smoothing_W=smoothing_W,
                      on_line=mode == "line")


@pytest.mark.parametrize("representation, mode, objective, duration_s, smoothing_W", [
    (representation, *case) for representation in sorted(TRANSCRIPTIONS) for case in [
        ("inside", "energy", 2.0, None), ("outside", "time_energy", None, None), (None, "effort", 2.0, None),
        ("inside", "energy", 2.0, 0.3)]] + [("bspline", "line", "energy", 2.0, None)])
def test_assembled_derivatives_equal_casadi_ad_of_the_whole_nlp(rpr3, rpr3_zone, monkeypatch, representation, mode,
                                                                objective, duration_s, smoothing_W):
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")  # CasADi's AD needs the symbolic stage functions
    problem = _problem(rpr3, rpr3_zone, representation, mode, objective, duration_s, smoothing_W)
    nlp = TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {})
    x, p, f, g = (nlp.nlp[k] for k in ("x", "p", "f", "g"))
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    lagrangian = lam_f * f + ca.dot(lam_g, g)
    reference = ca.Function("ad", [x, p, lam_f, lam_g],
                            [ca.gradient(f, x), ca.jacobian(g, x), ca.triu(ca.hessian(lagrangian, x)[0])])
    rng = np.random.default_rng(0)
    point = nlp.initial(problem) + 0.1 * rng.standard_normal(x.numel())
    weights = parameters(problem) * (1 + rng.random(p.numel()))
    multipliers = rng.standard_normal(g.numel())
    gradient, jacobian, hessian = (np.asarray(ca.DM(v).full()) for v in reference(point, weights, 0.7, multipliers))
    _, our_gradient = nlp.callbacks["grad_f"](point, weights)
    _, our_jacobian = nlp.callbacks["jac_g"](point, weights)
    our_hessian = nlp.callbacks["hess_lag"](point, weights, 0.7, multipliers)

    def scale(a):
        return max(1.0, np.abs(a).max())

    np.testing.assert_allclose(np.asarray(our_gradient.full()), gradient, atol=1e-10 * scale(gradient))
    np.testing.assert_allclose(np.asarray(ca.DM(our_jacobian).full()), jacobian, atol=1e-10 * scale(jacobian))
    np.testing.assert_allclose(np.asarray(ca.DM(our_hessian).full()), hessian, atol=1e-10 * scale(hessian))


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
def test_compiled_and_virtual_machine_nlps_give_the_same_plan(rpr3, rpr3_zone, monkeypatch, representation):
    structure = Structure.of(_problem(rpr3, rpr3_zone, representation, "inside", "energy", 2.0))
    assert TRANSCRIPTIONS[representation].of(structure, 30, {}).compiled
    transcription = TranscriptionOptions(representation=representation, intervals=30)
    compiled = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0,
                    options=PlanOptions(transcription=transcription))
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    assert not TRANSCRIPTIONS[representation].of(structure, 30, {}).compiled
    interpreted = plan(rpr3, START, GOAL, zone=rpr3_zone, mode="inside", duration_s=2.0,
                       options=PlanOptions(transcription=transcription))
    assert interpreted.representation == compiled.representation
    assert interpreted.iterations == compiled.iterations
    np.testing.assert_allclose(interpreted.dense.q, compiled.dense.q, atol=1e-7)
    assert interpreted.objective_value == pytest.approx(compiled.objective_value, rel=1e-8)


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
@pytest.mark.parametrize("objective", ["energy", "effort", "time", "time_energy"])
def test_nlp_cost_is_the_objective_it_claims(rpr3, monkeypatch, representation, objective):
    """At any motion (here the straight line) with the slacks at |τᵢq̇ᵢ|, the NLP's cost without
    regularization is the objective's value on the check points — and nothing else (an effort
    term that leaked into the time objective once moved its optimum from 0.91 s to 1.03 s)."""
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    duration = None if objective == "time" else 2.0
    problem = _problem(rpr3, None, representation, None, objective, duration,
                       options=ObjectiveOptions(regularization=0.0, energy_weight=0.3))
    nlp = TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {})
    cost = ca.Function("f", [nlp.nlp["x"], nlp.nlp["p"]], [nlp.nlp["f"]])
    assert float(cost(nlp.initial(problem), parameters(problem))) == pytest.approx(
        objective_value(rpr3, problem.objective, problem.guess), rel=1e-12)


def test_the_smoothed_energy_is_within_its_bound_of_the_exact_one(rpr3, monkeypatch):
    """Σ(√((τq̇)² + ε²) − ε) lies between Σ|τq̇| − nε and Σ|τq̇|: the first stage's cost against the
    exact objective on the same motion."""
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    epsilon = 0.3
    problem = _problem(rpr3, None, "bspline", None, "energy", 2.0, smoothing_W=epsilon,
                       options=ObjectiveOptions(regularization=0.0))
    nlp = BSplineNLP(Structure.of(problem), INTERVALS, {})
    smoothed = float(ca.Function("f", [nlp.nlp["x"], nlp.nlp["p"]], [nlp.nlp["f"]])(nlp.initial(problem),
                                                                                     parameters(problem)))
    exact = objective_value(rpr3, problem.objective, problem.guess)
    assert exact - rpr3.n * epsilon * 2.0 <= smoothed < exact


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
def test_a_cached_stage_library_is_loaded_without_deriving_again(rpr3, rpr3_zone, monkeypatch, representation):
    # Deriving skew5's inside stages takes ~3 s per NLP; a warm cache must not pay it again.
    problem = _problem(rpr3, rpr3_zone, representation, "inside", "energy", 2.0)
    assert TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {}).compiled

    def derive(cls, group):
        raise AssertionError(f"{group.core.name()} was derived again")

    monkeypatch.setattr(StageFunctions, "of", classmethod(derive))
    assert TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS + 1, {}).compiled
