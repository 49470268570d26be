"""Extrema of the elements and of their moduli against brute force, and the moduli rule."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import minimize

from zonetraj._core.compiled import NumericFunction
from zonetraj.model import RPR3Parameters
from zonetraj.model.rpr3_generator import POINT_MASS_INERTIA
from zonetraj.zones import element_extrema, list_elements, moduli
from zonetraj.zones._derivatives import ElementDerivatives
from zonetraj.zones._newton import MAXIMUM, MINIMUM
from zonetraj.zones.extrema import _SAME_POINT, _distinct

GRID_POINTS = {1: 20001, 2: 401, 3: 41, 4: 21, 5: 11}  # per axis, by the number of joints the element depends on
RELATIVE = 1e-6
POLISHED = 5  # grid points polished per extremum


@pytest.mark.parametrize(("u_min", "u_max", "expected"), [
    (0.5, 2.0, (0.5, 2.0)),     # both positive: the paper's first case
    (-1.0, 3.0, (0.0, 3.0)),    # sign change: second case
    (-3.0, 1.0, (0.0, 3.0)),
    (-4.0, -0.5, (0.5, 4.0)),   # both negative: the corrected third case (the paper prints it garbled)
    (0.0, 1.0, (0.0, 1.0)), (-1.0, 0.0, (0.0, 1.0)), (2.0, 2.0, (2.0, 2.0)), (-2.0, -2.0, (2.0, 2.0)),
])
def test_moduli_rule(u_min, u_max, expected):
    assert moduli(u_min, u_max) == expected


def _pick(elements, n):
    """All varying elements of short arms; one per matrix and per number of joints for long ones."""
    varying = [e for e in elements if not e.constant]
    if n <= 3:
        return varying
    picked = {}
    for e in varying:
        picked.setdefault((e.matrix, len(e.depends_on)), e)
    return [picked[k] for k in sorted(picked) if k[0] != "S" or k[1] in (1, 4)]  # keep the test under ~30 s


def _grid(robot, joints, count):
    b = robot.bounds[list(joints)]
    axes = [np.linspace(lo, hi, count) for lo, hi in b]
    local = np.stack([m.ravel() for m in np.meshgrid(*axes, indexing="ij")], axis=1)
    q = np.tile(robot.bounds.mean(axis=1), (len(local), 1))
    q[:, list(joints)] = local
    return q


def _polish(robot, element, q0, sign):
    """An independent local optimizer (scipy's L-BFGS-B) of sign·e from q0 over the element's joints."""
    dyn, joints = robot.dynamics, list(element.depends_on)
    f = ca.Function("f", [dyn.q], [element.expr, ca.gradient(element.expr, dyn.q)])

    def objective(x):
        q = q0.copy()
        q[joints] = x
        value, grad = f(q)
        return sign * float(value), sign * np.array(grad.full()).ravel()[joints]
    result = minimize(objective, q0[joints], jac=True, method="L-BFGS-B", bounds=robot.bounds[joints],
                      options={"ftol": 1e-15, "gtol": 1e-13, "maxiter": 500})
    return sign * result.fun


def test_extrema_equal_brute_force(arm):
    dyn = arm.dynamics
    elements = _pick(list_elements(dyn), arm.n)
    batch = ElementDerivatives(dyn, elements)
    values_fn = NumericFunction(ca.Function("zt_test_values", [dyn.q], [ca.vertcat(*[e.expr for e in elements])]))
    for i, element in enumerate(elements):
        found = element_extrema(lambda q, i=i: batch.evaluate(i, q), arm.bounds, element.depends_on)
        q = _grid(arm, element.depends_on, GRID_POINTS[len(element.depends_on)])
        values = values_fn(q)[0].reshape(len(q), -1)[:, i]
        scale = np.abs(values).max()
        # Never worse than the grid, nor than the grid's best points polished by an independent
        # optimizer; equal to the latter within 1e-6 where the grid is dense (d ≤ 2) — on coarser
        # grids the polished points may sit in a worse basin than Newton's answer.
        assert found.min <= values.min() + 1e-12 * scale, element.name
        assert found.max >= values.max() - 1e-12 * scale, element.name
        best_min = min(_polish(arm, element, q[k], +1.0) for k in np.argsort(values)[:POLISHED])
        best_max = max(_polish(arm, element, q[k], -1.0) for k in np.argsort(-values)[:POLISHED])
        assert found.min <= best_min + RELATIVE * scale, (element.name, found.min, best_min)
        assert found.max >= best_max - RELATIVE * scale, (element.name, found.max, best_max)
        dense = len(element.depends_on) <= 2
        if dense:
            assert abs(found.min - best_min) <= RELATIVE * scale, (element.name, found.min, best_min)
            assert abs(found.max - best_max) <= RELATIVE * scale, (element.name, found.max, best_max)
        # Moduli: against |e| on the same grid.
        modulus = np.abs(values)
        assert found.abs_max >= modulus.max() - 1e-12 * scale
        assert found.abs_max >= max(abs(best_min), abs(best_max)) - RELATIVE * scale
        if dense:
            assert abs(found.abs_max - max(abs(best_min), abs(best_max))) <= RELATIVE * scale
        if values.min() < 0 < values.max():
            assert found.abs_min == 0.0 and found.abs_min_on_zero_set
        else:
            assert found.abs_min <= modulus.min() + 1e-12 * scale
            best_abs_min = min(abs(_polish(arm, element, q[k], np.sign(values[k])))
                               for k in np.argsort(modulus)[:POLISHED])
            assert found.abs_min <= best_abs_min + RELATIVE * scale, element.name
            if dense:
                assert abs(found.abs_min - best_abs_min) <= RELATIVE * scale, element.name
        # The reported points attain the reported values.
        for points, target, modulus_of in ((found.argmin_points, found.min, False),
                                           (found.argmax_points, found.max, False),
                                           (found.abs_argmin_points, found.abs_min, True),
                                           (found.abs_argmax_points, found.abs_max, True)):
            at = np.where(np.isnan(points), arm.bounds.mean(axis=1), points)  # NaN: any value
            got = values_fn(at)[0].reshape(len(at), -1)[:, i]
            got = np.abs(got) if modulus_of else got
            np.testing.assert_allclose(got, target, atol=1e-9 * scale, rtol=0, err_msg=element.name)


def test_stationary_points_have_zero_gradient_and_matching_kind(arm):
    dyn = arm.dynamics
    elements = _pick(list_elements(dyn), arm.n)
    batch = ElementDerivatives(dyn, elements)
    for i, element in enumerate(elements):
        found = element_extrema(lambda q, i=i: batch.evaluate(i, q), arm.bounds, element.depends_on)
        for point in found.stationary_points:
            q = np.where(np.isnan(point.q), arm.bounds.mean(axis=1), point.q)
            value, grad, hess = batch.evaluate(i, q[None])
            joints = list(element.depends_on)
            width = arm.bounds[joints, 1] - arm.bounds[joints, 0]
            assert np.abs(grad[0, joints] * width).max() <= 1e-9 * max(abs(found.max), abs(found.min))
            assert abs(value[0] - point.value) <= 1e-12 * max(abs(found.max), abs(found.min), 1e-300)
            eig = np.linalg.eigvalsh(hess[0][np.ix_(joints, joints)])
            np.testing.assert_allclose(eig, point.hessian_eigenvalues, atol=1e-9 * np.abs(eig).max())
            assert (point.kind == MINIMUM) == (eig.min() > 0 and point.kind != "degenerate")
            assert (point.kind == MAXIMUM) == (eig.max() < 0 and point.kind != "degenerate")


def _rpr3_extrema(rpr3):
    dyn = rpr3.dynamics
    elements = [e for e in list_elements(dyn) if not e.constant]
    batch = ElementDerivatives(dyn, elements)
    return {e.name: element_extrema(lambda q, i=i: batch.evaluate(i, q), rpr3.bounds, e.depends_on)
            for i, e in enumerate(elements)}


def test_rpr3_extremal_sets_are_lines_and_curves(rpr3):
    found = _rpr3_extrema(rpr3)
    m23 = found["m23"]  # −m3 l3 sin q3: max 0.5 along the whole line q3 = −π/2 (q1, q2 free)
    assert m23.max == pytest.approx(0.5, abs=1e-12)
    assert np.isnan(m23.argmax_points[0, :2]).all()
    assert m23.argmax_points[0, 2] == pytest.approx(-np.pi / 2, abs=1e-9)
    kinds = {round(p.q[2], 6): p.kind for p in m23.stationary_points}
    assert kinds == {round(-np.pi / 2, 6): MAXIMUM, round(np.pi / 2, 6): MINIMUM}
    # |m23| = 0 along q3 = 0: its zero set, sampled.
    assert m23.abs_min_on_zero_set and np.allclose(m23.abs_argmin_points[:, 2], 0.0, atol=1e-12)
    s23 = found["s23"]  # −m3 l3 cos q3: max at both ends q3 = ±3π/4 (two lines)
    assert s23.max == pytest.approx(0.5 * np.cos(np.pi / 4), abs=1e-12)
    assert sorted(np.round(s23.argmax_points[:, 2], 9)) == [round(-3 * np.pi / 4, 9), round(3 * np.pi / 4, 9)]
    s21 = found["s21"]  # −(m2 q2 + m3 ρ) = 0 on the curve q2 = −(l2 + l3 cos q3)/(1 + m2/m3)
    points = s21.abs_argmin_points
    assert len(points) >= 10
    np.testing.assert_allclose(points[:, 1], -(0.5 + 0.5 * np.cos(points[:, 2])) / 4, atol=1e-9)
    m11 = found["m11"]  # the inertia about the vertical axis: largest with the slide out, q3 = 0 (a box edge)
    p = RPR3Parameters()
    q2 = p.l2  # the slide fully out (its range is ±l2)
    rho = q2 + p.l2 + p.l3  # the point mass's distance from the axis
    thin_cylinder, rod, point_mass = p.m1 * p.r1 ** 2, p.m2 * ((2 * p.l2) ** 2 / 12 + q2 ** 2), p.m3 * rho ** 2
    assert m11.max == pytest.approx(thin_cylinder + rod + point_mass + POINT_MASS_INERTIA, rel=1e-12)
    np.testing.assert_allclose(m11.argmax_points[0, 1:], [q2, 0.0], atol=1e-9)


def test_zero_set_found_even_when_no_start_sees_the_sign_change():
    """e = c − (q − x0)² with its small positive cap between two grid starts: every start is
    negative, Newton finds the maximum c > 0, and the zero set {x0 ± √c} is still sampled."""
    c, x0 = 1e-4, 0.5125
    bounds = np.array([[0.0, 1.0]])

    def evaluate(q):
        d = q[:, 0] - x0
        return c - d**2, (-2 * d)[:, None], np.full((len(q), 1, 1), -2.0)
    found = element_extrema(evaluate, bounds, (0,))
    assert found.max == pytest.approx(c, abs=1e-15)
    assert found.abs_min_on_zero_set and found.abs_min == 0.0
    np.testing.assert_allclose(sorted(set(np.round(found.abs_argmin_points[:, 0], 12))),
                               [x0 - np.sqrt(c), x0 + np.sqrt(c)], atol=1e-12)


def test_distinct_keeps_each_point_no_earlier_kept_point_is_within_tolerance_of():
    # Clusters of near-copies with offsets on both sides of the tolerance, in 1 to 6 joints.
    rng = np.random.default_rng(1)
    for _ in range(100):
        d, k = int(rng.integers(1, 7)), int(rng.integers(1, 200))
        centres = rng.random((max(k // 4, 1), d))
        offsets = rng.choice([0.0, 1e-7, 9e-7, 1.1e-6, 2e-6, 1e-3], (k, d)) * rng.choice([-1, 1], (k, d))
        width = np.full(d, 2 * np.pi)
        points = (centres[rng.integers(0, len(centres), k)] + offsets) * width - np.pi
        unit = (points + np.pi) / width  # box-normalized coordinates
        kept: list[int] = []
        for i in range(k):  # the definition, point by point
            if all(np.abs(unit[i] - unit[j]).max() > _SAME_POINT for j in kept):
                kept.append(i)
        assert _distinct(points, np.full(d, -np.pi), width).tolist() == kept
