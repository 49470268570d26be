"""The arm's own MJCF as MuJoCo replays it: contacts off, friction loss matched to the dynamics'
Coulomb friction, and efforts mapped to actuator controls.

Replay reads the same file as :class:`~zonetraj.model.robot.Robot` (``robot.mujoco_model()``) and
changes only what replay must: contacts are disabled (zonetraj plans free-space motion; the
loader warned about geoms that can collide) and so are sensors (not used, and they cost time).

**Friction** (``friction="coulomb"``, the default): MuJoCo's friction loss is a soft constraint,
F·clamp((q̈ + b q̇)/(R F), −1, 1) (:mod:`zonetraj.model.passive`); with the default
``solreffriction`` (b ≈ 105 /s) and ``solimpfriction`` (R = 0.111·``dof_invweight0``) it applies
only part of F on light joints (on xArm7's joint 7, 0.28 of its 1 N·m in the inverse replay of
a TOPPRA law, whose track replay then drifts 0.26 rad; docs/replay.md). Each joint with friction loss then gets the
dynamics' own friction: ``solreffriction`` in its direct form with b = 1/ε
(ε = ``FRICTION_LOOKAHEAD_S``, the Coulomb term's lookahead) and a near-hard ``solimpfriction``
(R = 1e-4·``dof_invweight0``), so MuJoCo applies F·sgn(q̇ + ε q̈), the model's term.
``friction="file"`` keeps the file's own settings. Joint limits, the passive forces and the
actuators' force and control ranges stay as the file says.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import mujoco
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.passive import FRICTION_LOOKAHEAD_S
from zonetraj.model.robot import Robot

_JOINT_TRANSMISSIONS = (int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT))
ReplayFriction = Literal["coulomb", "file"]
REPLAY_FRICTIONS: tuple[str, ...] = get_args(ReplayFriction)
# solreffriction's direct form (−stiffness, −damping): only the damping b acts on a friction row.
COULOMB_SOLREF = (-1.0, -1 / FRICTION_LOOKAHEAD_S)
# A near-hard impedance: R = (1 − d)/d · dof_invweight0 with d = 0.9999 (tests/data/passive3.xml's).
COULOMB_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)


def replay_model(robot: Robot, timestep_s: float | None = None, *,
                 friction: ReplayFriction = "coulomb") -> mujoco.MjModel:
    """A fresh MjModel of the robot's file with contacts and sensors disabled; ``timestep_s``
    (s) replaces the model's ``option/timestep`` when given; ``friction`` "coulomb" gives every
    joint with friction loss the dynamics' Coulomb friction, "file" keeps the file's
    ``solreffriction``/``solimpfriction`` (module docstring)."""
    if friction not in REPLAY_FRICTIONS:
        raise InputError(f"friction {friction!r} is not one of {', '.join(REPLAY_FRICTIONS)}")
    model = robot.mujoco_model()
    if model.nq != robot.n or model.nv != robot.n:  # the loader admits hinge and slide joints only
        raise AssertionError(f"{robot.name}: nq = {model.nq}, nv = {model.nv} for {robot.n} joints")
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
    if timestep_s is not None:
        if not 0 < checks.real(timestep_s, "timestep_s") <= 0.1:
            raise InputError(f"timestep {timestep_s} s must be in (0, 0.1]")
        model.opt.timestep = timestep_s
    if friction == "coulomb":
        frictional = model.dof_frictionloss > 0
        model.dof_solref[frictional] = COULOMB_SOLREF
        model.dof_solimp[frictional] = COULOMB_SOLIMP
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
