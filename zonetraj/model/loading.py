"""Loading an arm: an MJCF or URDF model → :class:`~zonetraj.model.robot.Robot`.

MuJoCo compiles the file (so includes, defaults, ``fromto`` geoms and inertia inference all
behave exactly as in the simulator; a URDF without its meshes, :mod:`zonetraj.model.urdf`), with
the joints of ``lock`` frozen into the chain (:mod:`zonetraj.model.locking`), and zonetraj reads
the compiled ``MjModel`` into the Robot's plain numpy data.

Conventions: lengths in m, angles in rad, masses in kg, inertias in kg·m², forces in N and
torques in N·m; the configuration q is the vector of MuJoCo's ``qpos`` for the arm's joints.
"""

from __future__ import annotations

import contextlib
import itertools
import logging
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from zonetraj.errors import InputError, ModelError
from zonetraj.model.builtin import builtin_model_path, builtin_models
from zonetraj.model.locking import chain_locks, lock_joints, lock_values
from zonetraj.model.real_arms import REAL_ARMS, real_arm_path
from zonetraj.model.robot import Joint, JointType, Link, Robot
from zonetraj.model.unmodelled import check_modelled
from zonetraj.model.urdf import is_urdf, read_urdf
from zonetraj.model.validation import check_numbers

_log = logging.getLogger(__name__)


def resolve_model_path(path_or_name: str | Path) -> Path:
    """The file behind a built-in name (``"rpr3"``), a named real arm (``"panda"``) or a path.

    Raises:
        InputError: ``path_or_name`` is neither a str nor a Path.
        ModelError: there is no such file, a real arm's package is not installed, or the path of
            an MJCF file is not UTF-8 (MuJoCo reads only UTF-8 paths; a URDF is read by Python).
    """
    if not isinstance(path_or_name, (str, Path)):
        raise InputError(f"a model is a file path or a name, got {type(path_or_name).__name__} {path_or_name!r}: "
                         f"give an MJCF or URDF path or one of {', '.join(builtin_models())}")
    name = str(path_or_name)
    if name in builtin_models():
        return builtin_model_path(name)
    if name in REAL_ARMS:
        return real_arm_path(name)
    path = Path(path_or_name)
    if not path.is_file():
        names = ", ".join([*builtin_models(), *REAL_ARMS])
        raise ModelError(f"model {name!r} not found: give an MJCF or URDF file path or a model name ({names})")
    if not mujoco_can_open(path) and not is_urdf(path):
        raise ModelError(f"model path {name!r} is not UTF-8, which MuJoCo needs to open an MJCF file: rename the "
                         "file (or its folder) in UTF-8")
    return path


def mujoco_can_open(path: str | Path) -> bool:
    """Whether MuJoCo can open ``path`` by name: the name is UTF-8 (Python reads a byte that is
    not as a lone surrogate, which MuJoCo's bindings cannot pass on)."""
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def load_robot(path_or_name: str | Path, *, lock: Mapping[str, float | None] | None = None,
               chain: tuple[str, str] | None = None) -> Robot:
    """Read a serial arm from an MJCF or URDF file, a built-in name (``"rpr3"``, ``"chain7"``, …)
    or a named real arm (``"panda"``, ``"ur5"``, …; the extra ``zonetraj[arms]``).

    Args:
        lock: joint name → value (rad or m) of joints to freeze into the chain; None takes the
            default (0, or the middle of the range when 0 is outside it). A named arm's gripper
            joints are locked by default; these entries add to or override them.
        chain: (base body, tip body): only the joints between them move, every other joint is
            locked at its default (``lock`` still sets values).

    Raises:
        InputError: ``path_or_name`` is neither a str nor a Path.
        ModelError: the file does not parse, holds a non-finite or out-of-scale number
            (:mod:`zonetraj.model.validation`), or the model is not a serial chain of hinge and
            slide joints (free or ball joints, branching, no joints), or has parts the dynamics
            do not model (:mod:`zonetraj.model.unmodelled`), or a locked joint or chain body
            does not exist; the message names the body or joint at fault.
    """
    if lock is not None and not isinstance(lock, Mapping):
        raise InputError(f"lock must be a mapping joint name → value or None, got {type(lock).__name__} {lock!r}")
    if chain is not None and not (isinstance(chain, tuple) and len(chain) == 2 and all(isinstance(b, str)
                                                                                       for b in chain)):
        raise InputError(f"chain must be a (base body, tip body) tuple of names, got {chain!r}")
    path = resolve_model_path(path_or_name)
    arm = REAL_ARMS.get(str(path_or_name))
    wanted = {**dict.fromkeys(arm.locked if arm else ()), **(lock or {})}
    compiled = compile_model(path, wanted, chain)
    if compiled.dropped:
        _log.info("model %s: removed %d <visual>/<collision> elements (the dynamics need only <inertial>)",
                  path.name, compiled.dropped)
    return robot_from_mjmodel(compiled.model, path, velocity_limits=compiled.velocity_limits, locked=compiled.locked)


