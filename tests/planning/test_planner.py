"""The planner on rpr3 with its real zone: modes, limits, objectives, errors.

Representative pairs (q1 rad, q2 m, q3 rad), both endpoints inside rpr3's zone (α = 0.1, union):
- PAIR_A: from the band q3 = 0 at q2 = 0.3 to the band q3 ≈ 1.5 near q2 = −0.22 — the straight
  line leaves the zone, so inside and free differ;
- PAIR_B: along the band near q2 = −0.2 from q3 = −1 to q3 = 1 — the straight line stays in the
  zone, and every motion from q3 < 0 to q3 > 0 crosses the zone's band at q3 = 0.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj.errors import InputError, SolverError
from zonetraj.laws import plan_law
from zonetraj.model import Limits
from zonetraj.planning import (
    MODES,
    OBJECTIVES,
    ObjectiveOptions,
    PlanOptions,
    TranscriptionOptions,
    ZoneModeOptions,
    plan,
)
from zonetraj.planning._nlp import IPOPT_OPTIONS

PAIR_A = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))
PAIR_B = (np.array([0.0, -0.2, -1.0]), np.array([3.0, -0.2, 1.0]))
PAIRS = {"A": PAIR_A, "B": PAIR_B}
DURATION_S = 2.0
INTERVALS = 30
TRANSCRIPTION = TranscriptionOptions(intervals=INTERVALS)
# IPOPT relaxes a variable's bounds by bound_relax_factor × max(1, |bound|) (its option reference;
# default 1e-8, which the planner keeps), so a successful solve may end that far past a joint
# range, and a dense sample (a convex combination of the spline's coefficients) no further.
BOUND_RELAX = IPOPT_OPTIONS.get("bound_relax_factor", 1e-8)


def in_range(q, robot):
    """q (…, n) within the joint ranges up to the solver's bound relaxation."""
    lo, hi = robot.bounds.T
    return bool(np.all(q >= lo - BOUND_RELAX * np.maximum(1, np.abs(lo)))
                and np.all(q <= hi + BOUND_RELAX * np.maximum(1, np.abs(hi))))


@pytest.fixture(scope="module")
def plans(rpr3, rpr3_zone):
    """Energy-optimal plans of each mode for each pair, T = 2 s."""
    return {(pair, mode): plan(rpr3, *PAIRS[pair], zone=rpr3_zone, mode=mode, objective="energy", duration_s=DURATION_S,
                               options=PlanOptions(transcription=TRANSCRIPTION))
            for pair in PAIRS for mode in MODES}


@pytest.mark.parametrize("pair", sorted(PAIRS))
@pytest.mark.parametrize("mode", MODES)
def test_every_mode_solves_rest_to_rest(plans, pair, mode):
    result = plans[pair, mode]
    start, goal = PAIRS[pair]
    assert result.solver_status in ("Solve_Succeeded", "not optimized")
    assert result.duration_s == DURATION_S
    np.testing.assert_allclose(result.path[0], start, atol=1e-9)
    np.testing.assert_allclose(result.path[-1], goal, atol=1e-9)
    np.testing.assert_allclose(result.dense.qd[[0, -1]], 0, atol=1e-9)
    assert result.path.shape == (10 * INTERVALS + 1, 3)
    assert result.time_law.t.shape == (2 * INTERVALS + 1,)
    assert np.all(np.diff(result.time_law.t) > 0)


@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_inside_plan_stays_in_the_zone_at_ten_times_the_knot_density(plans, rpr3_zone, pair):
    result = plans[pair, "inside"]
    _, q, _, _ = result.motion.sample(10)
    assert len(q) == 10 * INTERVALS + 1
    assert np.all(rpr3_zone.contains(q))
    assert np.all(rpr3_zone.g(q) <= 0)


def test_pair_a_straight_line_leaves_the_zone_so_inside_differs_from_naive(plans):
    assert plans["A", "naive"].zone_time_fraction < 0.9
    assert plans["A", "inside"].zone_time_fraction == 1.0


def test_outside_plan_is_outside_between_the_exit_ramps(plans, rpr3_zone):
    """PAIR_A can leave the zone: outside φT ≤ t ≤ (1 − φ)T (φ = 0.25) no dense sample is inside."""
    result = plans["A", "outside"]
    phi = result.settings["exit_fraction"]
    middle = (result.dense.t >= phi * DURATION_S) & (result.dense.t <= (1 - phi) * DURATION_S)
    assert not np.any(rpr3_zone.contains(result.dense.q[middle]))


