"""TOPPRA and Ruckig motion laws: limits, time-optimality, following the path, errors."""

from __future__ import annotations

import numpy as np
import pytest
import toppra
from scipy.interpolate import CubicSpline

from ellipse_zone import EllipseZone
from zonetraj.errors import InputError, SolverError
from zonetraj.interpolation import MIN_SPACING_FRACTION, interpolate_path
from zonetraj.limits import Limits
from zonetraj.motion import RANGE_ATOL, MotionLaw
from zonetraj.timing import (DEFAULT_DEVIATION_TOLERANCE, BatchedJointTorqueConstraint, reference_limits, ruckig_law,
                             smoothest_path, toppra_law, toppra_timing)

S = np.linspace(0, 1, 30)
CURVED = np.column_stack([0.5 + 2 * S, 0.2 * np.sin(np.pi * S), 1.0 * np.cos(np.pi * S)])  # inside EllipseZone()
STRAIGHT = np.linspace([0.5, -0.2, -1.0], [2.5, 0.2, 1.0], 4)


def limit_ratios(law, limits):
    """(N,) the largest of |q̇|/v, |q̈|/a, |τ|/effort over the joints at each sample."""
    return np.column_stack([np.abs(law.qd) / limits.velocity, np.abs(law.qdd) / limits.acceleration,
                            np.abs(law.tau) / limits.effort]).max(axis=1)


@pytest.fixture(scope="module")
def limits(rpr3):
    return Limits.for_robot(rpr3)


# ------------------------------------------------------------------------------ interpolation
def edge_path():
    """q2 runs along its upper bound 0.5 while q3 swings: a spline through it bulges past 0.5."""
    s = np.linspace(0, 1, 9)
    q2 = np.minimum(0.5, 0.2 + 1.2 * s)
    return np.column_stack([1 + s, q2, 1.2 * np.sin(3 * s)])


def test_plain_spline_overshoots_but_refined_path_stays_in_the_ranges(rpr3):
    path = edge_path()
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    fine = np.linspace(0, s[-1], 20001)
    assert CubicSpline(s, path)(fine)[:, 1].max() > 0.5 + 1e-3  # the problem is real
    joint_path = interpolate_path(rpr3, path)
    assert joint_path.inserted > 0
    q = joint_path(np.linspace(0, joint_path.length, 200001))
    assert q[:, 1].max() <= 0.5 + RANGE_ATOL
    assert np.allclose(joint_path(joint_path.s_knots[[0, -1]]), path[[0, -1]])


def test_refinement_keeps_a_curved_path_inside_a_zone(rpr3):
    zone = EllipseZone()
    theta = np.linspace(-1.2, 1.2, 5)  # five waypoints just inside the ellipse's edge
    path = np.column_stack([1 + 0.3 * theta, 0.2985 * np.cos(theta), 1.4925 * np.sin(theta)])
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    assert not zone.contains(CubicSpline(s, path)(np.linspace(0, s[-1], 20001))).all()  # the problem is real
    joint_path = interpolate_path(rpr3, path, zone)
    assert joint_path.inserted > 0
    assert zone.contains(joint_path(np.linspace(0, joint_path.length, 100001))).all()


@pytest.mark.parametrize("path, zone, message", [
    (np.array([[0.5, 0.0, 0.0], [1.0, 0.7, 0.0]]), None, "waypoint 1 .* outside the range of joint 2"),
    (np.array([[0.5, 0.0, 0.0], [1.0, 0.35, 0.0]]), EllipseZone(), "waypoint 1 .* outside the zone"),
    (np.array([[1.0, 0.0, -1.2], [1.0, 0.0, 1.2]]), EllipseZone(centre=(0.0, 0.0), radii=(0.3, 1.3)), None),
    (np.array([[1.0, 0.15, -1.0], [1.0, -0.15, 1.0]]),
     type("Annulus", (EllipseZone,), {"contains": lambda self, q: np.abs(self.g(q) + 0.25) <= 0.25})(),
     "straight segment between knots 0 and 1 .* leaves the zone"),
    (np.array([[1.0, 0.0, 0.0]] * 3), None, "all the same configuration"),
    (np.zeros((4, 2)), None, r"\(K, n\) array"),
])
def test_bad_paths_are_rejected_with_the_place(rpr3, path, zone, message):
    if message is None:  # a straight segment inside a convex zone needs no refinement
        assert interpolate_path(rpr3, path, zone).inserted == 0
        return
    with pytest.raises(InputError, match=message):
        interpolate_path(rpr3, path, zone)


