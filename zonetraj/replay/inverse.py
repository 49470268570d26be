"""Inverse replay: MuJoCo's ``mj_inverse`` at every sample of a motion law."""

from __future__ import annotations

import mujoco
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.laws.law import MotionLaw
from zonetraj.model.passive import coulomb_friction
from zonetraj.model.robot import Robot
from zonetraj.replay.engine import ReplayFriction, replay_model
from zonetraj.replay.metrics import ReplayMetrics
from zonetraj.replay.results import InverseReplay
from zonetraj.zones.zone import ZoneLike


def check_law_fits(robot: Robot, law: MotionLaw) -> None:
    """InputError unless ``robot`` is a Robot and ``law`` a MotionLaw with one column per joint of it."""
    checks.instance(robot, Robot, "robot", "load one with zonetraj.load_robot(path_or_name)")
    checks.instance(law, MotionLaw, "law", "read a law.csv with zonetraj.load_law(path)")
    if law.n != robot.n:
        raise InputError(f"the law has {law.n} joints but {robot.name} has {robot.n} ({', '.join(robot.joint_names)}): "
                         "replay it on the model it was made for")


def mujoco_inverse(model: mujoco.MjModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """``qfrc_inverse`` (K, n) of ``mj_inverse`` at each state q, qd, qdd (K, n) of ``model``
    (whose qpos and qvel are the arm's joints, as :func:`~zonetraj.replay.engine.replay_model` checks).

    mj_inverse computes the position- and velocity-dependent terms itself, so no mj_forward is
    needed (it would overwrite qacc)."""
    data = mujoco.MjData(model)
    qpos, qvel, qacc, result = data.qpos, data.qvel, data.qacc, data.qfrc_inverse
    inverse = mujoco.mj_inverse
    out = np.empty_like(q)
    for k in range(len(q)):
        qpos[:] = q[k]
        qvel[:] = qd[k]
        qacc[:] = qdd[k]
        inverse(model, data)
        out[k] = result
    return out


def _friction_error(model: mujoco.MjModel, law: MotionLaw, tau: np.ndarray, coulomb: np.ndarray) -> np.ndarray:
    """(K, n) the dry-friction part of τ_MuJoCo − τ_law, N·m or N: MuJoCo's friction loss (``tau``
    less the τ of ``model`` with friction loss off) minus the model's Coulomb term ``coulomb``
    (K, n); zeros, without a second pass, on an arm without friction. Changes ``model`` (a
    replay's own copy)."""
    if not model.dof_frictionloss.any():
        return np.zeros_like(tau)
    model.dof_frictionloss[:] = 0
    return tau - mujoco_inverse(model, law.q, law.qd, law.qdd) - coulomb


def inverse_replay(robot: Robot, law: MotionLaw, zone: ZoneLike | None = None, *,
                   friction: ReplayFriction = "coulomb") -> InverseReplay:
    """MuJoCo's effort for every sample of ``law`` on the robot's own MJCF (contacts off), and
    its metrics (:class:`~zonetraj.replay.metrics.ReplayMetrics`, with the law's q̇ and
    MuJoCo's τ; ``zone`` for the time spent in it). ``friction``: MuJoCo's friction loss matched
    to the dynamics' Coulomb term ("coulomb") or as the file sets it ("file";
    :func:`~zonetraj.replay.engine.replay_model`). The difference's dry-friction part is reported
    apart (``friction_error``).

    Raises:
        InputError: the law does not have the robot's joint count.
    """
    check_law_fits(robot, law)
    model = replay_model(robot, friction=friction)
    tau = mujoco_inverse(model, law.q, law.qd, law.qdd)
    coulomb = coulomb_friction(robot.dynamics.frictionloss, law.qd, law.qdd)
    friction_error = _friction_error(model, law, tau, coulomb)
    metrics = ReplayMetrics.of(law.t, law.q, law.qd, tau, robot.effort_limits, np.zeros_like(law.q), zone)
    return InverseReplay(robot_name=robot.name, model_hash=robot.model_hash, joint_names=robot.joint_names,
                         joint_types=list(robot.joint_types), law_method=law.method,
                         effort_limits=robot.effort_limits.copy(), t=law.t, q_ref=law.q, qd_ref=law.qd,
                         tau_ref=law.tau, q=law.q, qd=law.qd, tau=tau, metrics=metrics, friction=friction,
                         coulomb=coulomb, friction_error=friction_error)