def test_outside_plan_crosses_a_separating_band_only_briefly(plans):
    """PAIR_B's zone band at q3 = 0 separates start from goal: outside spends far less time inside."""
    assert plans["B", "inside"].zone_time_fraction == 1.0
    assert plans["B", "outside"].zone_time_fraction < 0.75


@pytest.mark.parametrize("key", [(p, m) for p in PAIRS for m in MODES])
def test_limits_hold_at_the_points_and_in_between(rpr3, plans, key):
    """Joint range, velocity, acceleration exactly (Bernstein bounds) at 40 samples per interval;
    effort within 2 % of the limit between points (the planner's promise, planning.md), and
    1e-6 at the points."""
    result = plans[key]
    limits = Limits.for_robot(rpr3)
    _, q, qd, qdd = result.motion.sample(40)
    tau = rpr3.dynamics.inverse(q, qd, qdd)
    assert in_range(q, rpr3)
    assert np.all(np.abs(qd) <= limits.velocity * (1 + 1e-7))
    assert np.all(np.abs(qdd) <= limits.acceleration * (1 + 1e-7))
    assert np.all(np.abs(result.time_law.tau) <= limits.effort * (1 + 1e-6))
    assert np.all(np.abs(tau) <= limits.effort * 1.02)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("objective", OBJECTIVES)
def test_every_mode_and_objective_keeps_endpoints_limits_and_zone_densely(rpr3, rpr3_zone, mode, objective):
    """Pair A with INTERVALS spans: at rest on the endpoints; joint range, velocity and
    acceleration on 20 samples a span (10× the check points), effort within the dense tolerance;
    inside the zone there for mode inside."""
    duration_s = None if objective in ("time", "time_energy") else DURATION_S
    result = plan(rpr3, *PAIR_A, zone=rpr3_zone, mode=mode, objective=objective, duration_s=duration_s,
                  options=PlanOptions(transcription=TRANSCRIPTION))
    limits = Limits.for_robot(rpr3)
    _, q, qd, qdd = result.motion.sample(20)
    np.testing.assert_allclose(q[[0, -1]], np.array(PAIR_A), atol=1e-9)
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-9)
    assert in_range(q, rpr3)
    assert np.all(np.abs(qd) <= limits.velocity * (1 + 1e-7))
    assert np.all(np.abs(qdd) <= limits.acceleration * (1 + 1e-7))
    assert np.all(np.abs(rpr3.dynamics.inverse(q, qd, qdd)) <= limits.effort * 1.02)
    if mode == "inside":
        assert np.all(rpr3_zone.g(q) <= 0)


@pytest.mark.parametrize("key", [(p, m) for p in PAIRS for m in MODES])
def test_the_time_in_the_zone_is_the_share_of_dense_samples_in_the_real_zone(rpr3_zone, plans, key):
    """Exact membership (zone.contains), not the smooth g the planner constrains."""
    result = plans[key]
    assert result.zone_time_fraction == np.count_nonzero(rpr3_zone.contains(result.dense.q)) / len(result.dense.q)


@pytest.mark.parametrize("pair", sorted(PAIRS))
@pytest.mark.parametrize("mode", ["free", "inside"])
def test_energy_optimal_costs_no_more_than_naive(plans, pair, mode):
    assert plans[pair, mode].energy_J <= plans[pair, "naive"].energy_J
    assert plans[pair, mode].objective_value <= plans[pair, "naive"].objective_value


@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_line_keeps_the_straight_path_and_times_it_no_worse_than_naive(plans, pair):
    """Mode line optimizes only the timing: every dense sample lies on the segment start → goal,
    moving forward from 0 to 1 along it, and its energy is below naive's (the naive timing is
    one of line's feasible timings, and not the energy-optimal one)."""
    start, goal = PAIRS[pair]
    line, naive = plans[pair, "line"], plans[pair, "naive"]
    delta = goal - start
    along = (line.dense.q - start) @ delta / (delta @ delta)
    np.testing.assert_allclose(line.dense.q, start + along[:, None] * delta, atol=1e-9)
    assert along.min() >= -1e-9 and along.max() <= 1 + 1e-9
    assert line.energy_J <= naive.energy_J
    # Strictly lower, by far more than IPOPT's tol (1e-8): the timing was optimized, not kept.
    assert line.objective_value < naive.objective_value * (1 - 1e-6)