def test_dense_waypoints_are_thinned_and_the_path_still_passes_near_them(rpr3):
    s = np.linspace(0, 1, 5001) ** 3  # clustered at the start, like a planner's rest-to-rest samples
    dense = np.column_stack([0.5 + 2 * s, 0.2 * np.sin(np.pi * s), np.cos(np.pi * s)])
    joint_path = interpolate_path(rpr3, dense)
    assert len(joint_path.knots) <= 1 / MIN_SPACING_FRACTION + 2
    assert np.min(np.diff(joint_path.s_knots)) >= MIN_SPACING_FRACTION * joint_path.length * 0.999
    assert np.array_equal(joint_path.knots[[0, -1]], dense[[0, -1]])
    assert 0 < joint_path.waypoint_distance(dense) < 1e-3
    assert interpolate_path(rpr3, CURVED).waypoint_distance(CURVED) < 1e-12  # nothing dropped: through every one


def test_deviation_matches_brute_force_distance(rpr3):
    joint_path = interpolate_path(rpr3, CURVED)
    rng = np.random.default_rng(0)
    points = joint_path(rng.uniform(0, joint_path.length, 50)) + rng.normal(0, 0.05, (50, 3))
    dense = joint_path(np.linspace(0, joint_path.length, 400001))
    brute = np.array([np.linalg.norm(dense - p, axis=1).min() for p in points])
    assert np.allclose(joint_path.deviation(points), brute, atol=1e-5)


# ------------------------------------------------------------------------------ TOPPRA
def test_batched_torque_constraint_equals_toppras_per_point_one(rpr3, limits):
    spline = interpolate_path(rpr3, CURVED).spline
    grid = np.linspace(0, spline.path_interval[1], 50)
    tau_lim = np.column_stack([-limits.effort, limits.effort])
    reference = toppra.constraint.JointTorqueConstraint(
        rpr3.dynamics.inverse, tau_lim, np.zeros(3),
        discretization_scheme=toppra.constraint.DiscretizationType.Interpolation)
    ours = BatchedJointTorqueConstraint(rpr3.dynamics.inverse, tau_lim)
    for a, b in zip(ours.compute_constraint_params(spline, grid), reference.compute_constraint_params(spline, grid)):
        if a is None:
            assert b is None
        else:
            assert np.allclose(a, b, rtol=1e-12, atol=1e-12)


def test_toppra_matches_the_closed_form_trapezoid_on_a_one_joint_move(rpr3):
    limits = Limits.for_robot(rpr3, effort=np.inf)
    path = np.array([[0.5, 0.1, 0.3], [2.5, 0.1, 0.3]])
    law = toppra_law(rpr3, path, limits, gridpoints=1000, margin=0.01)
    v, a = 0.99 * limits.velocity[0], 0.99 * limits.acceleration[0]
    distance = 2.0
    assert distance > v ** 2 / a  # the velocity limit is reached: a trapezoid
    assert law.info["unrounded_duration"] == pytest.approx(distance / v + v / a, rel=2e-3)
    assert law.duration == pytest.approx(np.ceil(law.info["unrounded_duration"] / 1e-3) * 1e-3, abs=1e-12)


@pytest.mark.parametrize("path", [STRAIGHT, CURVED], ids=["straight", "curved"])
def test_toppra_law_respects_every_limit_and_rides_one_almost_always(rpr3, limits, path):
    law = toppra_law(rpr3, path, limits, zone=EllipseZone(), gridpoints=800)
    report = law.check(rpr3, limits, EllipseZone())
    assert report.ok, report.summary()
    ratios = limit_ratios(law, limits)
    assert ratios.max() <= 1.0
    assert np.mean(ratios >= 0.97) >= 0.95  # time-optimal: some limit is active at almost every instant


