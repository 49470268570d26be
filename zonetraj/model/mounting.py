"""An arm as a cell mounts it: its base placed in the world (position and roll–pitch–yaw), a tool
point added as a site, and a payload folded into a body's inertia, written as one MJCF file.

Each change is made on the model's MjSpec (a URDF's or named arm's included, with its locked
joints already frozen), and the result is written as MJCF and loaded from that file, so the
dynamics, MuJoCo's replay and every law's model hash agree on the same arm. A URDF's velocity
limits, which MJCF cannot hold, are carried over to the Robot. MjSpec.to_xml writes numbers to 6
significant digits: what the mounting sets (the base's frame, the tool site's position, the
payload body's inertia) is written again in full (``repr``, read back exactly), while the rest of
the source (its joint ranges, other bodies' masses and poses) differs from its file by up to
~1e-6 relative; everything downstream reads the written file.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.errors import InputError
from zonetraj.model.loading import compile_model, resolve_model_path, robot_from_mjmodel
from zonetraj.model.real_arms import REAL_ARMS
from zonetraj.model.robot import Robot

TOOL_SITE = "cell_tool"  # the site a tool offset adds
BASE_FRAME = "cell_base"  # the frame the base pose puts the arm in


@dataclass(frozen=True)
class Mounting:
    """How the arm is mounted. ``base_xyz`` (m) and ``base_rpy`` (rad, roll about x, pitch about
    y, yaw about z, applied in that order in the world frame): the pose of the model's world
    frame in the cell; ``tool_body`` and ``tool_offset`` (m, in that body's frame): a tool
    point added as the site :data:`TOOL_SITE`; ``payload_body``, ``payload_kg`` and
    ``payload_pos`` (m, that body's frame): a point mass folded into the body."""

    base_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_body: str | None = None
    tool_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    payload_body: str | None = None
    payload_kg: float = 0.0
    payload_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def changes_model(self) -> bool:
        return (any(self.base_xyz) or any(self.base_rpy) or self.tool_body is not None
                or (self.payload_body is not None and self.payload_kg > 0))


def rpy_quaternion(rpy: tuple[float, float, float]) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of the rotation Rz(yaw)·Ry(pitch)·Rx(roll)."""
    quat = np.array([1.0, 0.0, 0.0, 0.0])
    for axis, angle in zip(np.eye(3), rpy):  # roll first: each later one multiplies on the left
        step = np.empty(4)
        mujoco.mju_axisAngle2Quat(step, axis, float(angle))
        mujoco.mju_mulQuat(quat, step.copy(), quat.copy())
    return quat


def _body(spec: mujoco.MjSpec, name: str, what: str) -> mujoco.MjsBody:
    body = spec.body(name)
    if body is None:
        names = [b.name for b in spec.bodies if b.name and b.name != "world"]
        raise InputError(f"{what} {name!r} is not a body of the model: give one of {', '.join(names)}")
    return body


def with_point_mass(model: mujoco.MjModel, body: int, mass_kg: float, pos: np.ndarray
                    ) -> tuple[float, np.ndarray, np.ndarray]:
    """Body ``body`` (an index of the compiled ``model``) with a point mass ``mass_kg`` at ``pos``
    ((3,), m, the body's frame) added: its mass (kg), centre of mass ((3,), m, body frame) and
    (3, 3) inertia about that centre in the body's axes (kg·m²), exactly (parallel axes)."""
    mass, com = float(model.body_mass[body]), model.body_ipos[body].copy()
    flat = np.empty(9)
    mujoco.mju_quat2Mat(flat, model.body_iquat[body])
    rotation = flat.reshape(3, 3)
    inertia = rotation @ np.diag(model.body_inertia[body]) @ rotation.T  # about com, body axes
    total = mass + mass_kg
    centre = (mass * com + mass_kg * pos) / total

    def shifted(m: float, offset: np.ndarray) -> np.ndarray:  # parallel-axis term of a point mass
        return m * (offset @ offset * np.eye(3) - np.outer(offset, offset))

    return total, centre, inertia + shifted(mass, com - centre) + shifted(mass_kg, pos - centre)


def fold_payload(spec: mujoco.MjSpec, body: str, mass_kg: float, pos: np.ndarray, what: str = "payload_body") -> None:
    """Fold a point mass ``mass_kg`` at ``pos`` (m, the body's frame) into ``body``'s inertia:
    mass, centre of mass and inertia about it, exactly."""
    model = spec.compile()
    index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    if index < 0:
        raise InputError(f"[arm] {what} {body!r} is not a body of the model: give one of "
                         + ", ".join(model.body(k).name for k in range(1, model.nbody)))
    total, centre, inertia = with_point_mass(model, index, mass_kg, pos)
    target = spec.body(body)
    target.mass, target.ipos, target.iquat = total, centre, [1.0, 0.0, 0.0, 0.0]
    target.fullinertia = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
    target.inertia = [0.0, 0.0, 0.0]  # the full inertia replaces it (MuJoCo refuses both; compiling fills it in)
    target.explicitinertial = True


def _mount(spec: mujoco.MjSpec, mounting: Mounting) -> None:
    """Apply ``mounting`` to ``spec`` in place."""
    if mounting.payload_body is not None and mounting.payload_kg > 0:
        fold_payload(spec, mounting.payload_body, mounting.payload_kg, np.asarray(mounting.payload_pos, float))
    if mounting.tool_body is not None:
        _body(spec, mounting.tool_body, "[arm] tool_body").add_site(name=TOOL_SITE, pos=list(mounting.tool_offset))
    if any(mounting.base_xyz) or any(mounting.base_rpy):
        # The arm's root (each child of the world, or the frame it sits in) put in a frame at the
        # base pose: one element of the written file, named, so it can be written in full.
        base = spec.worldbody.add_frame(name=BASE_FRAME, pos=np.asarray(mounting.base_xyz, float),
                                        quat=rpy_quaternion(mounting.base_rpy))
        for body in spec.worldbody.bodies:
            (body if body.frame is None else body.frame).set_frame(base)


def mjcf_numbers(values: np.ndarray | list[float] | tuple[float, ...]) -> str:
    """Floats as MJCF text, in full (repr: they read back exactly; MjSpec.to_xml rounds to 6 digits)."""
    return " ".join(repr(float(v)) for v in np.ravel(values))


def _in_full(text: str, spec: mujoco.MjSpec, mounting: Mounting) -> str:
    """``spec``'s MJCF ``text`` (MjSpec.to_xml) with what ``mounting`` set written in full: the
    base frame's pos and quat, the tool site's pos, the payload body's inertial."""
    root = ET.fromstring(text)
    if any(mounting.base_xyz) or any(mounting.base_rpy):
        frame = next(e for e in root.iter("frame") if e.get("name") == BASE_FRAME)
        frame.set("pos", mjcf_numbers(mounting.base_xyz))
        frame.set("quat", mjcf_numbers(rpy_quaternion(mounting.base_rpy)))
    if mounting.tool_body is not None:
        site = next(e for e in root.iter("site") if e.get("name") == TOOL_SITE)
        site.set("pos", mjcf_numbers(mounting.tool_offset))
    if mounting.payload_body is not None and mounting.payload_kg > 0:
        body = spec.body(mounting.payload_body)
        element = next(e for e in root.iter("body") if e.get("name") == mounting.payload_body)
        inertial = element.find("inertial")
        assert inertial is not None  # fold_payload made the inertia explicit
        inertial.attrib.clear()
        inertial.attrib.update(pos=mjcf_numbers(body.ipos), mass=repr(float(body.mass)),
                               fullinertia=mjcf_numbers(body.fullinertia))
    return ET.tostring(root, encoding="unicode")


def mounted_robot(model: str | Path, mounting: Mounting, out: str | Path) -> Robot:
    """The arm ``model`` (a built-in or named arm, or an MJCF/URDF path) mounted as ``mounting``
    says, written to ``out`` (an MJCF file) and loaded from it; the model itself when
    ``mounting`` changes nothing (``out`` is not written then).

    Raises:
        InputError: a tool or payload body is not in the model.
        ModelError: the model does not load (:func:`zonetraj.model.load_robot`).
    """
    from zonetraj.model.loading import load_robot

    if not mounting.changes_model:
        return load_robot(model)
    path = resolve_model_path(model)
    arm = REAL_ARMS.get(str(model))
    compiled = compile_model(path, dict.fromkeys(arm.locked if arm else ()), edit=lambda spec: _mount(spec, mounting))
    assert compiled.spec is not None  # compile_model keeps the spec it edits
    out = write_atomically(out, _in_full(compiled.spec.to_xml(), compiled.spec, mounting))
    written = compile_model(out, {})
    return robot_from_mjmodel(written.model, out, velocity_limits=compiled.velocity_limits)
