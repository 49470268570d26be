"""Newton's method on a box: convergence, quadratic rate, safeguards, classification."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.zones import find_element, list_elements
from zonetraj.zones._derivatives import ElementDerivatives
from zonetraj.zones._newton import (
    CONVERGED,
    DEGENERATE,
    LEFT_BOX,
    MAXIMUM,
    MINIMUM,
    NOT_CONVERGED,
    SADDLE,
    STALLED,
    box_extremum,
    classify,
    stationary_points,
)

LOWER, UPPER = np.array([-1.0, -1.0]), np.array([1.0, 1.0])


def quadratic(a: float, b: float, center=(0.3, -0.2)):
    """f = a (x − cx)² + b (y − cy)² with its gradient and Hessian, batched."""
    c = np.array(center)

    def evaluate(x):
        d = x - c
        f = a * d[:, 0] ** 2 + b * d[:, 1] ** 2
        grad = np.stack([2 * a * d[:, 0], 2 * b * d[:, 1]], axis=1)
        hess = np.tile(np.diag([2 * a, 2 * b]), (len(x), 1, 1))
        return f, grad, hess
    return evaluate


def smooth_bowl(x):
    """f = cosh(x) + cosh(2y) + x y /2: a nondegenerate minimum at 0, Hessian varying (not quadratic)."""
    f = np.cosh(x[:, 0]) + np.cosh(2 * x[:, 1]) + 0.5 * x[:, 0] * x[:, 1]
    grad = np.stack([np.sinh(x[:, 0]) + 0.5 * x[:, 1], 2 * np.sinh(2 * x[:, 1]) + 0.5 * x[:, 0]], axis=1)
    hess = np.zeros((len(x), 2, 2))
    hess[:, 0, 0] = np.cosh(x[:, 0])
    hess[:, 1, 1] = 4 * np.cosh(2 * x[:, 1])
    hess[:, 0, 1] = hess[:, 1, 0] = 0.5
    return f, grad, hess


@pytest.mark.parametrize(("a", "b", "kind"), [(1, 2, MINIMUM), (-1, -3, MAXIMUM), (1, -1, SADDLE)])
def test_stationary_point_of_a_quadratic_is_found_and_classified(a, b, kind):
    run = stationary_points(quadratic(a, b), np.array([[0.9, 0.9], [-0.5, 0.1]]), LOWER, UPPER, scale=1.0)
    assert (run.status == CONVERGED).all()
    np.testing.assert_allclose(run.x, [[0.3, -0.2]] * 2, atol=1e-12)
    _, _, hess = quadratic(a, b)(run.x[:1])
    assert classify(np.linalg.eigvalsh(hess[0])) == kind


@pytest.mark.parametrize(("eigenvalues", "kind"), [
    ([1e-3, 5.0], MINIMUM), ([-2.0, -1e-4], MAXIMUM), ([-1.0, 3.0], SADDLE), ([0.0, 2.0], DEGENERATE),
    ([-1.0, 1e-12], DEGENERATE), ([0.0, 0.0], DEGENERATE), ([-1e-12, 1.0, 2.0], DEGENERATE), ([-1.0, 0.0, 1.0], SADDLE),
])
def test_classification_by_hessian_eigenvalues(eigenvalues, kind):
    assert classify(np.array(eigenvalues)) == kind


def test_classification_of_functions_with_known_extrema():
    """x⁴ + y² has a degenerate minimum (zero curvature in x) at 0: classified degenerate, not minimum."""
    def quartic(x):
        f = x[:, 0] ** 4 + x[:, 1] ** 2
        grad = np.stack([4 * x[:, 0] ** 3, 2 * x[:, 1]], axis=1)
        hess = np.zeros((len(x), 2, 2))
        hess[:, 0, 0] = 12 * x[:, 0] ** 2
        hess[:, 1, 1] = 2
        return f, grad, hess
    _, _, hess = quartic(np.zeros((1, 2)))
    assert classify(np.linalg.eigvalsh(hess[0])) == DEGENERATE
    _, _, hess = smooth_bowl(np.zeros((1, 2)))
    assert classify(np.linalg.eigvalsh(hess[0])) == MINIMUM


def _errors(run, solution):
    path = run.history[:, 0, :]
    path = path[~np.isnan(path).any(axis=1)]
    return np.abs(path - solution).max(axis=1)


def test_newton_converges_quadratically_near_a_nondegenerate_minimum():
    run = stationary_points(smooth_bowl, np.array([[0.7, -0.6]]), LOWER, UPPER, scale=1.0, record=True)
    assert run.status[0] == CONVERGED
    errors = _errors(run, np.zeros(2))
    errors = errors[errors > 1e-14]
    assert len(errors) >= 4
    ratios = errors[1:] / errors[:-1] ** 2  # e_{k+1} / e_k² bounded ⇔ quadratic convergence
    assert ratios.max() < 5.0, ratios
    linear = errors[1:] / errors[:-1]
    assert linear[-1] < 1e-3, linear  # the last step gains many digits, unlike linear convergence


def test_newton_converges_quadratically_to_an_rpr3_maximum(rpr3):
    """m23 = −m3 l3 sin q3 has a nondegenerate maximum at q3 = −π/2."""
    dyn = rpr3.dynamics
    elements = [e for e in list_elements(dyn) if not e.constant]
    batch = ElementDerivatives(dyn, elements)
    index = elements.index(find_element(elements, "m23"))

    def reduced(x):
        q = np.column_stack([np.zeros(len(x)), np.zeros(len(x)), x])
        value, grad, hess = batch.evaluate(index, q)
        return value, grad[:, 2:], hess[:, 2:, 2:]
    bounds = rpr3.bounds[2:]
    run = stationary_points(reduced, np.array([[-0.9]]), bounds[:, 0], bounds[:, 1], scale=0.5, record=True)
    assert run.status[0] == CONVERGED
    errors = _errors(run, np.array([-np.pi / 2]))
    errors = errors[errors > 1e-14]
    assert len(errors) >= 4
    assert (errors[1:] / errors[:-1] ** 2).max() < 1.0
    _, _, hess = reduced(run.x)
    assert classify(np.linalg.eigvalsh(hess[0])) == MAXIMUM


def test_newton_converges_quadratically_on_an_rpr3_element(rpr3):
    """m11's stationary point (q2, q3) = (−l2/2, 0) = (−0.25, 0): a nondegenerate saddle."""
    dyn = rpr3.dynamics
    elements = [e for e in list_elements(dyn) if not e.constant]
    m11 = find_element(elements, "m11")
    batch = ElementDerivatives(dyn, elements)

    def reduced(x):
        q = np.column_stack([np.zeros(len(x)), x])
        value, grad, hess = batch.evaluate(elements.index(m11), q)
        return value, grad[:, 1:], hess[:, 1:, 1:]
    bounds = rpr3.bounds[1:]
    run = stationary_points(reduced, np.array([[-0.1, 0.5]]), bounds[:, 0], bounds[:, 1], scale=1.0, record=True)
    assert run.status[0] == CONVERGED
    np.testing.assert_allclose(run.x[0], [-0.25, 0.0], atol=1e-12)
    errors = _errors(run, np.array([-0.25, 0.0]))
    errors = errors[(errors > 1e-13) & (errors < 0.1)]
    assert len(errors) >= 3
    assert (errors[1:] / errors[:-1] ** 2).max() < 10.0
    _, _, hess = reduced(run.x)
    assert classify(np.linalg.eigvalsh(hess[0])) == SADDLE


