"""Inverse replay: MuJoCo's mj_inverse at every sample reproduces the laws' τ, on every test
arm and on passive3 (armature, damping, springs, friction loss), and its numbers are MuJoCo's."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from tests.reference import mujoco_reference
from tests.replay.conftest import nlp, toppra
from zonetraj.errors import InputError
from zonetraj.laws import plan_law
from zonetraj.model import load_robot, mechanical_energy_J
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan
from zonetraj.replay import inverse_replay, replay_model

TOLERANCE = 1e-6  # of each joint's effort limit


def straight_toppra(robot):
    """A TOPPRA law across the middle of the joint box (25 % → 75 % of every range)."""
    low, high = robot.bounds.T
    return toppra(robot, np.linspace(low + 0.25 * (high - low), low + 0.75 * (high - low), 4))


def naive_law(robot):
    """The planner's own time law of the straight line (no IPOPT solve: compiling a long arm's
    NLP takes minutes on a cold cache)."""
    low, high = robot.bounds.T
    result = plan(robot, low + 0.3 * (high - low), low + 0.7 * (high - low), mode="naive", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=20)))
    return plan_law(robot, result, "nlp")


def assert_reproduced(robot, law):
    replay = inverse_replay(robot, law)
    assert replay.failures(TOLERANCE) == []
    assert replay.max_torque_error_fraction <= TOLERANCE
    # the replay's τ is MuJoCo's own, computed here independently (with mj_forward first)
    samples = np.arange(0, len(law.t), 97)
    _, reference = mujoco_reference(robot, law.q[samples], law.qd[samples], law.qdd[samples])
    np.testing.assert_allclose(replay.tau[samples], reference, rtol=0, atol=1e-10)
    return replay


@pytest.mark.parametrize("make", [toppra, nlp], ids=["toppra", "nlp"])
@pytest.mark.parametrize("name", ["rpr3", "passive3"])
def test_laws_replay_within_a_millionth_of_the_effort_limit(name, make, rpr3, passive3):
    robot = {"rpr3": rpr3, "passive3": passive3}[name]
    law = make(robot)
    replay = assert_reproduced(robot, law)
    # energy and work from MuJoCo's efforts equal the law's own
    assert replay.metrics.energy_J == pytest.approx(law.energy_J, rel=1e-9)
    assert replay.metrics.energy_J == pytest.approx(mechanical_energy_J(law.t, replay.tau, law.qd), rel=1e-15)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["skew5", "chain7"])
def test_long_arms_replay_within_a_millionth_of_the_effort_limit(name):
    robot = load_robot(name)
    for law in (straight_toppra(robot), naive_law(robot)):
        assert_reproduced(robot, law)


def test_passive_forces_are_in_the_replayed_effort(passive3, passive3_toppra):
    """The same motion on rpr3 (no passive terms) and on passive3 differs by exactly what
    passive3's armature, dampers, springs and friction take (MuJoCo's numbers on both sides)."""
    law = passive3_toppra
    on_passive, on_plain = inverse_replay(passive3, law).tau, inverse_replay(load_robot("rpr3"), law).tau
    dyn = passive3.dynamics
    expected = dyn.armature * law.qdd + dyn.passive(law.q, law.qd, law.qdd)
    np.testing.assert_allclose(on_passive - on_plain, expected, atol=1e-10)


def test_a_law_with_the_wrong_joint_count_is_refused(rpr3_toppra):
    with pytest.raises(InputError, match=r"the law has 3 joints but chain7 has 7"):
        inverse_replay(load_robot("chain7"), rpr3_toppra)


def test_replay_model_disables_contacts_and_keeps_the_rest(rpr3):
    model = replay_model(rpr3, timestep_s=5e-4)
    assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_LIMIT
    assert model.opt.timestep == 5e-4 and rpr3.mujoco_model().opt.timestep == 1e-3
    with pytest.raises(InputError, match=r"timestep -1 s must be in \(0, 0.1\]"):
        replay_model(rpr3, timestep_s=-1)