@dataclass(frozen=True)
class CompiledModel:
    """A compiled model, the values (rad or m) of the joints it froze, the URDF's velocity
    limits (joint name → rad/s or m/s) and how many URDF geometry elements were dropped."""

    model: mujoco.MjModel
    locked: dict[str, float]
    velocity_limits: dict[str, float]
    dropped: int
    spec: mujoco.MjSpec | None = None  # the edited spec it was compiled from (compile_model's ``edit``)


def compile_model(path: Path, lock: Mapping[str, float | None], chain: tuple[str, str] | None = None, *,
                  edit: Callable[[mujoco.MjSpec], None] | None = None) -> CompiledModel:
    """Compile ``path`` (MJCF, or URDF without its geometry) with the joints of ``lock`` and
    those off ``chain`` frozen (values: :func:`load_robot`), then changed by ``edit`` (which
    edits the spec in place; the result keeps the spec, e.g. to write it as MJCF); raises
    ModelError if MuJoCo cannot."""
    try:
        with _mujoco_warnings_logged(path):
            urdf = read_urdf(path) if is_urdf(path) else None
            values: dict[str, float] = {}
            if urdf is None and not (lock or chain or edit):
                # MjModel reads any file name; MjSpec.from_file picks its decoder by the extension.
                return CompiledModel(model=mujoco.MjModel.from_xml_path(str(path)), locked=values,
                                     velocity_limits={}, dropped=0)
            spec = mujoco.MjSpec.from_string(urdf.xml) if urdf else mujoco.MjSpec.from_file(str(path))
            if urdf:
                _add_motors(spec)
            if lock or chain:
                # Body poses relative to the spec's own parents: no fixed body fused away yet.
                fuse, spec.compiler.fusestatic = spec.compiler.fusestatic, False
                unlocked = spec.compile()
                spec.compiler.fusestatic = fuse
                values = lock_values(unlocked, {**(chain_locks(unlocked, *chain) if chain else {}), **lock})
                lock_joints(spec, unlocked, values)
            if edit is not None:
                edit(spec)
            model = spec.compile()
    except ValueError as exc:
        detail = " ".join(str(exc).split())
        raise ModelError(f"cannot read model {path}: {detail}") from exc
    return CompiledModel(model=model, locked=values, velocity_limits=urdf.velocity_limits if urdf else {},
                         dropped=urdf.dropped if urdf else 0, spec=spec if edit is not None else None)


def _add_motors(spec: mujoco.MjSpec) -> None:
    """A motor (gear 1, unlimited control) on every moving joint of a URDF, which declares none:
    MuJoCo's track replay drives each joint through one. The URDF's ``<limit effort>`` stays the
    joint's actuator force range, so it still bounds the effort."""
    for joint in spec.joints:
        if joint.type in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            spec.add_actuator(name=f"motor_{joint.name}", target=joint.name, trntype=mujoco.mjtTrn.mjTRN_JOINT)


@contextlib.contextmanager
def _mujoco_warnings_logged(path: Path) -> Iterator[None]:
    """Route MuJoCo's warnings to the ``zonetraj`` logger while the block runs: by default
    MuJoCo prints them and appends them to MUJOCO_LOG.TXT in the working directory."""
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(lambda text: _log.warning("model %s: MuJoCo: %s", path.name, text))
    try:
        yield
    finally:
        mujoco.set_mju_user_warning(previous)