def test_line_mode_needs_the_bspline(rpr3):
    with pytest.raises(InputError, match=r"mode 'line' holds the B-spline's control points .* use representation "
                                         r"'bspline'"):
        plan(rpr3, *PAIR_A, mode="line", duration_s=DURATION_S,
             options=PlanOptions(transcription=TranscriptionOptions(representation="hermite_simpson")))


def test_free_mode_is_no_worse_than_inside_or_outside(plans):
    for pair in PAIRS:
        free = plans[pair, "free"].objective_value
        assert free <= plans[pair, "inside"].objective_value * (1 + 1e-3)
        assert free <= plans[pair, "outside"].objective_value * (1 + 1e-3)
        assert free <= plans[pair, "line"].objective_value * (1 + 1e-3)


@pytest.mark.parametrize("key", [("A", "inside"), ("B", "outside"), ("A", "naive")])
def test_nlp_tau_equals_inverse_dynamics_along_its_states(rpr3, plans, key):
    law = plans[key].time_law
    np.testing.assert_allclose(law.tau, rpr3.dynamics.inverse(law.q, law.qd, law.qdd), atol=1e-6)
    # and MuJoCo agrees along the same states (no armature, damping or contacts in rpr3)
    model = rpr3.mujoco_model()
    data = mujoco.MjData(model)
    for k in range(0, len(law.t), 7):
        data.qpos[:], data.qvel[:] = law.q[k], law.qd[k]
        mujoco.mj_forward(model, data)
        data.qacc[:] = law.qdd[k]
        mujoco.mj_inverse(model, data)
        np.testing.assert_allclose(law.tau[k], data.qfrc_inverse, atol=1e-5)


def test_minimum_time_is_no_slower_than_any_feasible_fixed_duration(rpr3, rpr3_zone):
    fastest_free = plan(rpr3, *PAIR_A, mode="free", objective="time", options=PlanOptions(transcription=TRANSCRIPTION))
    # the shortest straight line within the limits is a feasible free-mode motion
    naive_fastest = plan(rpr3, *PAIR_A, mode="naive", objective="energy",
                         options=PlanOptions(transcription=TRANSCRIPTION))
    assert fastest_free.duration_s <= naive_fastest.duration_s
    assert fastest_free.objective_value == pytest.approx(fastest_free.duration_s)
    fastest = plan(rpr3, *PAIR_A, zone=rpr3_zone, mode="inside", objective="time",
                   options=PlanOptions(transcription=TRANSCRIPTION))
    assert fastest_free.duration_s <= fastest.duration_s * (1 + 1e-6) <= DURATION_S  # T = 2 s is feasible
    # a fixed duration just above the minimum is feasible, one clearly below is not
    plan(rpr3, *PAIR_A, zone=rpr3_zone, mode="inside", objective="effort", duration_s=fastest.duration_s * 1.02,
         options=PlanOptions(transcription=TRANSCRIPTION))
    with pytest.raises(SolverError, match="IPOPT failed"):
        plan(rpr3, *PAIR_A, zone=rpr3_zone, mode="inside", objective="effort", duration_s=fastest.duration_s * 0.8,
             options=PlanOptions(transcription=TRANSCRIPTION))


def test_effort_optimal_has_the_lowest_effort_integral(rpr3, rpr3_zone, plans):
    effort = plan(rpr3, *PAIR_B, zone=rpr3_zone, mode="inside", objective="effort", duration_s=DURATION_S,
                  options=PlanOptions(transcription=TRANSCRIPTION))
    weights = 1 / Limits.for_robot(rpr3).effort ** 2

    def integral(result) -> float:  # ∫ τᵀWτ dt on the dense samples, independent of the NLP's quadrature
        return float(np.trapezoid((weights * result.dense.tau**2).sum(axis=1), result.dense.t))

    assert effort.objective_value == pytest.approx(integral(effort), rel=1e-3)
    assert integral(effort) <= integral(plans["B", "inside"])


