"""Ruckig motion laws: jerk and every limit held, the path followed within its tolerance."""

from __future__ import annotations

import numpy as np
import pytest

from tests.laws.ellipse_zone import CURVED, EllipseZone
from zonetraj.errors import InputError, SolverError
from zonetraj.laws import ruckig_law, toppra_law
from zonetraj.laws.interpolation import interpolate_path
from zonetraj.laws.jerk_limited import reference_limits, smoothest_path
from zonetraj.model import Limits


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
    assert ruckig_curved.info["max_deviation"] <= 1e-3  # the default tolerance (laws.md)
    assert ruckig_curved.duration_s > toppra_law(rpr3, CURVED, limits).duration_s


def test_ruckig_slows_down_until_efforts_fit(rpr3, limits):
    messages = []
    law = ruckig_law(rpr3, np.linspace([0.5, -0.3, -1.0], [2.5, 0.3, 1.0], 5), limits, progress=messages.append)
    assert law.info["attempts"] == len(messages) + 1 > 1
    assert "FAIL effort limits" in messages[0]  # at full speed the follower's accelerations overload an actuator
    assert law.check(rpr3, limits).ok


def test_ruckig_deviation_tolerance_fails_when_unreachable(rpr3, limits):
    with pytest.raises(SolverError, match=r"deviation from the path .* > tolerance 1e-12"):
        ruckig_law(rpr3, CURVED, limits, deviation_tolerance=1e-12)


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