def test_toppra_grid_is_doubled_until_the_law_keeps_the_limits(rpr3, limits):
    swinging = np.array([[0.5, -0.3, -1.0], [1.2, 0.3, 0.8], [1.8, -0.2, -0.5], [2.5, 0.3, 1.0]])
    coarse = toppra_timing(rpr3, interpolate_path(rpr3, swinging), limits, gridpoints=3, margin=0.0)
    assert len(coarse.s) == 7  # the grid rule: 2 points per knot interval
    overshoot = MotionLaw.from_samples(rpr3, *coarse.sample(1e-3), method="toppra").check(rpr3, limits)
    assert not overshoot["velocity limits"].ok  # between 7 gridpoints TOPPRA overshoots (by ~20 %)
    law = toppra_law(rpr3, swinging, limits, gridpoints=3, margin=0.0)
    assert law.info["gridpoints"] in {7 * 2 ** k for k in range(1, 10)}
    assert law.check(rpr3, limits).ok


@pytest.mark.parametrize("path", [CURVED, np.linspace([0.5, -0.45, 0.0], [2.5, 0.45, 0.0], 5)],
                         ids=["curved", "q3 still"])  # q3 still: toppra's own LP divides by zero here
def test_toppra_names_the_effort_limit_gravity_breaks(rpr3, path):
    weak = Limits.for_robot(rpr3, effort=[20.0, 50.0, 1.0])
    static = rpr3.dynamics.inverse(path[0], np.zeros(3), np.zeros(3))[2]
    with pytest.raises(SolverError, match=rf"effort limit of joint 3 \(1\) is below the static \(gravity\) "
                                          rf"effort {abs(static):.4g} at s = 0 of"):
        toppra_law(rpr3, path, weak)


def test_toppra_is_deterministic(rpr3, limits):
    first, second = (toppra_law(rpr3, CURVED, limits) for _ in range(2))
    assert np.array_equal(first.q, second.q) and np.array_equal(first.tau, second.tau)


@pytest.mark.parametrize("dt", [0.0, -1e-3, 0.5, np.nan])
def test_bad_sample_period_is_rejected(rpr3, limits, dt):
    with pytest.raises(InputError, match="sample period"):
        toppra_law(rpr3, CURVED, limits, dt=dt)


# ------------------------------------------------------------------------------ Ruckig
@pytest.fixture(scope="module")
def ruckig_curved(rpr3, limits):
    return ruckig_law(rpr3, CURVED, limits, zone=EllipseZone())


def test_ruckig_law_respects_jerk_and_all_limits_and_stays_in_the_zone(rpr3, limits, ruckig_curved):
    report = ruckig_curved.check(rpr3, limits, EllipseZone())
    assert "jerk limits" in [f.name for f in report.findings]
    assert report.ok, report.summary()
    assert np.all(np.abs(ruckig_curved.jerk).max(axis=0) >= 0.8 * limits.jerk)  # jerk-limited, not slack


def test_ruckig_law_starts_and_ends_at_rest_on_the_path_ends(ruckig_curved):
    for k, end in ((0, CURVED[0]), (-1, CURVED[-1])):
        assert np.allclose(ruckig_curved.q[k], end, atol=1e-9)
        assert np.abs(ruckig_curved.qd[k]).max() < 1e-9 and np.abs(ruckig_curved.qdd[k]).max() < 1e-9


def test_ruckig_reports_its_true_deviation_and_is_slower_than_toppra(rpr3, limits, ruckig_curved):
    joint_path = interpolate_path(rpr3, CURVED, EllipseZone())
    assert ruckig_curved.info["max_deviation"] == pytest.approx(joint_path.deviation(ruckig_curved.q).max())
    assert ruckig_curved.info["max_deviation"] <= DEFAULT_DEVIATION_TOLERANCE
    assert ruckig_curved.duration > toppra_law(rpr3, CURVED, limits).duration