def test_time_energy_trades_time_for_energy(rpr3, rpr3_zone):
    def weighing_energy(weight):
        return plan(rpr3, *PAIR_B, zone=rpr3_zone, mode="inside", objective="time_energy",
                    options=PlanOptions(objective_options=ObjectiveOptions(energy_weight=weight),
                                        transcription=TRANSCRIPTION))

    cheap, hasty = weighing_energy(0.1), weighing_energy(0.01)
    assert hasty.duration_s <= cheap.duration_s
    assert hasty.energy_J >= cheap.energy_J


def test_same_inputs_give_the_same_plan(rpr3, rpr3_zone, plans):
    again = plan(rpr3, *PAIR_A, zone=rpr3_zone, mode="inside", objective="energy", duration_s=DURATION_S,
                 options=PlanOptions(transcription=TRANSCRIPTION))
    first = plans["A", "inside"]
    np.testing.assert_array_equal(again.dense.q, first.dense.q)
    np.testing.assert_array_equal(again.time_law.tau, first.time_law.tau)
    assert again.iterations == first.iterations


def test_warm_start_from_a_plan_converges_faster_to_the_same_optimum(rpr3, rpr3_zone, plans):
    first = plans["B", "free"]
    warm = plan(rpr3, *PAIR_B, zone=rpr3_zone, mode="free", objective="energy", duration_s=DURATION_S,
                options=PlanOptions(transcription=TRANSCRIPTION, guess=first))
    assert warm.iterations < first.iterations
    assert warm.objective_value == pytest.approx(first.objective_value, rel=1e-3)


def test_endpoint_outside_the_zone_is_refused_or_projected(rpr3, rpr3_zone):
    outside = np.array([0.5, 0.3, 0.6])
    assert not rpr3_zone.contains(outside)
    with pytest.raises(InputError, match=r"not inside the zone .*start \[0\.5, 0\.3, 0\.6\]: g = .*outside it; "
                                         r"move .*project_endpoints") as refused:
        plan(rpr3, outside, PAIR_A[1], zone=rpr3_zone, mode="inside", duration_s=DURATION_S,
             options=PlanOptions(transcription=TRANSCRIPTION))
    assert "goal" not in str(refused.value)  # the goal is inside: only the start is reported
    with pytest.raises(InputError, match=r"start .*outside it; goal .*outside it"):
        plan(rpr3, outside, np.array([0.6, 0.3, 0.5]), zone=rpr3_zone, mode="inside", duration_s=DURATION_S,
             options=PlanOptions(transcription=TRANSCRIPTION))
    projected = plan(rpr3, outside, PAIR_A[1], zone=rpr3_zone, mode="inside", duration_s=DURATION_S,
                     options=PlanOptions(transcription=TRANSCRIPTION,
                                         zone_options=ZoneModeOptions(project_endpoints=True)))
    assert rpr3_zone.contains(projected.start) and projected.start[0] == pytest.approx(outside[0], abs=1e-8)
    assert "start projected into the zone" in projected.notes[0]
    np.testing.assert_array_equal(projected.goal, PAIR_A[1])


@pytest.mark.parametrize("start, message", [
    (np.array([0.5, 0.7, 0.0]), "outside the joint box: q2 = 0.7"),
    (np.array([0.5, np.nan, 0.0]), "NaN"),
    (np.array([0.5, 0.0]), "must have 3 values"),
])
def test_bad_configurations_are_refused(rpr3, rpr3_zone, start, message):
    with pytest.raises(InputError, match=message):
        plan(rpr3, start, PAIR_A[1], zone=rpr3_zone, mode="free", duration_s=DURATION_S)


@pytest.mark.parametrize("options, message", [
    ({"mode": "inside"}, "needs a zone"),
    ({"mode": "free", "objective": "energy", "duration_s": None}, "needs a fixed duration"),
    ({"mode": "free", "objective": "time"}, "drop duration_s"),
    ({"mode": "sideways"}, "not one of"),
    ({"mode": "free", "duration_s": -1.0}, "positive"),
])
def test_bad_options_are_refused(rpr3, options, message):
    kwargs = {"duration_s": DURATION_S, **options}
    with pytest.raises(InputError, match=message):
        plan(rpr3, *PAIR_A, **kwargs)


