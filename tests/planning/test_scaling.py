"""The NLP scaled by the limits (``SolverOptions.scaling``): its assembled derivatives are those
of the scaled functions, the scaled limits are ±1, IPOPT reaches the unscaled NLP's optimum, and
the planner's rule picks the scaling by arm size and start."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from tests.planning.test_transcription import GOAL, INTERVALS, START, TRANSCRIPTIONS
from zonetraj.errors import InputError
from zonetraj.model import Limits, load_robot
from zonetraj.planning import (
    SCALING_PARTS,
    Objective,
    PlanOptions,
    SolverOptions,
    TranscriptionOptions,
    plan,
    planner,
    straight_line,
)
from zonetraj.planning._arguments import check_task
from zonetraj.planning._nlp import IPOPT_OPTIONS, NLPProblem, Structure, parameters, scaled


def _problem(robot, representation: str, objective: str = "energy", start=START, goal=GOAL) -> NLPProblem:
    """A free-mode problem at T = 2 s from the straight line, all parts scaled."""
    limits = Limits.for_robot(robot)
    return NLPProblem(robot=robot, start=start, goal=goal, intervals=INTERVALS, duration_s=2.0, limits=limits,
                      objective=Objective.for_limits(objective, limits.effort), zone_constraint=None,
                      guess=straight_line(start, goal, 2.0, representation, INTERVALS), scaling=SCALING_PARTS)


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
def test_scaled_derivatives_equal_casadi_ad_of_the_scaled_nlp(rpr3, rpr3_zone, monkeypatch, representation):
    """∇f̃, ∂g̃/∂x̃ and ∇²L̃ of the wrapped callbacks against CasADi's AD of σ·f(d∘x̃) and e∘g(d∘x̃),
    at a random point with random d, e, σ (so a missing or misplaced factor shows)."""
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    problem = _problem(rpr3, representation)
    nlp = TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {})
    scaled_nlp, callbacks = scaled(nlp.nlp, nlp.callbacks)
    x, p, f, g = (scaled_nlp[k] for k in ("x", "p", "f", "g"))
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    reference = ca.Function("ad", [x, p, lam_f, lam_g],
                            [ca.gradient(f, x), ca.jacobian(g, x),
                             ca.triu(ca.hessian(lam_f * f + ca.dot(lam_g, g), x)[0])])
    rng = np.random.default_rng(1)
    n_x, n_g = x.numel(), g.numel()
    d, e, sigma = 0.5 + rng.random(n_x), 0.5 + rng.random(n_g), 0.3
    point = (nlp.initial(problem) + 0.1 * rng.standard_normal(n_x)) / d
    weights = np.concatenate([parameters(problem), d, e, [sigma]])
    multipliers = rng.standard_normal(n_g)
    expected = [np.asarray(ca.DM(v).full()) for v in reference(point, weights, 0.7, multipliers)]
    ours = [callbacks["grad_f"](point, weights)[1], callbacks["jac_g"](point, weights)[1],
            callbacks["hess_lag"](point, weights, 0.7, multipliers)]
    for value, reference_value in zip(ours, expected):
        np.testing.assert_allclose(np.asarray(ca.DM(value).full()), reference_value,
                                   atol=1e-10 * max(1.0, np.abs(reference_value).max()))


@pytest.mark.parametrize("representation", sorted(TRANSCRIPTIONS))
def test_scaled_limits_are_within_one_and_reach_it(rpr3, representation):
    """With variables and rows scaled, every finite bound of a free variable (τ, interior
    positions, q̇, q̈) and every nonzero limit row (range, velocity, acceleration) lies in [−1, 1],
    with ±1 the largest: the units are the limits (the slacks' bounds are [0, ∞))."""
    problem = _problem(rpr3, representation)
    nlp = TRANSCRIPTIONS[representation](Structure.of(problem), INTERVALS, {})
    bounds = nlp.bounds(problem)
    d, e, sigma = nlp.scales(problem, nlp.initial(problem), parameters(problem))
    assert d.shape == bounds["lbx"].shape and e.shape == bounds["lbg"].shape
    for low, high in ((bounds["lbx"] / d, bounds["ubx"] / d), (bounds["lbg"] * e, bounds["ubg"] * e)):
        free = (low < high) & np.isfinite(high) & (high > 0)
        assert free.any()
        assert np.all(np.abs(low[free]) <= 1 + 1e-15) and np.all(np.abs(high[free]) <= 1 + 1e-15)
        assert np.isclose(np.maximum(np.abs(low[free]), np.abs(high[free])).min(), 1.0)
    x0 = nlp.initial(problem)
    f0, _ = nlp.callbacks["grad_f"](x0, parameters(problem))
    assert sigma * float(f0) == pytest.approx(1.0)  # the start's energy is > 1 J: scaled to 1


def test_unknown_scaling_parts_are_refused():
    with pytest.raises(InputError, match="scaling"):
        SolverOptions(scaling=("variables", "limits"))
    with pytest.raises(InputError, match="distinct"):
        SolverOptions(scaling=("rows", "rows"))


@pytest.mark.parametrize("representation", ["bspline", "hermite_simpson"])
def test_the_scaled_nlp_has_the_unscaled_optimum(planar2r, representation):
    """planar2r's effort plan (a smooth objective with one optimum here) scaled and unscaled: the
    same objective within IPOPT's tolerance and the same motion. IPOPT stops both at tol 1e-8 on
    its (differently) scaled KKT error; the objective's first-order error is that tol times
    the multipliers' size, so 1e-6 relative; the positions to 1e-5 rad (the optimum's curvature)."""
    start, goal = np.array([0.3, 0.6]), np.array([1.4, -0.5])
    transcription = TranscriptionOptions(representation=representation, intervals=20)
    plans = [plan(planar2r, start, goal, mode="free", objective="effort", duration_s=2.0,
                  options=PlanOptions(transcription=transcription, solver=SolverOptions(scaling=parts)))
             for parts in ((), SCALING_PARTS)]
    assert all(p.solver_status == "Solve_Succeeded" for p in plans)
    unscaled, scaled_plan = plans
    assert scaled_plan.objective_value == pytest.approx(unscaled.objective_value, rel=1e-6)
    np.testing.assert_allclose(scaled_plan.dense.q, unscaled.dense.q, atol=1e-5)
    assert IPOPT_OPTIONS["tol"] == 1e-8  # the tolerance the bounds above follow from



def _endpoints(robot) -> tuple[np.ndarray, np.ndarray]:
    """Two configurations a quarter and a third into each joint's range."""
    lo, hi = robot.bounds.T
    return lo + (hi - lo) / 4, lo + (hi - lo) / 3


def _problem_of(robot, options: PlanOptions = PlanOptions(), mode: str = "free") -> NLPProblem:
    """The NLP ``plan`` would solve for an energy plan of ``robot`` in ``mode`` with ``options``."""
    task = check_task(robot, *_endpoints(robot), None, mode, "energy", 2.0, options)
    return planner._problem(planner._build(task))


def test_the_rule_scales_by_arm_size_start_and_mode(rpr3):
    """chain7 (7 joints) from the straight line: variables scaled, IPOPT's gradient scaling off;
    inside from a guess plan: IPOPT's scaling off only; free from a guess, rpr3 (3 joints), or
    above ``scaled_joints``: neither; an explicit ``scaling`` or IPOPT option wins over the rule."""
    chain7 = load_robot("chain7")
    ruled = _problem_of(chain7)
    assert ruled.scaling == ("variables",) and ruled.ipopt_options["nlp_scaling_method"] == "none"
    guess = plan(chain7, *_endpoints(chain7), mode="naive", duration_s=2.0)
    for robot, solver, guess_plan in ((rpr3, SolverOptions(), None), (chain7, SolverOptions(scaled_joints=8), None),
                                      (chain7, SolverOptions(scaled_joints=None), None),
                                      (chain7, SolverOptions(), guess)):
        unscaled = _problem_of(robot, PlanOptions(solver=solver, guess=guess_plan))
        assert unscaled.scaling == () and "nlp_scaling_method" not in unscaled.ipopt_options
    free_task = check_task(chain7, *_endpoints(chain7), None, "free", "energy", 2.0, PlanOptions(guess=guess))
    assert planner._scaling(dataclasses.replace(free_task, mode="inside")) == ((), {"nlp_scaling_method": "none"})
    assert planner._scaling(dataclasses.replace(free_task, mode="outside")) == ((), {})
    explicit = _problem_of(chain7, PlanOptions(solver=SolverOptions(scaling=("rows",))))
    assert explicit.scaling == ("rows",) and "nlp_scaling_method" not in explicit.ipopt_options
    chosen = _problem_of(chain7, PlanOptions(solver=SolverOptions(ipopt={"nlp_scaling_method": "gradient-based"})))
    assert chosen.scaling == ("variables",) and chosen.ipopt_options["nlp_scaling_method"] == "gradient-based"