def robot_from_mjmodel(model: mujoco.MjModel, path: Path, *, velocity_limits: Mapping[str, float] | None = None,
                       locked: Mapping[str, float] | None = None) -> Robot:
    """Extract the chain from a compiled MuJoCo model (see :func:`load_robot`).

    ``velocity_limits`` (joint name → rad/s or m/s) are the URDF's; ``locked`` the joints of the
    file that ``model`` has frozen (they identify the model in :attr:`Robot.model_hash`).
    """
    body_name = lambda b: mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or f"body#{b}"
    joint_name = lambda j: mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint#{j}"

    if model.njnt == 0:
        raise ModelError(f"model {path} has no joints: an arm needs at least one hinge or slide joint")
    check_numbers(model, path)
    types: dict[int, JointType] = {int(mujoco.mjtJoint.mjJNT_HINGE): "hinge", int(mujoco.mjtJoint.mjJNT_SLIDE): "slide"}
    for j in range(model.njnt):
        if int(model.jnt_type[j]) not in types:
            kind = mujoco.mjtJoint(model.jnt_type[j]).name.removeprefix("mjJNT_").lower()
            raise ModelError(f"joint {joint_name(j)!r} of body {body_name(model.jnt_bodyid[j])!r} is a {kind} joint: "
                             "zonetraj supports hinge and slide joints only (split it into 1-DOF joints)")
    _check_serial(model, body_name)
    check_modelled(model, path)
    passive = _passive_parameters(model)

    joints: list[Joint] = []
    links: list[Link] = []
    link_of_body = {0: -1}
    for b in range(1, model.nbody):
        ids = range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])
        first = len(joints)
        for j in ids:
            lo, hi = (model.jnt_range[j] if model.jnt_limited[j] else (-np.pi, np.pi))
            if not model.jnt_limited[j] and int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_SLIDE):
                raise ModelError(f"slide joint {joint_name(j)!r} has no range: set range=\"lo hi\" (m) on it, "
                                 "the workspace box needs finite bounds")
            joints.append(Joint(name=joint_name(j), type=types[int(model.jnt_type[j])], body=len(links),
                                axis=model.jnt_axis[j].copy(), anchor=model.jnt_pos[j].copy(),
                                ref=float(model.qpos0[model.jnt_qposadr[j]]), range=(float(lo), float(hi)),
                                **{key: float(values[j]) for key, values in passive.items()}))
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, model.body_quat[b])
        irot = np.empty(9)
        mujoco.mju_quat2Mat(irot, model.body_iquat[b])
        principal = irot.reshape(3, 3)  # the inertia's principal axes in the body frame
        link_of_body[b] = len(links)
        links.append(Link(name=body_name(b), parent=link_of_body[int(model.body_parentid[b])],
                          pos=model.body_pos[b].copy(), rot=rot.reshape(3, 3),
                          joints=tuple(range(first, len(joints))), mass=float(model.body_mass[b]),
                          com=model.body_ipos[b].copy(),
                          inertia=principal @ np.diag(model.body_inertia[b]) @ principal.T))
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_MODEL, 0) or path.stem
    gravity = np.zeros(3) if _disabled(model, mujoco.mjtDisableBit.mjDSBL_GRAVITY) else model.opt.gravity.copy()
    velocity = np.array([(velocity_limits or {}).get(j.name, np.inf) for j in joints])
    return Robot(path=path, links=tuple(links), joints=tuple(joints), gravity=gravity,
                 effort_limits=_effort_limits(model), name=name, velocity_limits=velocity, locked=locked)


def _disabled(model: mujoco.MjModel, flag: mujoco.mjtDisableBit) -> bool:
    return bool(model.opt.disableflags & int(flag))