@pytest.mark.parametrize("make, message", [
    (lambda: TranscriptionOptions(intervals=1), "intervals = 1 must be an integer ≥ 2"),
    (lambda: TranscriptionOptions(intervals=2.5), "must be an integer"),
    (lambda: TranscriptionOptions(dense_per_interval=0), "dense_per_interval = 0"),
    (lambda: ZoneModeOptions(exit_fraction=0.6), r"exit_fraction 0.6 must be in \(0, 0.5\]"),
    (lambda: ZoneModeOptions(margin=-1e-3), "zone margin -0.001"),
    (lambda: ZoneModeOptions(outside_penalty=0.0), "outside penalty 0.0"),
])
def test_bad_option_values_are_refused_when_the_options_are_made(make, message):
    with pytest.raises(InputError, match=message):
        make()


def test_limits_that_make_the_problem_infeasible_raise_solver_error(rpr3):
    """q3 must hold the point mass against gravity (m3·g·l3 = 4.9 N·m at q3 = 0) but may only give 2."""
    weak = Limits.for_robot(rpr3, effort=np.array([20.0, 50.0, 2.0]))
    message = r"IPOPT failed \(\w+\).*most violated constraint group.*effort of q3"
    with pytest.raises(SolverError, match=message) as failed:
        plan(rpr3, *PAIR_A, mode="free", duration_s=DURATION_S,
             options=PlanOptions(transcription=TRANSCRIPTION, limits=weak))
    error = failed.value  # the report as data, for studies that keep it
    assert error.solver == "ipopt" and error.status in str(error) and error.status != "Solve_Succeeded"
    assert error.iterations > 0 and f"after {error.iterations} iterations" in str(error)
    assert f"most violated constraint group: {error.violated} " in str(error)
    with pytest.raises(SolverError, match="violates effort"):
        plan(rpr3, *PAIR_A, mode="naive", duration_s=DURATION_S,
             options=PlanOptions(transcription=TRANSCRIPTION, limits=weak))


def test_disconnected_zone_parts_are_told_apart_and_refused_for_inside_plans(planar2r, planar2r_zone):
    """planar2r's union zone is a set of bands in the elbow angle: a motion inside cannot cross
    from one band to another, and the planner says so before solving."""
    zone = planar2r_zone
    low_band, high_band = np.array([0.0, -2.0]), np.array([0.0, 2.0])
    assert zone.contains(low_band) and zone.contains(high_band)
    assert zone.part(low_band) != zone.part(high_band)
    moved = zone.nearest_in_part(zone.part(low_band), np.array([1.0, 2.0]))
    assert moved[0] == 1.0 and zone.part(moved) == zone.part(low_band)
    with pytest.raises(InputError, match="different connected parts of the zone"):
        plan(planar2r, low_band, high_band, zone=zone, mode="inside", duration_s=2.0,
             options=PlanOptions(transcription=TranscriptionOptions(intervals=10)))


def test_an_arm_with_friction_plans_within_the_exact_effort_limits(passive3):
    """passive3 (rpr3 with armature, damping, springs, friction loss): the NLP models friction
    smoothly and keeps each effort a friction loss below its limit, so its own checks pass and
    its motion keeps the limits with the exact Coulomb friction too (near rest, where
    energy-optimal motions put their largest efforts, the two differ by up to F)."""
    start, goal = np.array([0.5, -0.3, -1.0]), np.array([2.5, 0.3, 1.0])
    result = plan(passive3, start, goal, mode="free", objective="energy", duration_s=DURATION_S,
                  options=PlanOptions(transcription=TRANSCRIPTION))
    assert result.solver_status == "Solve_Succeeded" and result.violations["dynamics"] <= 1e-6
    limit, friction = Limits.for_robot(passive3).effort[0], passive3.dynamics.frictionloss[0]
    # At the limit less F, or below it by what the polish lowered it for τ's bulge between points.
    peak = np.abs(result.time_law.tau[:, 0]).max()
    assert (limit - friction) * (1 - 1e-4) <= peak <= (limit - friction) * (1 + 1e-8)
    np.testing.assert_array_equal(result.dense.tau, passive3.dynamics.inverse(result.dense.q, result.dense.qd,
                                                                              result.dense.qdd))
    law = plan_law(passive3, result, "nlp")  # checked as it is made: the limits hold with the exact τ
    assert np.abs(law.tau[:, 0]).max() <= limit * (1 + 1e-6)
