"""The planner's two NLPs: assembled stage derivatives against CasADi's own AD, compiled = VM, and
the NLP's cost is the objective it claims, under every energy model too."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.model import ENERGY_MODELS, Limits, model_power_W, motor_data_of
from zonetraj.planning import (
    Objective,
    ObjectiveOptions,
    PlanOptions,
    TranscriptionOptions,
    ZoneConstraint,
    ZoneModeOptions,
    objective_value,
    plan,
    straight_line,
)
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


@pytest.mark.parametrize("representation, mode, objective, duration_s, smoothing_W, model", [
    (representation, *case, "mechanical") for representation in sorted(TRANSCRIPTIONS) for case in [
        ("inside", "energy", 2.0, None), ("outside", "time_energy", None, None), (None, "effort", 2.0, None),
        ("inside", "energy", 2.0, 0.3)]] + [("bspline", "line", "energy", 2.0, None, "mechanical")] + [
    (representation, "outside", "energy", 2.0, None, model) for representation in sorted(TRANSCRIPTIONS)
    for model in ("bus", "electrical", "copper")])
def test_assembled_derivatives_equal_casadi_ad_of_the_whole_nlp(rpr3, rpr3_zone, monkeypatch, representation, mode,
                                                                objective, duration_s, smoothing_W, model):
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")  # CasADi's AD needs the symbolic stage functions
    problem = _problem(rpr3, rpr3_zone, representation, mode, objective, duration_s, smoothing_W,
                       ObjectiveOptions(energy_model=model, motors=_motors(rpr3)))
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


def _motors(robot):
    """The arm's table with η = 0.4, so the bus's negative part counts."""
    return dataclasses.replace(motor_data_of(robot), regeneration=0.4)


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
@pytest.mark.parametrize("model", ENERGY_MODELS)
def test_nlp_cost_is_the_energy_model_it_claims(rpr3, monkeypatch, representation, model):
    """At the straight line with the slacks at the positive and negative parts of their power
    (per joint, or on the bus: Στq̇, plus the copper heat for electrical), the NLP's cost without
    regularization is the model's integral on the check points (numpy's model_power_W)."""
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    motors = _motors(rpr3)
    problem = _problem(rpr3, None, representation, None, "energy", 2.0,
                       options=ObjectiveOptions(regularization=0.0, energy_model=model, motors=motors))
    nlp = TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {})
    cost = ca.Function("f", [nlp.nlp["x"], nlp.nlp["p"]], [nlp.nlp["f"]])
    fractions, weights = problem.guess.quadrature()
    _, q, qd, qdd = problem.guess.evaluate(fractions * 2.0)
    integral = 2.0 * model_power_W(model, rpr3.dynamics.inverse(q, qd, qdd), qd, motors) @ weights
    assert float(cost(nlp.initial(problem), parameters(problem))) == pytest.approx(integral, rel=1e-12)


def test_each_energy_models_plan_is_the_cheapest_by_its_own_model(rpr3):
    """One free pair planned for each model's energy: by every model, that model's own plan costs
    no more than the others' (local optima within the regularization's share, under 0.2 % of the
    energy: objectives.py) — the NLP minimizes the model it claims."""
    motors = _motors(rpr3)
    plans = {model: plan(rpr3, START, GOAL, mode="free", duration_s=2.0,
                         options=PlanOptions(transcription=TranscriptionOptions(intervals=20),
                                             objective_options=ObjectiveOptions(energy_model=model, motors=motors)))
             for model in ENERGY_MODELS}

    def cost(motion, model):
        fractions, weights = motion.quadrature()
        _, q, qd, qdd = motion.evaluate(fractions * motion.duration_s)
        return motion.duration_s * model_power_W(model, rpr3.dynamics.inverse(q, qd, qdd), qd, motors) @ weights

    for model, own in plans.items():
        assert own.objective_value == pytest.approx(cost(own.motion, model), rel=1e-12)
        for name, other in plans.items():
            theirs = cost(other.motion, model)
            assert own.objective_value <= theirs + 2e-3 * abs(theirs), (model, name)


def test_the_models_needing_motor_data_refuse_an_objective_without_it(rpr3):
    for model in ("copper", "electrical"):
        with pytest.raises(InputError, match="motor data"):
            Objective.for_limits("energy", Limits.for_robot(rpr3).effort, ObjectiveOptions(energy_model=model))
