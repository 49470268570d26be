"""The Lagrange–Euler model against MuJoCo, closed forms and its own identities."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.profiles import examples
from tests.reference import mujoco_reference, random_states
from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model import load_robot


def test_mass_matrix_symmetric_positive_definite_over_workspace(arm):
    q, _, _ = random_states(arm, 1000, seed=1)
    mass = arm.dynamics.M(q)
    assert mass.shape == (1000, arm.n, arm.n)
    np.testing.assert_array_equal(mass, np.swapaxes(mass, 1, 2))
    assert np.linalg.eigvalsh(mass).min() > 0


def test_mass_matrix_and_inverse_dynamics_equal_mujoco(arm):
    q, qd, qdd = random_states(arm, 200, seed=2)
    mass_ref, tau_ref = mujoco_reference(arm, q, qd, qdd)
    mass = arm.dynamics.M(q)
    tau = arm.dynamics.inverse(q, qd, qdd)
    assert np.abs(mass - mass_ref).max() <= 1e-9 * np.abs(mass_ref).max()
    relative = np.abs(tau - tau_ref).max(axis=1) / np.abs(tau_ref).max(axis=1)
    assert relative.max() <= 1e-9


def test_inverse_equals_assembled_equation_of_motion(arm):
    """τ = M q̈ + S{q̇²} + 2K{q̇ⱼq̇ₗ} + G, the paper's eq. (1), whichever form `inverse` compiled."""
    q, qd, qdd = random_states(arm, 50, seed=3)
    dyn = arm.dynamics
    mass, centrifugal, coriolis, gravity = dyn.matrices(q)
    squares, products = dyn.velocity_products(qd)
    assembled = (np.einsum("nij,nj->ni", mass, qdd) + np.einsum("nij,nj->ni", centrifugal, squares)
                 + 2 * np.einsum("nih,nh->ni", coriolis, products) + gravity)
    np.testing.assert_allclose(dyn.inverse(q, qd, qdd), assembled, rtol=1e-10, atol=1e-10)


def test_forward_inverts_inverse(arm):
    q, qd, qdd = random_states(arm, 100, seed=4)
    dyn = arm.dynamics
    np.testing.assert_allclose(dyn.forward(q, qd, dyn.inverse(q, qd, qdd)), qdd, rtol=1e-8, atol=1e-8)


def test_symbolic_forward_function_matches_numeric_forward(arm):
    q, qd, tau = random_states(arm, 5, seed=5)
    dyn = arm.dynamics
    for qi, qdi, ti in zip(q, qd, tau):
        symbolic = np.array(dyn.forward_function(qi, qdi, ti)).ravel()
        np.testing.assert_allclose(symbolic, dyn.forward(qi, qdi, ti), rtol=1e-9, atol=1e-9)


def test_batch_and_single_evaluation_agree(arm):
    q, qd, qdd = random_states(arm, 20, seed=6)
    dyn = arm.dynamics
    batch_tau = dyn.inverse(q, qd, qdd)
    batch = dyn.matrices(q)
    for i in range(len(q)):
        np.testing.assert_array_equal(dyn.inverse(q[i], qd[i], qdd[i]), batch_tau[i])
        for single, stacked in zip(dyn.matrices(q[i]), batch):
            np.testing.assert_array_equal(single, stacked[i])


def test_power_identity_mdot_minus_two_c_is_skew(arm):
    """q̇ᵀ(Ṁ − 2C)q̇ = 0 with C from S and K, Ṁ by central differences along q̇."""
    q, qd, _ = random_states(arm, 30, seed=7)
    dyn = arm.dynamics
    step = 1e-6
    for qi, qdi in zip(q, qd):
        mass_dot = (dyn.M(qi + step * qdi) - dyn.M(qi - step * qdi)) / (2 * step)
        skew = mass_dot - 2 * dyn.coriolis_matrix(qi, qdi)
        scale = np.abs(mass_dot).max() + 1e-12
        assert abs(qdi @ skew @ qdi) <= 1e-6 * scale * (qdi @ qdi)
        assert np.abs(skew + skew.T).max() <= 1e-6 * scale


def test_coriolis_matrix_reproduces_velocity_terms(arm):
    q, qd, _ = random_states(arm, 10, seed=8)
    dyn = arm.dynamics
    for qi, qdi in zip(q, qd):
        _, centrifugal, coriolis, _ = dyn.matrices(qi)
        squares, products = dyn.velocity_products(qdi)
        np.testing.assert_allclose(dyn.coriolis_matrix(qi, qdi) @ qdi,
                                   centrifugal @ squares + 2 * coriolis @ products, rtol=1e-12, atol=1e-12)


