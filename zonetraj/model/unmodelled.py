"""What zonetraj's dynamics do not model, found by name when a model is loaded.

Refused with a :class:`ModelError` — parts that change the arm's free-space dynamics, so every
τ, energy and plan would silently be wrong: active equality constraints, tendons that act
(stiffness, damping, friction, armature, limits or an actuator), gravity compensation, fluid
forces, nonlinear or plastic springs and dampers, flexes and engine plugins. (MuJoCo itself
refuses actuator armature and damping on transmissions other than joints and tendons.)

Warned about on the ``zonetraj`` logger — parts that leave free-space motion alone, so the model
stays usable: geoms that can collide (zonetraj plans no contacts, and replay disables them),
inactive equality constraints, tendons that exert no force, and actuators without a joint
transmission (they set no effort limit and replay leaves their controls at 0).
"""

from __future__ import annotations

import itertools
import logging
from pathlib import Path

import mujoco
import numpy as np

from zonetraj.errors import ModelError

_log = logging.getLogger(__name__)

_NAMES_SHOWN = 6


def _name(model: mujoco.MjModel, kind: mujoco.mjtObj, index: int) -> str:
    label = kind.name.removeprefix("mjOBJ_").lower()
    return mujoco.mj_id2name(model, kind, index) or f"{label}#{index}"


def _listing(names: list[str]) -> str:
    shown = ", ".join(repr(n) for n in names[:_NAMES_SHOWN])
    return shown + (f" and {len(names) - _NAMES_SHOWN} more" if len(names) > _NAMES_SHOWN else "")


def check_modelled(model: mujoco.MjModel, path: Path) -> None:
    """Raise ModelError for the first refused part of ``model`` (module docstring), naming it
    and the fix; log one warning per kind of ignored part."""
    for problem in _refused(model):
        raise ModelError(f"model {path}: {problem}")
    for warning in _ignored(model):
        _log.warning("model %s: %s", path.name, warning)


def _refused(model: mujoco.MjModel) -> list[str]:
    obj = mujoco.mjtObj
    problems = []
    for e in range(model.neq):
        if model.eq_active0[e]:
            kind = mujoco.mjtEq(model.eq_type[e]).name.removeprefix("mjEQ_").lower()
            fix = "remove it, or give it active=\"false\""
            if int(model.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT):  # a URDF <mimic> becomes one
                joints = [_name(model, obj.mjOBJ_JOINT, int(j)) for j in (model.eq_obj1id[e], model.eq_obj2id[e])
                          if j >= 0]
                fix = f"lock its joints with --lock {','.join(joints)} (Python: load_robot(..., lock=...)), or {fix}"
            problems.append(f"equality constraint {_name(model, obj.mjOBJ_EQUALITY, e)!r} ({kind}) couples the "
                            f"motion, which zonetraj's dynamics do not model: {fix}")
    for t, actions in _tendon_actions(model).items():
        if actions:
            problems.append(f"tendon {_name(model, obj.mjOBJ_TENDON, t)!r} has {' and '.join(actions)}, which "
                            "zonetraj's dynamics do not model: remove the tendon (or those attributes)")
    bodies = [_name(model, obj.mjOBJ_BODY, b) for b in range(model.nbody) if model.body_gravcomp[b] != 0]
    if bodies:
        problems.append(f"bodies {_listing(bodies)} have gravcomp, which zonetraj's gravity term G does not model: "
                        "remove gravcomp (zonetraj reports the effort that holds the arm against gravity)")
    if model.opt.density != 0 or model.opt.viscosity != 0:
        problems.append(f"fluid forces (option density = {model.opt.density:g}, viscosity = {model.opt.viscosity:g}) "
                        "are not modelled: set density=\"0\" viscosity=\"0\" in <option>")
    nonlinear = [_name(model, obj.mjOBJ_JOINT, j) for j in range(model.njnt)
                 if np.any(model.jnt_stiffnesspoly[j]) or np.any(model.dof_dampingpoly[model.jnt_dofadr[j]])
                 or model.jnt_springyield[j] != 0 or model.jnt_plasticadr[j] >= 0]
    if nonlinear:
        problems.append(f"joints {_listing(nonlinear)} have nonlinear or plastic springs or dampers, which zonetraj "
                        "does not model (only linear stiffness and damping): remove those attributes")
    if model.nflex or model.nplugin:
        problems.append(f"the model has {model.nflex} flexes and {model.nplugin} engine plugins, which zonetraj's "
                        "rigid-arm dynamics do not model: remove them")
    return problems


