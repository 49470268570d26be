"""Independent references shared by the tests: random states of an arm, and MuJoCo's own M and
inverse dynamics at them."""

from __future__ import annotations

import mujoco
import numpy as np


def random_states(robot, count, seed=0):
    rng = np.random.default_rng(seed)
    low, high = robot.bounds.T
    q = low + rng.random((count, robot.n)) * (high - low)
    return q, rng.normal(size=(count, robot.n)) * 2, rng.normal(size=(count, robot.n)) * 3


def mujoco_reference(robot, q, qd, qdd):
    """MuJoCo's dense M (mj_fullM) and qfrc_inverse (mj_inverse) at each state."""
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    masses, taus = [], []
    for qi, qdi, qddi in zip(q, qd, qdd):
        data.qpos[:], data.qvel[:] = qi, qdi
        mujoco.mj_forward(model, data)
        data.qacc[:] = qddi  # after mj_forward, which overwrites qacc
        mujoco.mj_inverse(model, data)
        mass = np.zeros((robot.n, robot.n))
        mujoco.mj_fullM(model, data, mass)
        masses.append(mass)
        taus.append(data.qfrc_inverse.copy())
    return np.array(masses), np.array(taus)
