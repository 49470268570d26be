"""The Hermite–Simpson motion: exact integrals of a piecewise-quadratic q̈, and Bernstein bounds."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from zonetraj.planning import hermite_simpson


def test_basis_integrates_the_quadratic_acceleration_exactly():
    rng = np.random.default_rng(1)
    h = 0.37
    a = Polynomial(rng.normal(size=3))  # q̈(t) on [0, h]
    q0, v0 = rng.normal(size=2)
    velocity = a.integ(1, k=[v0])
    position = velocity.integ(1, k=[q0])
    data = np.array([q0, h * v0, h**2 * a(0), h**2 * a(h / 2), h**2 * a(h)])
    s = np.linspace(0, 1, 11)
    for r, exact in enumerate((position, velocity, a)):
        np.testing.assert_allclose(hermite_simpson.basis(s, r) @ data / h**r, exact(s * h), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_bernstein_coefficients_bound_the_whole_interval(derivative):
    rng = np.random.default_rng(derivative)
    s = np.linspace(0, 1, 2001)
    for _ in range(200):
        data = rng.normal(size=5)
        values = hermite_simpson.basis(s, derivative) @ data
        coefficients = hermite_simpson.bernstein(derivative) @ data
        assert values.min() >= coefficients.min() - 1e-12
        assert values.max() <= coefficients.max() + 1e-12
        np.testing.assert_allclose(coefficients[[0, -1]], values[[0, -1]], atol=1e-12)


def test_sample_and_evaluate_agree_at_the_knots():
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.normal(size=(3, 6, 2))
    qdd_mid = rng.normal(size=(5, 2))
    t, sq, sqd, sqdd = hermite_simpson.sample(q, qd, qdd, qdd_mid, 2.5, 4)
    assert t.shape == (21,) and sq.shape == (21, 2)
    np.testing.assert_allclose(sqdd[::4], qdd, atol=1e-12)  # q̈ at every knot is the knot's own
    np.testing.assert_allclose(sqdd[2::4], qdd_mid, atol=1e-12)
    np.testing.assert_allclose(sq[0], q[0])
    np.testing.assert_allclose(sqd[0], qd[0])