def test_ruckig_slows_down_until_efforts_fit(rpr3, limits):
    messages = []
    law = ruckig_law(rpr3, np.linspace([0.5, -0.3, -1.0], [2.5, 0.3, 1.0], 5), limits, progress=messages.append)
    assert law.info["attempts"] == len(messages) + 1 > 1
    assert "FAIL effort limits" in messages[0]  # at full speed the follower's accelerations overload an actuator
    assert law.check(rpr3, limits).ok


def test_ruckig_deviation_tolerance_fails_when_unreachable(rpr3, limits):
    with pytest.raises(SolverError, match="deviation from the path .* > tolerance 1e-12"):
        ruckig_law(rpr3, CURVED, limits, tolerance=1e-12)


def test_reference_limits_leave_room_for_ruckigs_target_condition(limits):
    for speed in (1.0, 0.5):
        ref = reference_limits(limits, speed)
        assert np.all(ref.velocity + ref.acceleration ** 2 / (2 * limits.jerk) <= limits.velocity)
        assert np.all(ref.acceleration <= speed ** 2 * limits.acceleration)


def test_ruckig_needs_finite_kinematic_limits(rpr3, limits):
    with pytest.raises(InputError, match="finite jerk limits"):
        ruckig_law(rpr3, CURVED, Limits.for_robot(rpr3, jerk=np.inf))


def test_smoothest_path_stays_within_its_budget_and_lowers_the_third_derivative(rpr3):
    s = np.linspace(0, 1, 2001) ** 2
    dense = np.column_stack([0.5 + 2 * s, 0.2 * np.sin(np.pi * s), np.cos(np.pi * s)])
    dense += 3e-5 * np.sin(4000 * s)[:, None]  # a ripple far inside the budget: harmless to TOPPRA, costly in jerk
    faithful = interpolate_path(rpr3, dense, EllipseZone())
    smooth = smoothest_path(rpr3, dense, EllipseZone(), faithful, budget=5e-4)
    assert len(smooth.knots) < len(faithful.knots)
    dense_smooth = smooth(np.linspace(0, smooth.length, 20001))
    assert faithful.deviation(dense_smooth).max() <= 5e-4 * 1.01
    assert EllipseZone().contains(dense_smooth).all()
    third = lambda path: np.abs(path.spline.cspl.c[0]).max()
    assert third(smooth) < 0.5 * third(faithful)
    assert smoothest_path(rpr3, dense, None, faithful, budget=0.0) is faithful


def test_both_laws_work_on_every_test_arm(arm):
    limits = Limits.for_robot(arm)
    low, high = arm.bounds[:, 0], arm.bounds[:, 1]
    middle, span = (low + high) / 2, np.minimum(high - low, 2.0)
    path = np.linspace(middle - 0.2 * span, middle + 0.2 * span, 4)
    path[1:-1, 0] += 0.05 * span[0]  # a bend, so the path is not a straight line
    for law in (toppra_law(arm, path, limits), ruckig_law(arm, path, limits)):
        report = law.check(arm, limits)
        assert report.ok, report.summary()
        assert law.q.shape[1] == arm.n and np.allclose(law.q[[0, -1]], path[[0, -1]], atol=1e-9)


def test_toppra_failure_reports_its_status_and_where_it_broke(rpr3, limits, monkeypatch):
    from toppra.algorithm import ParameterizationReturnCode

    def broken(self, sd_start, sd_end, return_data=False):
        controllable = np.zeros((self._N + 1, 2))
        controllable[:6] = np.nan  # the backward pass lost every velocity at gridpoint 5
        self.problem_data.return_code = ParameterizationReturnCode.FailUncontrollable
        return None, None, None, controllable

    monkeypatch.setattr(toppra.algorithm.TOPPRA, "compute_parameterization", broken)
    joint_path = interpolate_path(rpr3, CURVED)
    grid = np.linspace(0, joint_path.length, 100)
    with pytest.raises(SolverError, match=rf"status FailUncontrollable: no path speed at s = {grid[5]:.4g} of "
                                          r".* under the velocity \+ acceleration \+ effort limits"):
        toppra_law(rpr3, CURVED, limits)
