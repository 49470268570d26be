"""Armature, damping, springs and friction loss: zonetraj's dynamics against MuJoCo's on passive3
(rpr3's links with all four on every joint), MuJoCo's soft friction against its closed form,
and the forward dynamics of joints at rest under dry friction."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from tests.conftest import PASSIVE3
from tests.reference import mujoco_reference, random_states
from zonetraj.model import load_robot
from zonetraj.model.passive import FRICTION_SMOOTHING_VELOCITY, coulomb_friction


def rest_states(robot, count, seed):
    """States at rest (q̇ = 0) with random accelerations, half of them zero for some joints."""
    q, _, qdd = random_states(robot, count, seed)
    qdd[::2, 1] = 0.0
    return q, np.zeros_like(q), qdd


def test_armature_damping_springs_and_friction_equal_mujoco(passive3):
    """M = mj_fullM and τ = mj_inverse, moving and at rest (passive3's friction constraint is
    stiff, so MuJoCo's friction is the Coulomb term at these states; see the next test)."""
    for q, qd, qdd in (random_states(passive3, 300, seed=20), rest_states(passive3, 100, seed=21)):
        mass_ref, tau_ref = mujoco_reference(passive3, q, qd, qdd)
        np.testing.assert_allclose(passive3.dynamics.M(q), mass_ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(passive3.dynamics.inverse(q, qd, qdd), tau_ref, rtol=0, atol=1e-11)


def test_passive_part_is_what_mujoco_applies_as_passive_and_friction_forces(passive3):
    """passive() = −(qfrc_passive + qfrc_constraint): the spring and damper MuJoCo applies, and
    the friction its constraint solver applies; the rest of τ is the rigid arm with armature."""
    q, qd, qdd = random_states(passive3, 50, seed=22)
    model = passive3.mujoco_model()
    data = mujoco.MjData(model)
    for qi, qdi, qddi, passive in zip(q, qd, qdd, passive3.dynamics.passive(q, qd, qdd)):
        data.qpos[:], data.qvel[:], data.qacc[:] = qi, qdi, qddi
        mujoco.mj_inverse(model, data)
        np.testing.assert_allclose(passive, -(data.qfrc_passive + data.qfrc_constraint), atol=1e-12)


def test_mujoco_default_friction_is_soft_and_differs_only_near_stops(tmp_path):
    """With MuJoCo's default solreffriction (0.02 s, damping ratio 1) and solimpfriction, its
    friction loss is F·clamp((q̈ + b q̇)/(R F), −1, 1), b = 2/(d_max·0.02 s), R = (1 − d₀)/d₀ ·
    dof_invweight0: equal to zonetraj's Coulomb term F·sgn(q̇) wherever that saturates with
    q̇'s sign, and different (by up to 2F) within about 1/b ≈ 9.5 ms before a joint stops."""
    default = tmp_path / "passive3_default_friction.xml"
    default.write_text(PASSIVE3.read_text().replace(
        '<joint solreffriction="-1 -1000000" solimpfriction="0.9999 0.9999 0.001 0.5 2"/>', ""))
    robot = load_robot(default)
    model = robot.mujoco_model()
    timeconst, d0, d_max = model.dof_solref[0, 0], model.dof_solimp[:, 0], model.dof_solimp[:, 1]
    b, resistance = 2 / (d_max * timeconst), (1 - d0) / d0 * model.dof_invweight0
    q, qd, qdd = random_states(robot, 400, seed=23)
    qd[::2] *= 1e-3  # half the states near rest, where the soft friction turns round
    friction = robot.dynamics.frictionloss
    soft = friction * np.clip((qdd + b * qd) / (resistance * friction), -1, 1)
    _, tau_ref = mujoco_reference(robot, q, qd, qdd)
    tau = robot.dynamics.inverse(q, qd, qdd)
    np.testing.assert_allclose(tau_ref - tau, soft - coulomb_friction(friction, qd, qdd), atol=1e-11)
    agrees = np.isclose(tau_ref, tau, rtol=0, atol=1e-11)
    fast = np.abs(qd) > (np.abs(qdd) + resistance * friction) / b  # |q̇| beyond q̈'s 1/b ≈ 9.5 ms
    assert agrees[fast].all() and (np.abs(tau_ref - tau) > 1.9 * friction).any()  # turned round near rest


def test_forward_inverts_inverse_moving_and_at_rest(passive3):
    for q, qd, qdd in (random_states(passive3, 100, seed=24), rest_states(passive3, 40, seed=25)):
        tau = passive3.dynamics.inverse(q, qd, qdd)
        np.testing.assert_allclose(passive3.dynamics.forward(q, qd, tau), qdd, rtol=1e-9, atol=1e-9)


def test_a_joint_at_rest_sticks_until_its_effort_exceeds_the_friction(tmp_path):
    """One hinge at rest with friction loss F and inertia I about its axis: q̈ = 0 while |τ| ≤ F,
    else (τ − F·sgn τ)/I — Coulomb's law, against the closed form."""
    path = tmp_path / "wheel.xml"
    path.write_text('<mujoco><worldbody><body><joint name="j" axis="0 0 1" frictionloss="0.7" armature="0.1"/>'
                    '<inertial pos="0 0 0" mass="1" diaginertia="0.2 0.2 0.3"/></body></worldbody></mujoco>')
    robot = load_robot(path)
    inertia = 0.3 + 0.1
    tau = np.array([[-2.0], [-0.7], [-0.3], [0.0], [0.5], [0.7], [1.9]])
    expected = np.where(np.abs(tau) <= 0.7, 0.0, (tau - 0.7 * np.sign(tau)) / inertia)
    np.testing.assert_allclose(robot.dynamics.forward(np.zeros(1), np.zeros(1), tau), expected, atol=1e-14)


def test_smoothed_friction_is_the_nlp_function_and_exact_away_from_rest(passive3):
    """inverse(…, friction="smooth") evaluates inverse_function; it equals the Coulomb form
    within 1e-6·F once |q̇| > 7.3 v_s, and has no friction at rest."""
    dyn = passive3.dynamics
    q, qd, qdd = random_states(passive3, 60, seed=26)
    smooth = dyn.inverse(q, qd, qdd, friction="smooth")
    symbolic = np.array([np.asarray(dyn.inverse_function(*state)).ravel() for state in zip(q, qd, qdd)])
    np.testing.assert_allclose(smooth, symbolic, rtol=1e-12, atol=1e-12)
    fast = np.sign(qd) * np.maximum(np.abs(qd), 7.3 * FRICTION_SMOOTHING_VELOCITY)
    gap = np.abs(dyn.inverse(q, fast, qdd, friction="smooth") - dyn.inverse(q, fast, qdd))
    assert (gap <= 1e-6 * dyn.frictionloss).all()
    resting = np.zeros_like(qd)
    np.testing.assert_allclose(dyn.inverse(q, resting, qdd, friction="smooth"),
                               dyn.inverse(q, resting, qdd) - dyn.frictionloss * np.sign(qdd), atol=1e-12)


def test_friction_opposes_the_motion_after_the_instant(passive3):
    """A sample on a reversal (q̇ of rounding size, q̈ turning the joint round) takes the friction
    of the motion that follows, as MuJoCo does; a joint stopping more than a microsecond later
    keeps sgn(q̇)."""
    dyn, q = passive3.dynamics, np.array([1.0, 0.1, 0.2])
    turning = dyn.passive(q, np.array([0.0, 2.4e-9, 0.0]), np.array([0.0, -1.9, 0.0]))
    moving = dyn.passive(q, np.array([0.0, 2.4e-5, 0.0]), np.array([0.0, -1.9, 0.0]))
    spring = dyn.stiffness[1] * (q[1] - dyn.springref[1])
    assert turning[1] == pytest.approx(spring - dyn.frictionloss[1], abs=1e-6)
    assert moving[1] == pytest.approx(spring + dyn.frictionloss[1], abs=1e-4)
    _, tau_ref = mujoco_reference(passive3, q[None], np.array([[0.0, 2.4e-9, 0.0]]), np.array([[0.0, -1.9, 0.0]]))
    np.testing.assert_allclose(dyn.inverse(q, np.array([0.0, 2.4e-9, 0.0]), np.array([0.0, -1.9, 0.0])), tau_ref[0],
                               atol=1e-11)


def test_arms_without_passive_terms_keep_their_dynamics(rpr3):
    """No passive term: the NLP's function is the exact one, and the passive part vanishes."""
    q, qd, qdd = random_states(rpr3, 20, seed=27)
    np.testing.assert_array_equal(rpr3.dynamics.inverse(q, qd, qdd, friction="smooth"),
                                  rpr3.dynamics.inverse(q, qd, qdd))
    assert not rpr3.dynamics.passive(q, qd, qdd).any()


@pytest.mark.parametrize("option", ['<option><flag damper="disable" spring="disable" frictionloss="disable"/></option>',
                                    '<option><flag gravity="disable"/></option>', ""])
def test_option_flags_and_actuator_armature_as_mujoco_applies_them(tmp_path, option):
    """Disabled dampers, springs, friction or gravity are left out as MuJoCo leaves them out; an
    actuator's armature and damping reach its joint times gear² — M and τ still equal MuJoCo's."""
    path = tmp_path / "flags.xml"
    path.write_text(f'<mujoco>{option}<worldbody><body><joint name="a" axis="0 1 0" damping="0.4" stiffness="2" '
                    'frictionloss="0.3" solreffriction="-1 -1000000" solimpfriction="0.9999 0.9999 0.001 0.5 2"/>'
                    '<inertial pos="0.3 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>'
                    '<body pos="0.5 0 0"><joint name="b" axis="0 1 0"/>'
                    '<inertial pos="0.2 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/></body></body></worldbody>'
                    '<actuator><motor joint="b" gear="3" armature="0.05" damping="0.2"/></actuator></mujoco>')
    robot = load_robot(path)
    q, qd, qdd = random_states(robot, 40, seed=28)
    mass_ref, tau_ref = mujoco_reference(robot, q, qd, qdd)
    np.testing.assert_allclose(robot.dynamics.M(q), mass_ref, atol=1e-12)
    np.testing.assert_allclose(robot.dynamics.inverse(q, qd, qdd), tau_ref, atol=1e-11)
    assert robot.joints[1].armature == pytest.approx(0.05 * 9)
    assert robot.joints[1].damping == pytest.approx(0 if "damper" in option else 0.2 * 9)