def _tendon_actions(model: mujoco.MjModel) -> dict[int, list[str]]:
    """Per tendon, what it has that would act on the arm (empty: it only measures a length)."""
    driven = model.actuator_trnid[model.actuator_trntype == int(mujoco.mjtTrn.mjTRN_TENDON), 0]
    return {t: [what for what, acts in (
        ("stiffness", model.tendon_stiffness[t] != 0 or np.any(model.tendon_stiffnesspoly[t])),
        ("damping", model.tendon_damping[t] != 0 or np.any(model.tendon_dampingpoly[t])),
        ("frictionloss", model.tendon_frictionloss[t] != 0), ("armature", model.tendon_armature[t] != 0),
        ("a range", model.tendon_limited[t]), ("an actuator", np.any(driven == t))) if acts]
        for t in range(model.ntendon)}


def _ignored(model: mujoco.MjModel) -> list[str]:
    obj = mujoco.mjtObj
    warnings = []
    colliding = _colliding_geoms(model)
    if colliding:
        warnings.append(f"geoms {_listing([_name(model, obj.mjOBJ_GEOM, g) for g in colliding])} can collide: "
                        "zonetraj does not model contacts (motions are planned in free space) and replay disables "
                        "them; give the geoms contype=\"0\" conaffinity=\"0\" to silence this")
    inactive = [_name(model, obj.mjOBJ_EQUALITY, e) for e in range(model.neq) if not model.eq_active0[e]]
    if inactive:
        warnings.append(f"inactive equality constraints {_listing(inactive)} are ignored (zonetraj never activates "
                        "them)")
    inert = [_name(model, obj.mjOBJ_TENDON, t) for t, actions in _tendon_actions(model).items() if not actions]
    if inert:
        warnings.append(f"tendons {_listing(inert)} exert no force (no stiffness, damping, friction, range or "
                        "actuator) and are ignored")
    joint_trn, tendon_trn = int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_TENDON)
    other = [_name(model, obj.mjOBJ_ACTUATOR, a) for a in range(model.nu)
             if int(model.actuator_trntype[a]) not in (joint_trn, tendon_trn)]
    if other:
        warnings.append(f"actuators {_listing(other)} do not drive a joint directly: zonetraj ignores them (they set "
                        "no effort limit, and replay leaves their controls at 0)")
    return warnings


def _colliding_geoms(model: mujoco.MjModel) -> list[int]:
    """Geoms in some pair MuJoCo would test for contact: explicit <pair>s, and geoms of bodies
    that are not welded together, not parent and child (MuJoCo filters those by default), not
    excluded, whose contype/conaffinity bits match."""
    if model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_CONTACT):
        return []
    found = {int(g) for pair in zip(model.pair_geom1, model.pair_geom2) for g in pair}
    weld = model.body_weldid
    excluded = set(model.exclude_signature.tolist())
    filter_parent = not model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_FILTERPARENT)
    candidates = [g for g in range(model.ngeom) if model.geom_contype[g] or model.geom_conaffinity[g]]
    for a, b in itertools.combinations(candidates, 2):
        body_a, body_b = int(weld[model.geom_bodyid[a]]), int(weld[model.geom_bodyid[b]])
        if body_a == body_b:
            continue
        parent_a, parent_b = int(weld[model.body_parentid[body_a]]), int(weld[model.body_parentid[body_b]])
        if filter_parent and body_a != 0 and body_b != 0 and (parent_a == body_b or parent_b == body_a):
            continue
        low, high = min(body_a, body_b), max(body_a, body_b)
        if (low << 16) + high in excluded:
            continue
        if (model.geom_contype[a] & model.geom_conaffinity[b]) or (model.geom_contype[b] & model.geom_conaffinity[a]):
            found.update((a, b))
    return sorted(found)
