"""The B-spline motion: its basis, derivative control points and convex-hull bounds, the fit of
a rest-to-rest motion, and its quadrature."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline

from zonetraj.planning import BSplineMotion, straight_line, straight_line_knots
from zonetraj.planning.bspline import basis_matrix, clamped_knots, derivative_matrix

RNG = np.random.default_rng(11)


@pytest.mark.parametrize("count, degree", [(8, 3), (20, 3), (12, 4)])
def test_the_basis_is_a_nonnegative_partition_of_unity(count, degree):
    u = np.linspace(0, 1, 1001)
    basis = basis_matrix(clamped_knots(count, degree), degree, u)
    assert basis.shape == (1001, count) and basis.min() >= -1e-15
    np.testing.assert_allclose(basis.sum(axis=1), 1.0, atol=1e-14)


@pytest.mark.parametrize("degree", [3, 4])
def test_derivative_control_points_give_the_derivative_spline(degree):
    knots = clamped_knots(15, degree)
    control = RNG.normal(size=(15, 2))
    u = np.linspace(0, 1, 501)
    derivative = BSpline(knots[1:-1], derivative_matrix(knots, degree) @ control, degree - 1)(u)
    np.testing.assert_allclose(derivative, BSpline(knots, control, degree)(u, 1), atol=1e-11)


def test_bounds_on_the_derivative_control_points_hold_over_the_whole_motion():
    for _ in range(50):
        motion = BSplineMotion(2.5, 3, RNG.normal(size=(12, 3)))
        knots = motion.knots
        velocity = derivative_matrix(knots, 3) @ motion.control_points / motion.duration_s
        acceleration = derivative_matrix(knots[1:-1], 2) @ derivative_matrix(knots, 3) @ motion.control_points
        _, _, qd, qdd = motion.evaluate(np.linspace(0, motion.duration_s, 20001))
        assert np.all(np.abs(qd) <= np.abs(velocity).max(axis=0) + 1e-12)
        assert np.all(np.abs(qdd) <= np.abs(acceleration / motion.duration_s**2).max(axis=0) + 1e-12)


def test_the_straight_line_is_held_exactly_and_at_rest():
    start, goal, T = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]), 1.7
    motion = straight_line(start, goal, T, "bspline", 9)
    exact = straight_line_knots(start, goal, T, 9)
    t = np.linspace(0, T, 777)
    for ours, theirs in zip(motion.evaluate(t)[1:], exact.evaluate(t)[1:]):
        np.testing.assert_allclose(ours, theirs, atol=1e-12)
    np.testing.assert_array_equal(motion.control_points[[0, 1]], [start, start])
    np.testing.assert_array_equal(motion.control_points[[-2, -1]], [goal, goal])


def test_the_quadrature_integrates_each_span_by_simpsons_rule():
    """Exact for a cubic spline's values (a cubic on each span), so ∫q dt equals scipy's integral."""
    motion = BSplineMotion(3.0, 3, RNG.normal(size=(10, 2)))
    fractions, weights = motion.quadrature()
    assert len(fractions) == 2 * motion.intervals + 1 and weights.sum() == pytest.approx(1.0)
    _, q, _, _ = motion.evaluate(fractions * motion.duration_s)
    exact = BSpline(motion.knots, motion.control_points, 3).integrate(0, 1) * motion.duration_s
    np.testing.assert_allclose(motion.duration_s * weights @ q, exact, rtol=1e-12)
