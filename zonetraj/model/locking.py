"""Joints frozen into the chain: ``lock={"finger": 0.02}`` and cuts of a serial chain out of a tree.

A locked joint is deleted from the model and its body is welded at the locked value: the body
keeps its mass and inertia, rigidly attached at the pose the joint gave it. MuJoCo's MjSpec does
the editing, so the locked model is compiled (fusing, inertia, defaults) as the simulator would.

The default value of a locked joint is 0 — the pose the file draws — or the middle of its range
when 0 lies outside it (a joint must never be frozen where it cannot go).
"""

from __future__ import annotations

from collections.abc import Mapping

import mujoco
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, ModelError


def lock_values(model: mujoco.MjModel, lock: Mapping[str, float | None]) -> dict[str, float]:
    """Joint name → value (rad or m) for every joint of ``lock``; None takes the default value.

    Raises:
        ModelError: a name is not a joint of ``model`` (the message lists the joints).
        InputError: a value is not a finite number, or lies outside its joint's range.
    """
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)]
    values: dict[str, float] = {}
    for name, value in lock.items():
        if name not in names:
            raise ModelError(f"cannot lock {name!r}: no such joint; the joints are {', '.join(map(str, names))}")
        j = names.index(name)
        lo, hi = model.jnt_range[j]
        if value is None:
            value = 0.0 if not model.jnt_limited[j] or lo <= 0.0 <= hi else 0.5 * (lo + hi)
        value = checks.real(value, f"lock value of {name}")
        if model.jnt_limited[j] and not lo <= value <= hi:
            raise InputError(f"cannot lock {name} at {value:g}: outside its range [{lo:g}, {hi:g}]; give a value "
                             "within it (a joint must never be frozen where it cannot go)")
        values[name] = value
    return values


def chain_locks(model: mujoco.MjModel, base: str, tip: str) -> dict[str, None]:
    """The joints to lock (at their defaults) so that only those between bodies ``base`` and
    ``tip`` move: the joints of the bodies below ``base`` down to and including ``tip``.

    Raises:
        ModelError: a body is unknown, or ``tip`` does not hang below ``base``.
    """
    ids = []
    for name in (base, tip):
        b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        if b < 0:
            bodies = ", ".join(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) or f"body#{i}"
                               for i in range(model.nbody))
            raise ModelError(f"chain {base}:{tip}: no body {name!r}; the bodies are {bodies}")
        ids.append(b)
    path, b = set(), ids[1]
    while b not in (ids[0], 0):
        path.add(b)
        b = int(model.body_parentid[b])
    if b != ids[0]:
        raise ModelError(f"chain {base}:{tip}: body {tip!r} does not hang below {base!r}; "
                         "give BASE:TIP with TIP a descendant of BASE")
    return {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j): None
            for j in range(model.njnt) if int(model.jnt_bodyid[j]) not in path}


def lock_joints(spec: mujoco.MjSpec, model: mujoco.MjModel, values: Mapping[str, float]) -> None:
    """Freeze the joints of ``values`` in ``spec`` at those values (rad or m).

    ``model`` is ``spec`` compiled with ``fusestatic`` off, so that its body poses are those of
    the spec's bodies relative to their spec parents (frames and alternative orientations resolved).
    Actuators of a locked joint go with it, keyframes too (their qpos has the old size), and an
    equality between two locked joints (a URDF ``<mimic>``) is deleted, as is a fixed tendon of
    locked joints only (a gripper's, as in MuJoCo Menagerie's arms) with its actuators.

    Raises:
        ModelError: an equality or a fixed tendon couples a locked joint to one that stays free.
    """
    if not values:
        return
    _drop_tendons(spec, model, values)
    _drop_couplings(spec, values)
    for b in {int(model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)]) for name in values}:
        _weld(spec, model, b, values)
    for key in list(spec.keys):
        spec.delete(key)


