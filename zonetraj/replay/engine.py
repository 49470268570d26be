"""The arm's own MJCF as MuJoCo replays it: contacts off, and efforts mapped to actuator controls.

Replay reads the same file as :class:`~zonetraj.model.robot.Robot` (``robot.mujoco_model()``) and
changes only what replay must: contacts are disabled (zonetraj plans free-space motion; the
loader warned about geoms that can collide) and so are sensors (not used, and they cost time).
Joint limits, friction loss and the actuators' force and control ranges stay as the file says.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from zonetraj.errors import InputError
from zonetraj.model.robot import Robot

_JOINT_TRANSMISSIONS = (int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT))


def replay_model(robot: Robot, timestep_s: float | None = None) -> mujoco.MjModel:
    """A fresh MjModel of the robot's file with contacts and sensors disabled; ``timestep_s``
    (s) replaces the model's ``option/timestep`` when given."""
    model = robot.mujoco_model()
    if model.nq != robot.n or model.nv != robot.n:  # the loader admits hinge and slide joints only
        raise AssertionError(f"{robot.name}: nq = {model.nq}, nv = {model.nv} for {robot.n} joints")
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    if timestep_s is not None:
        if not (np.isfinite(timestep_s) and 0 < timestep_s <= 0.1):
            raise InputError(f"timestep {timestep_s} s must be in (0, 0.1]")
        model.opt.timestep = timestep_s
    return model


@dataclass(frozen=True)
class Actuation:
    """How joint efforts τ (n,) become the controls of the joints' actuators.

    Each joint j is driven by one actuator ``actuator[j]`` with a joint transmission, fixed gain
    and no activation dynamics; MuJoCo applies the generalized force
    gear·(gain·ctrl + b₀ + b₁·gear·q + b₂·gear·q̇) (b = the affine bias; 0 for a motor), so

        ctrl = (τ/gear − b₀ − b₁·gear·q − b₂·gear·q̇) / gain,

    and MuJoCo then clamps ctrl to ctrlrange, the actuator force to forcerange and the joint's
    total to actuatorfrcrange. Arrays (n,): ``gear``, ``gain``, ``bias`` (n, 3).
    """

    actuator: np.ndarray
    gear: np.ndarray
    gain: np.ndarray
    bias: np.ndarray

    @classmethod
    def of(cls, robot: Robot, model: mujoco.MjModel) -> Actuation:
        """The actuation of every joint; InputError naming the joint or actuator that cannot be
        driven this way, with the fix."""
        fixed, no_dynamics = int(mujoco.mjtGain.mjGAIN_FIXED), int(mujoco.mjtDyn.mjDYN_NONE)
        biases = (int(mujoco.mjtBias.mjBIAS_NONE), int(mujoco.mjtBias.mjBIAS_AFFINE))
        found = []
        for j, name in enumerate(robot.joint_names):
            drives = [a for a in range(model.nu) if int(model.actuator_trntype[a]) in _JOINT_TRANSMISSIONS
                      and int(model.actuator_trnid[a, 0]) == j]
            if len(drives) != 1:
                what = "no actuator" if not drives else f"{len(drives)} actuators"
                raise InputError(f"joint {name!r} has {what}: track replay applies each joint's effort through one "
                                 f"actuator; give it one, e.g. <motor joint=\"{name}\" forcerange=\"-L L\"/>")
            a = drives[0]
            label = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, a) or f"actuator#{a}"
            simple = (int(model.actuator_gaintype[a]) == fixed and model.actuator_gainprm[a, 0] != 0
                      and int(model.actuator_biastype[a]) in biases and int(model.actuator_dyntype[a]) == no_dynamics
                      and model.actuator_delay[a] == 0 and model.actuator_gear[a, 0] != 0)
            if not simple:
                raise InputError(f"actuator {label!r} of joint {name!r} has activation dynamics, a delay, a gain that "
                                 "is not fixed or zero gear: track replay needs efforts that map to controls at once; "
                                 "replace it with a <motor> (or <position>/<velocity>) actuator")
            found.append(a)
        actuator = np.array(found, dtype=int)
        biased = np.array([int(model.actuator_biastype[a]) == biases[1] for a in actuator])
        return cls(actuator=actuator, gear=model.actuator_gear[actuator, 0].copy(),
                   gain=model.actuator_gainprm[actuator, 0].copy(),
                   bias=model.actuator_biasprm[actuator, :3] * biased[:, None])

    def affine(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(c_τ, c₀, c_q, c_q̇), each (n,), with ctrl = c_τ·τ + c₀ + c_q·q + c_q̇·q̇."""
        scale = 1 / (self.gear * self.gain)
        return (scale, -self.bias[:, 0] / self.gain, -self.bias[:, 1] * self.gear / self.gain,
                -self.bias[:, 2] * self.gear / self.gain)