def test_safeguards_report_their_status():
    # A start whose Newton step leaves the box: the stationary point (3, 3) is outside.
    outside = stationary_points(quadratic(1, 1, center=(3.0, 3.0)), np.array([[0.0, 0.0]]), LOWER, UPPER, scale=1.0)
    assert outside.status[0] == LEFT_BOX
    # A linear function has no stationary point: its zero Hessian stalls the iteration.
    def linear(x):
        return x[:, 0] + 2 * x[:, 1], np.tile([1.0, 2.0], (len(x), 1)), np.zeros((len(x), 2, 2))
    assert stationary_points(linear, np.array([[0.1, 0.2]]), LOWER, UPPER, scale=1.0).status[0] == STALLED
    # Too few iterations: reported, not returned as a result.
    short = stationary_points(smooth_bowl, np.array([[0.9, 0.9]]), LOWER, UPPER, scale=1.0, max_iterations=1)
    assert short.status[0] == NOT_CONVERGED and not short.converged[0]


def test_steps_are_limited_to_a_fraction_of_the_box():
    # f = (x − 0.3)² + ε y²: the Newton step in y from y = 0.9 is exact but the whole step is
    # capped at a quarter of the range per iteration.
    run = stationary_points(quadratic(1.0, 1e-6), np.array([[0.9, 0.9]]), LOWER, UPPER, scale=1.0, record=True)
    steps = np.abs(np.diff(run.history[:, 0, :], axis=0))
    steps = steps[~np.isnan(steps).any(axis=1)]
    assert (steps <= 0.25 * (UPPER - LOWER) + 1e-15).all()
    assert run.status[0] == CONVERGED


