"""A Menagerie-style arm (tests/data/gripper_arm.xml): its gripper's fingers, coupled by an
equality and a fixed tendon, lock away, and the locked arm's dynamics are the full model's with
the fingers held still."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from tests.reference import random_states
from zonetraj import load_robot
from zonetraj.errors import ModelError

GRIPPER_ARM = Path(__file__).parents[1] / "data" / "gripper_arm.xml"
FINGERS = {"finger_joint1": None, "finger_joint2": None}


def test_the_locked_arm_has_the_full_models_arm_block_of_M_and_bias():
    robot = load_robot(GRIPPER_ARM, lock=FINGERS)
    assert robot.joint_names == ["joint1", "joint2", "joint3"]
    full = mujoco.MjModel.from_xml_path(str(GRIPPER_ARM))
    data = mujoco.MjData(full)
    arm = [full.jnt_dofadr[mujoco.mj_name2id(full, mujoco.mjtObj.mjOBJ_JOINT, name)] for name in robot.joint_names]
    q, qd, _ = random_states(robot, 20, seed=41)
    rest = np.zeros_like(q)
    mass = robot.dynamics.M(q)
    bias = robot.dynamics.inverse(q, qd, rest) - robot.dynamics.passive(q, qd, rest)  # the rigid body's part
    for k in range(len(q)):
        data.qpos[:], data.qvel[:] = 0.0, 0.0  # the fingers at 0 (their default lock value) and still
        data.qpos[arm], data.qvel[arm] = q[k], qd[k]
        mujoco.mj_forward(full, data)
        full_mass = np.zeros((full.nv, full.nv))
        mujoco.mj_fullM(full, data, full_mass)
        np.testing.assert_allclose(mass[k], full_mass[np.ix_(arm, arm)], rtol=1e-10, atol=1e-12)
        rigid = np.zeros(full.nv)
        mujoco.mj_rne(full, data, 0, rigid)
        np.testing.assert_allclose(bias[k], rigid[arm], rtol=1e-10, atol=1e-10)


def test_locking_one_finger_names_the_tendon_that_couples_it_to_the_other():
    with pytest.raises(ModelError, match="tendon 'split' couples the locked joint 'finger_joint1' to the free joint "
                                         "'finger_joint2': lock both"):
        load_robot(GRIPPER_ARM, lock={"finger_joint1": None})