def test_planar_2r_matches_textbook_closed_form_term_by_term():
    robot = load_robot("planar2r")
    raw = robot.mujoco_model()  # parameters read from MuJoCo's compiled model, not zonetraj's parse
    m1, m2 = raw.body_mass[1], raw.body_mass[2]
    lc1, lc2 = raw.body_ipos[1][0], raw.body_ipos[2][0]
    i1, i2 = raw.body_inertia[1][1], raw.body_inertia[2][1]
    l1 = raw.body_pos[2][0]
    g = -raw.opt.gravity[2]
    q, _, _ = random_states(robot, 100, seed=9)
    mass, centrifugal, coriolis, gravity = robot.dynamics.matrices(q)
    c2, s2 = np.cos(q[:, 1]), np.sin(q[:, 1])
    c1, c12 = np.cos(q[:, 0]), np.cos(q[:, 0] + q[:, 1])
    h = -m2 * l1 * lc2 * s2
    expected = {
        "m11": (mass[:, 0, 0], m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + i2),
        "m12": (mass[:, 0, 1], m2 * (lc2**2 + l1 * lc2 * c2) + i2),
        "m22": (mass[:, 1, 1], np.full_like(c2, m2 * lc2**2 + i2)),
        "s11": (centrifugal[:, 0, 0], 0 * c2), "s12": (centrifugal[:, 0, 1], h),
        "s21": (centrifugal[:, 1, 0], -h), "s22": (centrifugal[:, 1, 1], 0 * c2),
        "k11": (coriolis[:, 0, 0], h), "k21": (coriolis[:, 1, 0], 0 * c2),
        "g1": (gravity[:, 0], (m1 * lc1 + m2 * l1) * g * c1 + m2 * g * lc2 * c12),
        "g2": (gravity[:, 1], m2 * g * lc2 * c12),
    }
    for name, (computed, closed_form) in expected.items():
        np.testing.assert_allclose(computed, closed_form, rtol=1e-12, atol=1e-12, err_msg=name)


def test_structural_zeros_are_exact(rpr3):
    """Elements that are identically zero come out as exact zeros at every configuration."""
    dyn = rpr3.dynamics
    q, _, _ = random_states(rpr3, 500, seed=10)
    for expr, values in zip((dyn.M_expr, dyn.S_expr, dyn.K_expr, dyn.G_expr), dyn.matrices(q)):
        values = values.reshape(len(q), expr.size1(), expr.size2())
        for i in range(expr.size1()):
            for j in range(expr.size2()):
                if expr[i, j].is_zero():
                    assert np.all(values[:, i, j] == 0.0)
                else:
                    assert np.any(values[:, i, j] != 0.0)


def test_vm_fallback_agrees_with_compiled_code(rpr3, monkeypatch):
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    fallback = NumericFunction(rpr3.dynamics.inverse_function)
    assert not fallback.compiled
    q, qd, qdd = random_states(rpr3, 40, seed=11)
    np.testing.assert_allclose(fallback(q, qd, qdd)[0], rpr3.dynamics.inverse(q, qd, qdd), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(fallback(q[0], qd[0], qdd[0])[0], rpr3.dynamics.inverse(q[0], qd[0], qdd[0]),
                               rtol=1e-13, atol=1e-13)


def test_numeric_function_rejects_wrong_shapes(rpr3):
    with pytest.raises(InputError, match=r"shape \(2,\) does not fit: give \(3,\) for one point or \(N, 3\)"):
        rpr3.dynamics.inverse(np.zeros(2), np.zeros(3), np.zeros(3))
    with pytest.raises(InputError, match=r"batch sizes differ \(\[4, 5\]\)"):
        rpr3.dynamics.inverse(np.zeros((4, 3)), np.zeros((5, 3)), np.zeros(3))


@functools.cache
def skew5():
    return load_robot("skew5")


@pytest.mark.slow
@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=9, max_size=9))
def test_forward_inverse_round_trip_property(values):
    robot = skew5()
    v = np.array(values)
    low, high = robot.bounds.T
    q = low + (v[:5] + 1) / 2 * (high - low)
    qd = np.array([v[5], v[6], v[7], v[8], v[5] - v[8]]) * 3
    tau = robot.dynamics.inverse(q, qd, qd[::-1])
    np.testing.assert_allclose(robot.dynamics.forward(q, qd, tau), qd[::-1], rtol=1e-8, atol=1e-8)


def test_one_joint_arm_has_empty_coriolis_and_matches_mujoco(tmp_path):
    path = tmp_path / "pendulum.xml"
    path.write_text('<mujoco><worldbody><body><joint name="j" type="hinge" axis="0 1 0" range="-2 2"/>'
                    '<inertial pos="0.3 0 0" mass="1" diaginertia="0.01 0.01 0.01"/></body></worldbody></mujoco>')
    robot = load_robot(path)
    q, qd, qdd = random_states(robot, 20, seed=12)
    assert robot.dynamics.K(q).shape == (20, 1, 0)
    mass_ref, tau_ref = mujoco_reference(robot, q, qd, qdd)
    np.testing.assert_allclose(robot.dynamics.M(q), mass_ref, rtol=1e-12)
    np.testing.assert_allclose(robot.dynamics.inverse(q, qd, qdd), tau_ref, rtol=1e-10, atol=1e-12)
