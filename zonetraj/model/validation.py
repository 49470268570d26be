"""The numbers of a compiled model, checked when it is loaded: finite and within an arm's scale.

MuJoCo compiles NaN, inf and absurd magnitudes without complaint; zonetraj would then fail
far from the cause (an SVD that does not converge, IPOPT's Invalid_Number_Detected) or give
wrong numbers. Each number the dynamics read is checked here, and the first bad one is
refused with a :class:`ModelError` naming the field, the body or joint, and the fix.

The bounds are far beyond any real arm — they catch NaN, inf, overflow (mass 1e300) and typos
of many orders of magnitude, not unusual designs:

- positions (body and inertial frames, joint anchors, joint ranges and spring references):
  |x| ≤ 1e6 m or rad — a double still resolves 1.2e-10 there, finer than every tolerance
  zonetraj applies (1e-6 on joint ranges, IPOPT's 1e-8);
- masses ≤ 1e6 kg (a thousand tonnes), inertias and armatures ≤ 1e18 kg·m² (that mass at
  1e6 m), damping, stiffness and friction loss, and actuators' gear, gain, force and control
  ranges ≤ 1e18 in their units;
- gravity |g| ≤ 1e3 m/s² (a hundred times Earth's).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np

from zonetraj.errors import ModelError

POSITION_MAX = 1e6  # m or rad
MASS_MAX_KG = 1e6
INERTIA_MAX = MASS_MAX_KG * POSITION_MAX**2  # kg·m²; also the bound of the passive and actuator coefficients
GRAVITY_MAX_M_S2 = 1e3


def check_numbers(model: mujoco.MjModel, path: Path) -> None:
    """Raise ModelError for the first non-finite or out-of-scale number of ``model`` that the
    dynamics read (module docstring), naming it, its body or joint, and the fix."""
    for problem in _problems(model):
        raise ModelError(f"model {path}: {problem}")


def _format(values: np.ndarray) -> str:
    return "[" + ", ".join(f"{v:g}" for v in np.atleast_1d(values)) + "]"


def _problem(owner: str, field: str, values: np.ndarray, unit: str, bound: float | None,
             attribute: str) -> str | None:
    """The refusal for one field, or None when its values are finite and within ±bound."""
    values = np.asarray(values, dtype=float)
    shown = f"{owner} {field} {_format(values)}{' ' + unit if unit else ''}"
    if not np.all(np.isfinite(values)):
        return f"{shown} is not finite: give finite numbers in its {attribute}"
    if bound is not None and np.abs(values).max(initial=0.0) > bound:
        return f"{shown} is out of scale: give {attribute} within ±{bound:g}{' ' + unit if unit else ''}"
    return None


def _problems(model: mujoco.MjModel) -> Iterator[str]:
    obj = mujoco.mjtObj
    fields: list[tuple[str, np.ndarray, str, float | None, str]]  # _problem's arguments after the owner
    gravity = _problem("option", "gravity", model.opt.gravity, "m/s²", GRAVITY_MAX_M_S2, 'gravity="x y z"')
    if gravity:
        yield gravity
    for b in range(1, model.nbody):
        owner = f"body {mujoco.mj_id2name(model, obj.mjOBJ_BODY, b) or f'body#{b}'!r}"
        fields = [("pos", model.body_pos[b], "m", POSITION_MAX, 'pos="x y z"'),
                  ("orientation (quat)", model.body_quat[b], "", None, "quat=, euler=, axisangle= or xyaxes="),
                  ("centre of mass", model.body_ipos[b], "m", POSITION_MAX, '<inertial pos="x y z">'),
                  ("inertia orientation (quat)", model.body_iquat[b], "", None, "<inertial quat=> or fullinertia="),
                  ("mass", model.body_mass[b], "kg", MASS_MAX_KG, "<inertial mass=> (or its geoms' density)"),
                  ("principal inertia", model.body_inertia[b], "kg·m²", INERTIA_MAX,
                   "<inertial diaginertia=> or fullinertia=")]
        yield from filter(None, (_problem(owner, *field) for field in fields))
    for j in range(model.njnt):
        owner = f"joint {mujoco.mj_id2name(model, obj.mjOBJ_JOINT, j) or f'joint#{j}'!r}"
        slide = int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE)
        unit, dof, qpos = ("m" if slide else "rad"), model.jnt_dofadr[j], model.jnt_qposadr[j]
        fields = [("anchor (pos)", model.jnt_pos[j], "m", POSITION_MAX, 'pos="x y z"'),
                  ("axis", model.jnt_axis[j], "", None, 'axis="x y z"'),
                  ("ref", model.qpos0[qpos], unit, POSITION_MAX, "ref="),
                  ("springref", model.qpos_spring[qpos], unit, POSITION_MAX, "springref="),
                  ("armature", model.dof_armature[dof], "kg" if slide else "kg·m²", INERTIA_MAX, "armature="),
                  ("damping", model.dof_damping[dof], "N·s/m" if slide else "N·m·s/rad", INERTIA_MAX, "damping="),
                  ("stiffness", model.jnt_stiffness[j], "N/m" if slide else "N·m/rad", INERTIA_MAX, "stiffness="),
                  ("frictionloss", model.dof_frictionloss[dof], "N" if slide else "N·m", INERTIA_MAX,
                   "frictionloss=")]
        if model.jnt_limited[j]:
            fields.insert(2, ("range", model.jnt_range[j], unit, POSITION_MAX, 'a finite range="lo hi"'))
        yield from filter(None, (_problem(owner, *field) for field in fields))
    for a in range(model.nu):
        owner = f"actuator {mujoco.mj_id2name(model, obj.mjOBJ_ACTUATOR, a) or f'actuator#{a}'!r}"
        fields = [("gear", model.actuator_gear[a], "", INERTIA_MAX, "gear="),
                  ("gain", model.actuator_gainprm[a, 0], "", INERTIA_MAX, "gain= (or kp=, kv=)")]
        if model.actuator_forcelimited[a]:
            fields.append(("forcerange", model.actuator_forcerange[a], "", INERTIA_MAX,
                           'forcerange="lo hi" (or forcelimited="false" for no limit)'))
        if model.actuator_ctrllimited[a]:
            fields.append(("ctrlrange", model.actuator_ctrlrange[a], "", INERTIA_MAX,
                           'ctrlrange="lo hi" (or ctrllimited="false")'))
        yield from filter(None, (_problem(owner, *field) for field in fields))
