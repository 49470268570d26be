"""The nonzero elements of M, S, K: names, dependence, closed forms, and the trace-formula
derivatives against CasADi's automatic differentiation."""

from __future__ import annotations

import logging

import casadi as ca
import numpy as np
import pytest

from tests.reference import TraceDerivatives
from zonetraj.errors import InputError
from zonetraj.model import RPR3Parameters
from zonetraj.model.paper import PRINTED_ELEMENTS
from zonetraj.zones import element_unit, find_element, list_elements
from zonetraj.zones._derivatives import ElementDerivatives


def _random_q(robot, count, seed=7):
    rng = np.random.default_rng(seed)
    b = robot.bounds
    return b[:, 0] + rng.random((count, robot.n)) * (b[:, 1] - b[:, 0])


def _values(element, dynamics, q):
    f = ca.Function("f", [dynamics.q], [element.expr])
    return np.array([float(f(x)) for x in q])


def test_rpr3_lists_the_papers_nonzero_elements_without_q1(rpr3):
    elements = list_elements(rpr3.dynamics)
    assert [e.name for e in elements] == ["m11", "m22", "m23", "m33", "s21", "s23", "s31", "k11", "k12"]
    assert all(0 not in e.depends_on for e in elements)
    assert {e.name for e in elements if e.constant} == {"m22", "m33"}
    assert find_element(elements, "m23").depends_on == (2,)
    assert find_element(elements, "s21").depends_on == (1, 2)
    with pytest.raises(InputError, match=r"no element 'm32': use one of .*m11"):
        find_element(elements, "m32")


def test_rpr3_elements_are_the_papers_closed_forms(rpr3):
    """Each listed element equals the paper's formula (corrected where method.md marks a misprint)."""
    dyn = rpr3.dynamics
    elements = list_elements(dyn)
    q = _random_q(rpr3, 20)
    for printed in PRINTED_ELEMENTS:
        closed = printed.corrected or printed.printed
        np.testing.assert_allclose(_values(find_element(elements, printed.name), dyn, q),
                                   closed(q[:, 1], q[:, 2], RPR3Parameters()), atol=1e-7,  # ≫ the 1e-9 stand-in inertia
                                   err_msg=printed.name)


def test_symmetric_mass_elements_are_listed_once(arm):
    elements = list_elements(arm.dynamics)
    names = [e.name for e in elements]
    assert len(names) == len(set(names))
    assert all(e.index[0] <= e.index[1] for e in elements if e.matrix == "M")
    mass = arm.dynamics.M_expr
    listed = {e.index for e in elements if e.matrix == "M"}
    for i in range(arm.n):
        for j in range(i, arm.n):
            assert ((i, j) in listed) == (not mass[i, j].is_zero())


def test_dependence_is_detected_from_the_expressions(arm):
    """A joint an element is said not to depend on does not change it (checked numerically)."""
    dyn = arm.dynamics
    q = _random_q(arm, 6)
    for element in list_elements(dyn):
        values = _values(element, dyn, q)
        for s in set(range(arm.n)) - set(element.depends_on):
            moved = q.copy()
            moved[:, s] = arm.bounds[s, 0] + 0.37 * (arm.bounds[s, 1] - arm.bounds[s, 0])
            np.testing.assert_allclose(_values(element, dyn, moved), values, rtol=0, atol=1e-12)


def test_units_follow_the_joint_types(rpr3):
    units = {e.name: element_unit(e, rpr3.dynamics) for e in list_elements(rpr3.dynamics)}
    assert units == {"m11": "kg·m²", "m22": "kg", "m23": "kg·m", "m33": "kg·m²", "s21": "kg·m", "s23": "kg·m",
                     "s31": "kg·m²", "k11": "kg·m", "k12": "kg·m²"}


def _check_trace_forms(robot, elements, points=5):
    dyn = robot.dynamics
    traces = TraceDerivatives(dyn)
    q = _random_q(robot, points, seed=3)
    for element in elements:
        hess_ad, grad_ad = ca.hessian(element.expr, dyn.q)
        ad = ca.Function("ad", [dyn.q], [element.expr, grad_ad, hess_ad])
        tr = ca.Function("tr", [dyn.q], [traces.value(element), traces.gradient(element), traces.hessian(element)])
        for x in q:
            for a, t in zip(ad(x), tr(x)):
                scale = max(np.abs(a.full()).max(), 1e-3)
                np.testing.assert_allclose(t.full(), a.full(), rtol=0, atol=1e-11 * scale, err_msg=element.name)


def test_trace_formula_derivatives_equal_automatic_differentiation(arm):
    elements = [e for e in list_elements(arm.dynamics) if not e.constant]
    if arm.n > 3:  # one element per matrix and per number of joints keeps skew5 fast
        picked = {}
        for e in elements:
            picked.setdefault((e.matrix, len(e.depends_on)), e)
        elements = list(picked.values())
    _check_trace_forms(arm, elements)


def test_batch_evaluator_matches_casadi(arm):
    dyn = arm.dynamics
    elements = [e for e in list_elements(dyn) if not e.constant]
    # skew5: its first element (4 joints) and its last (2 joints).
    elements = elements if arm.n <= 3 else [elements[0], elements[-1]]
    batch = ElementDerivatives(dyn, elements)
    q = _random_q(arm, 4, seed=11)
    for i, element in enumerate(elements):
        value, grad, hess = batch.evaluate(i, q)
        hess_ad, grad_ad = ca.hessian(element.expr, dyn.q)
        f = ca.Function("f", [dyn.q], [element.expr, grad_ad, hess_ad])
        for k, x in enumerate(q):
            v, g, h = (np.array(o.full()) for o in f(x))
            scale = max(np.abs(h).max(), np.abs(g).max(), abs(v.item()), 1e-3)
            assert abs(value[k] - v.item()) <= 1e-11 * scale
            np.testing.assert_allclose(grad[k], g.ravel(), atol=1e-11 * scale)
            np.testing.assert_allclose(hess[k], h, atol=1e-11 * scale)


def test_trace_forms_carry_the_armature_of_diagonal_elements(passive3):
    _check_trace_forms(passive3, [e for e in list_elements(passive3.dynamics) if not e.constant])


def test_element_libraries_load_from_the_cache_and_equal_the_virtual_machine(rpr3, tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path))
    caplog.set_level(logging.INFO, logger="zonetraj")
    dyn = rpr3.dynamics
    elements = [e for e in list_elements(dyn) if not e.constant]
    q = _random_q(rpr3, 6, seed=4)
    cold = ElementDerivatives(dyn, elements)
    assert any("compiled zt_elements_" in r.getMessage() for r in caplog.records)
    caplog.clear()
    warm = ElementDerivatives(dyn, elements)
    assert not caplog.records  # loaded: nothing generated or compiled
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    interpreted = ElementDerivatives(dyn, elements)
    for i in range(len(elements)):
        for a, b, c in zip(cold.evaluate(i, q), warm.evaluate(i, q), interpreted.evaluate(i, q)):
            assert np.array_equal(a, b)
            np.testing.assert_allclose(c, a, rtol=1e-13, atol=1e-14)