def _drop_couplings(spec: mujoco.MjSpec, values: Mapping[str, float]) -> None:
    for actuator in list(spec.actuators):
        if actuator.trntype == mujoco.mjtTrn.mjTRN_JOINT and actuator.target in values:
            spec.delete(actuator)
    for eq in list(spec.equalities):
        if eq.type != mujoco.mjtEq.mjEQ_JOINT or not {eq.name1, eq.name2} & set(values):
            continue
        free = [name for name in (eq.name1, eq.name2) if name and name not in values]
        if free:
            locked = next(name for name in (eq.name1, eq.name2) if name in values)
            raise ModelError(f"joint {free[0]!r} is coupled to the locked joint {locked!r} by equality "
                             f"{eq.name or '(unnamed)'!r} (a <mimic>): lock both ({free[0]},{locked})")
        spec.delete(eq)


def _drop_tendons(spec: mujoco.MjSpec, model: mujoco.MjModel, values: Mapping[str, float]) -> None:
    """Delete the fixed tendons made of locked joints only, with their actuators."""
    doomed = []
    for t, tendon in enumerate(spec.tendons):  # the spec's tendons are the model's, in order
        wraps = range(model.tendon_adr[t], model.tendon_adr[t] + model.tendon_num[t])
        joints = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, model.wrap_objid[w]) for w in wraps
                  if model.wrap_type[w] == mujoco.mjtWrap.mjWRAP_JOINT]
        locked = [name for name in joints if name in values]
        if not locked:
            continue
        free = [name for name in joints if name not in values]
        label = tendon.name or f"#{t}"
        if free:
            raise ModelError(f"tendon {label!r} couples the locked joint {locked[0]!r} to the free joint {free[0]!r}: "
                             f"lock both ({free[0]},{locked[0]}) or remove the tendon")
        doomed.append(tendon)
    names = {tendon.name for tendon in doomed}
    for actuator in list(spec.actuators):
        if actuator.trntype == mujoco.mjtTrn.mjTRN_TENDON and actuator.target in names:
            spec.delete(actuator)
    for tendon in doomed:
        spec.delete(tendon)


def _weld(spec: mujoco.MjSpec, model: mujoco.MjModel, b: int, values: Mapping[str, float]) -> None:
    """Move the locked joints' displacement of body ``b`` into its pose and delete the joints.

    A body's joints act in order, each a rigid motion Jᵢ about its anchor in the body frame:
    pose = P·J₁·J₂⋯. Locked motions are carried to the front, P·L₁⋯ , and a free joint that
    precedes a locked one L is conjugated by it (axis and anchor expressed after L), which leaves
    the product, and so the body's motion, unchanged.
    """
    pose = _transform(model.body_pos[b], model.body_quat[b])
    joints = range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])
    after = np.eye(4)  # the product of the locked motions that follow, applied from the end
    for j in reversed(joints):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name in values:
            after = _joint_motion(model, j, values[name] - model.qpos0[model.jnt_qposadr[j]]) @ after
            spec.delete(spec.joint(name))
        elif not np.allclose(after, np.eye(4)):
            inverse = np.linalg.inv(after)
            joint = spec.joint(name)
            joint.pos = inverse[:3, :3] @ model.jnt_pos[j] + inverse[:3, 3]
            joint.axis = inverse[:3, :3] @ model.jnt_axis[j]
    pose = pose @ after
    body = spec.body(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b))
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, pose[:3, :3].ravel())
    body.pos, body.quat = pose[:3, 3], quat
    body.alt.type = mujoco.mjtOrientation.mjORIENTATION_QUAT


def _transform(pos: np.ndarray, quat: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    t[:3, :3], t[:3, 3] = rot.reshape(3, 3), pos
    return t


def _joint_motion(model: mujoco.MjModel, j: int, displacement: float) -> np.ndarray:
    """(4, 4) rigid motion of joint ``j`` displaced by ``displacement`` from its reference, in
    its body's frame: a rotation about the axis through the anchor, or a translation along it."""
    axis, anchor = model.jnt_axis[j], model.jnt_pos[j]
    t = np.eye(4)
    if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
        t[:3, 3] = axis * displacement
        return t
    quat = np.empty(4)
    mujoco.mju_axisAngle2Quat(quat, axis, displacement)
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    t[:3, :3] = rot.reshape(3, 3)
    t[:3, 3] = anchor - t[:3, :3] @ anchor
    return t