@pytest.mark.parametrize(("maximize", "expected"), [(False, [1.0, -0.2]), (True, [-1.0, 1.0])])
def test_box_extremum_lands_on_faces_and_corners(maximize, expected):
    """f = (x − 2)² + (y + 0.2)²: minimum on the face x = 1, maximum at the corner (−1, 1)."""
    starts = np.array([[0.0, 0.0], [0.5, -0.9], [-0.9, 0.9]])
    run = box_extremum(quadratic(1, 1, center=(2.0, -0.2)), starts, LOWER, UPPER, maximize=maximize, scale=1.0)
    assert run.converged.all()
    values = quadratic(1, 1, center=(2.0, -0.2))(run.x)[0]
    best = run.x[np.argmax(values) if maximize else np.argmin(values)]
    np.testing.assert_allclose(best, expected, atol=1e-10)


def test_box_extremum_of_a_linear_function_goes_to_the_corner():
    def linear(x):
        return x[:, 0] - 2 * x[:, 1], np.tile([1.0, -2.0], (len(x), 1)), np.zeros((len(x), 2, 2))
    run = box_extremum(linear, np.array([[0.2, 0.1]]), LOWER, UPPER, maximize=False, scale=1.0)
    assert run.converged[0]
    np.testing.assert_allclose(run.x[0], [-1.0, 1.0])


def _quartic_ridge(x):
    """f = −(x − 0.3)⁴ − (y + 0.2)⁴: a maximum with a zero Hessian, where Newton gains only a
    third of the distance per step (linear convergence)."""
    d = x - np.array([0.3, -0.2])
    f = -(d**4).sum(axis=1)
    grad = -4 * d**3
    hess = np.zeros((len(x), 2, 2))
    hess[:, 0, 0], hess[:, 1, 1] = -12 * d[:, 0] ** 2, -12 * d[:, 1] ** 2
    return f, grad, hess


@pytest.mark.parametrize(("iterations", "status"), [(16, CONVERGED), (8, NOT_CONVERGED)])
def test_a_start_out_of_iterations_counts_as_converged_only_with_a_vanishing_gradient(iterations, status):
    """After 16 steps from (0.9, 0.4) the distance is 0.6·(2/3)¹⁶ ≈ 9e-4, the scaled gradient
    ≈ 6e-9: above the tolerance 1e-11 but at the extremum up to the stall test (1e-7), as the
    Kinova's k18 maxima were; after 8 steps (gradient ≈ 4e-3) it is not."""
    run = box_extremum(_quartic_ridge, np.array([[0.9, 0.4]]), LOWER, UPPER, maximize=True, scale=1.0,
                       max_iterations=iterations)
    assert run.status[0] == status and run.iterations[0] == iterations
