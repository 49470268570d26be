"""The B-spline planner on the 7-joint chain7, with a zone constraint: endpoints, rest to rest,
the limits on samples at 10× the check-point density, zone membership there, τ = inverse
dynamics along the spline, minimum time no slower than the fixed-duration plan, and other
modes and objectives (outside/effort, line/time_energy).

The zone is of two elements (m11, m22; α = 0.3), to keep the test fast: the full analysis of
chain7 sums 175 elements in g (scripts/benchmarks/bench_planning.py plans with that one)."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.model import Limits, load_robot
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan
from zonetraj.planning._checks import violations
from zonetraj.zones import ElementReport, build_zone, element_extrema, element_unit, list_elements, pairs_in_zone
from zonetraj.zones._derivatives import ElementDerivatives

pytestmark = pytest.mark.slow
DURATION_S = 2.0
# A quarter of the default 80 spans: what is checked (endpoints, limits between check points, the
# zone, τ along the spline, time against duration) does not depend on the spans, and each solve
# is several times cheaper.
SPANS = TranscriptionOptions(intervals=20)


@pytest.fixture(scope="module")
def chain7():
    return load_robot("chain7")


@pytest.fixture(scope="module")
def chain7_zone(chain7):
    elements = [e for e in list_elements(chain7.dynamics) if e.name in ("m11", "m22")]
    batch = ElementDerivatives(chain7.dynamics, elements)
    reports = [ElementReport.of(e, element_unit(e, chain7.dynamics),
                                element_extrema(lambda q, i=i: batch.evaluate(i, q), chain7.bounds, e.depends_on))
               for i, e in enumerate(elements)]
    return build_zone(chain7, elements, reports, alpha=0.3, combine="union", grid=41)


@pytest.fixture(scope="module")
def pair(chain7, chain7_zone):
    return pairs_in_zone(chain7, chain7_zone, 1, seed=2, min_separation=0.5)[0]


@pytest.fixture(scope="module")
def inside(chain7, chain7_zone, pair):
    return plan(chain7, *pair, zone=chain7_zone, mode="inside", duration_s=DURATION_S,
                options=PlanOptions(transcription=SPANS))


def test_the_inside_energy_plan_is_a_bspline_at_rest_on_its_endpoints(inside, pair):
    assert inside.representation == "bspline" and inside.solver_status == "Solve_Succeeded"
    np.testing.assert_allclose(inside.dense.q[[0, -1]], np.array(pair), atol=1e-12)
    np.testing.assert_allclose(inside.dense.qd[[0, -1]], 0, atol=1e-12)


def test_limits_and_zone_hold_at_ten_times_the_check_point_density(chain7, chain7_zone, inside):
    motion = inside.motion
    t, q, qd, qdd = motion.sample(20)  # 20 samples a span: 10 × the 2 check points a span
    tau = chain7.dynamics.inverse(q, qd, qdd)
    groups = violations(chain7, Limits.for_robot(chain7), t / motion.duration_s, q, qd, qdd, tau, None, *q[[0, -1]])
    for group in ("joint_range", "velocity", "acceleration"):
        assert groups[group] <= 1e-8, group  # the convex-hull bounds hold everywhere (IPOPT's constr_viol_tol)
    assert groups["effort"] <= 0.02  # the planner's dense tolerance: τ may bulge between check points
    assert np.all(chain7_zone.g(q) <= 0)


def test_the_plans_tau_is_the_inverse_dynamics_along_the_spline(chain7, inside):
    law = inside.time_law
    _, q, qd, qdd = inside.motion.evaluate(law.t)
    np.testing.assert_allclose(law.q, q, atol=1e-12)
    np.testing.assert_allclose(law.tau, chain7.dynamics.inverse(q, qd, qdd), atol=1e-6)


def test_minimum_time_is_no_slower_than_the_fixed_duration_plan(chain7, chain7_zone, pair, inside):
    fastest = plan(chain7, *pair, zone=chain7_zone, mode="inside", objective="time",
                   options=PlanOptions(transcription=SPANS))
    assert fastest.representation == "bspline"
    assert fastest.duration_s <= inside.duration_s
    np.testing.assert_allclose(fastest.dense.q[[0, -1]], np.array(pair), atol=1e-12)


@pytest.mark.parametrize("mode, objective", [("outside", "effort"), ("line", "time_energy")])
def test_other_modes_and_objectives_keep_endpoints_and_limits(chain7, chain7_zone, pair, mode, objective):
    duration_s = None if objective == "time_energy" else DURATION_S
    result = plan(chain7, *pair, zone=chain7_zone, mode=mode, objective=objective, duration_s=duration_s,
                  options=PlanOptions(transcription=SPANS))
    _, q, qd, qdd = result.motion.sample(20)
    np.testing.assert_allclose(q[[0, -1]], np.array(pair), atol=1e-12)
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)
    groups = violations(chain7, Limits.for_robot(chain7), np.linspace(0, 1, len(q)), q, qd, qdd,
                        chain7.dynamics.inverse(q, qd, qdd), None, *q[[0, -1]])
    assert max(groups[g] for g in ("joint_range", "velocity", "acceleration")) <= 1e-8
    assert groups["effort"] <= 0.02