def _passive_parameters(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    """Per joint (njnt,): armature, damping, stiffness, springref and frictionloss as MuJoCo
    applies them — the joint's own plus its actuators' armature and damping times gear², and 0
    where the model's option flags disable springs, dampers, friction loss or all constraints."""
    dof, qpos = model.jnt_dofadr, model.jnt_qposadr
    armature, damping = model.dof_armature[dof].copy(), model.dof_damping[dof].copy()
    for a in range(model.nu):
        if int(model.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_JOINT):
            j, gear = int(model.actuator_trnid[a, 0]), float(model.actuator_gear[a, 0])
            armature[j] += model.actuator_armature[a] * gear**2
            damping[j] += model.actuator_damping[a] * gear**2
    flags = mujoco.mjtDisableBit
    friction_off = _disabled(model, flags.mjDSBL_FRICTIONLOSS) or _disabled(model, flags.mjDSBL_CONSTRAINT)
    return {"armature": armature,
            "damping": damping * (not _disabled(model, flags.mjDSBL_DAMPER)),
            "stiffness": model.jnt_stiffness * (not _disabled(model, flags.mjDSBL_SPRING)),
            "springref": model.qpos_spring[qpos].copy(),
            "frictionloss": model.dof_frictionloss[dof] * (not friction_off)}


def _check_serial(model: mujoco.MjModel, body_name) -> None:
    """Raise unless the bodies that carry joints form one chain from the base outwards.

    Bodies without joints (welded tools, covers) may hang anywhere: they only add mass. The
    error names the joints on both sides of the fork and the two ways on: lock one side, or
    cut a chain out of the tree.
    """
    moving = [b for b in range(1, model.nbody) if model.body_jntnum[b] > 0]
    for parent_body, child_body in itertools.pairwise(moving):
        ancestors = _ancestors(model, parent_body)
        if parent_body in _ancestors(model, child_body):
            continue
        fork = next(b for b in _ancestors(model, child_body) if b in ancestors)
        sides = [_joints_below(model, b, fork) for b in (parent_body, child_body)]
        raise ModelError(f"body {body_name(child_body)!r} branches off the chain at {body_name(fork)!r} "
                         f"(it is not a descendant of {body_name(parent_body)!r}; joints {', '.join(sides[0])} on one "
                         f"side, {', '.join(sides[1])} on the other): "
                         f"zonetraj supports serial arms only; lock one side (--lock {','.join(sides[1])}, Python: "
                         "load_robot(..., lock={...})) or cut a serial chain out of the tree (--chain BASE:TIP, "
                         "Python: load_robot(..., chain=(base, tip)))")


def _ancestors(model: mujoco.MjModel, body: int) -> list[int]:
    """``body``'s ancestors, nearest first, down to the world body (0)."""
    chain = []
    while body != 0:
        body = int(model.body_parentid[body])
        chain.append(body)
    return chain


def _joints_below(model: mujoco.MjModel, body: int, fork: int) -> list[str]:
    """Names of the joints in the subtree of ``fork``'s child that holds ``body``."""
    side = [body, *_ancestors(model, body)]
    top = side[side.index(fork) - 1]
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) or f"joint#{j}" for j in range(model.njnt)
            if top in (b := int(model.jnt_bodyid[j]), *_ancestors(model, b))]


def _effort_limits(model: mujoco.MjModel) -> np.ndarray:
    """(njnt,) effort limit per joint from its actuators: |gear|·forcerange, else |gear|·ctrlrange for
    a motor, capped by the joint's own actuatorfrcrange; inf where nothing limits it."""
    limits = np.full(model.njnt, np.inf)
    joint_trn = int(mujoco.mjtTrn.mjTRN_JOINT)
    for a in range(model.nu):
        if int(model.actuator_trntype[a]) != joint_trn:
            continue
        j = int(model.actuator_trnid[a, 0])
        gear = abs(float(model.actuator_gear[a, 0]))
        if model.actuator_forcelimited[a]:
            bound = np.abs(model.actuator_forcerange[a]).max()
        elif (model.actuator_ctrllimited[a] and int(model.actuator_gaintype[a]) == int(mujoco.mjtGain.mjGAIN_FIXED)
              and int(model.actuator_biastype[a]) == int(mujoco.mjtBias.mjBIAS_NONE)):  # a motor, not a servo
            bound = np.abs(model.actuator_ctrlrange[a]).max() * abs(float(model.actuator_gainprm[a, 0]))
        else:
            continue
        limits[j] = min(limits[j], gear * bound)
    for j in range(model.njnt):
        if model.jnt_actfrclimited[j]:
            limits[j] = min(limits[j], np.abs(model.jnt_actfrcrange[j]).max())
    return limits
