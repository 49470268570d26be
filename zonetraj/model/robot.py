"""The arm's data: its serial chain of joints, body frames and inertias (:class:`Robot`), as
:mod:`zonetraj.model.loading` reads it from an MJCF or URDF model. The chain is stored as plain
numpy data; the symbolic model is built from it on first use of :attr:`Robot.dynamics`.

Conventions: lengths in m, angles in rad, masses in kg, inertias in kg·m², forces in N and
torques in N·m; the configuration q is the vector of MuJoCo's ``qpos`` for the arm's joints.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import mujoco
import numpy as np

from zonetraj._core.pickling import PicklesWithoutCaches

if TYPE_CHECKING:
    from zonetraj.model.dynamics import Dynamics

JointType = Literal["hinge", "slide"]


@dataclass(frozen=True)
class Joint:
    """One 1-DOF joint.

    ``axis`` (3,) and ``anchor`` (3,) are in the frame of the body that carries the joint;
    ``ref`` is the value of q at which the joint is in the body's modelled pose (MuJoCo's
    ``qpos0``): the joint displaces by ``q - ref``.

    Passive terms, as MuJoCo applies them (units of the joint: kg·m² or kg, N·m·s/rad or N·s/m,
    N·m/rad or N/m, rad or m, N·m or N): ``armature`` adds to M's diagonal; the actuators must
    supply ``damping``·q̇ + ``stiffness``·(q − ``springref``) against the damper and the spring,
    and ``frictionloss``·sgn(q̇) against dry friction (:mod:`zonetraj.model.passive` for q̇ = 0). The
    armature and damping of the joint's actuators (times gear²) are included.
    """

    name: str
    type: JointType
    body: int
    axis: np.ndarray
    anchor: np.ndarray
    ref: float
    range: tuple[float, float]
    armature: float = 0.0
    damping: float = 0.0
    stiffness: float = 0.0
    springref: float = 0.0
    frictionloss: float = 0.0


@dataclass(frozen=True)
class Link:
    """One rigid body of the chain.

    ``parent`` indexes :attr:`Robot.links` (-1: the fixed base). ``pos`` (3,) and ``rot`` (3, 3)
    place the body frame in the parent frame at ``q = ref``; ``joints`` index
    :attr:`Robot.joints` and act in that order. ``com`` (3,) and ``inertia`` (3, 3, about the
    centre of mass) are in the body frame.
    """

    name: str
    parent: int
    pos: np.ndarray
    rot: np.ndarray
    joints: tuple[int, ...]
    mass: float
    com: np.ndarray
    inertia: np.ndarray

    @property
    def pseudo_inertia(self) -> np.ndarray:
        """H = ∫ r rᵀ dm with r = [x y z 1]ᵀ in the body frame, (4, 4) (method.md §1)."""
        sigma = 0.5 * np.trace(self.inertia) * np.eye(3) - self.inertia
        sigma += self.mass * np.outer(self.com, self.com)
        h = np.empty((4, 4))
        h[:3, :3] = sigma
        h[:3, 3] = h[3, :3] = self.mass * self.com
        h[3, 3] = self.mass
        return h


class Robot(PicklesWithoutCaches):
    """A serial arm of hinge and slide joints, read from MJCF or URDF.

    Attributes:
        name: the model's name.
        path: the model file.
        locked: joint name → value (rad or m) of the file's joints frozen into the chain.
        model_hash: SHA-256 of the file's bytes, and of ``locked`` when joints are locked
            (identifies the model in outputs).
        links: the bodies from the base outwards (the world body excluded).
        joints: the joints in chain order; q follows this order.
        gravity: (3,) gravity acceleration in the world frame, m/s².
        effort_limits: (n,) largest |τᵢ| the actuators (MJCF) or ``<limit effort>`` (URDF) allow,
            N or N·m (inf: unlimited).
        velocity_limits: (n,) the URDF's ``<limit velocity>``, rad/s or m/s (inf: none given).
    """

    def __init__(self, path: Path, links: tuple[Link, ...], joints: tuple[Joint, ...],
                 gravity: np.ndarray, effort_limits: np.ndarray, name: str, *,
                 velocity_limits: np.ndarray | None = None, locked: Mapping[str, float] | None = None) -> None:
        self.path = path
        self.name = name
        self.links = links
        self.joints = joints
        self.gravity = gravity
        self.effort_limits = effort_limits
        self.velocity_limits = np.full(len(joints), np.inf) if velocity_limits is None else velocity_limits
        self.locked = dict(locked or {})
        digest = hashlib.sha256(path.read_bytes())
        if self.locked:
            digest.update(json.dumps(sorted(self.locked.items())).encode())
        self.model_hash = digest.hexdigest()

    @property
    def n(self) -> int:
        """Number of joints (degrees of freedom)."""
        return len(self.joints)

    @property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]

    @property
    def joint_types(self) -> list[JointType]:
        return [j.type for j in self.joints]

    @property
    def bounds(self) -> np.ndarray:
        """(n, 2) joint ranges [lower, upper], rad or m."""
        return np.array([j.range for j in self.joints], dtype=float)

    @functools.cached_property
    def dynamics(self) -> Dynamics:
        """The Lagrange–Euler model of this arm (built on first access, a few ms to ~1 s)."""
        from zonetraj.model.dynamics import Dynamics  # here: the dynamics module needs Robot

        return Dynamics(self)

    def mujoco_model(self) -> mujoco.MjModel:
        """A fresh compiled MuJoCo model of the same file, its joints locked as this robot's
        (for replay and cross-checks)."""
        from zonetraj.model.loading import compile_model  # here: loading builds Robots

        return compile_model(self.path, self.locked).model

    def summary(self) -> str:
        """A human-readable table of the joints, limits and link inertias."""
        lines = [f"robot {self.name!r}: {self.n} joints, model {self.path} (sha256 {self.model_hash[:12]})"]
        # Name columns as wide as the longest name, plus a gap: long MJCF names stay readable.
        width = max(len(name) for name in ["joint", "link", *self.joint_names, *(link.name for link in self.links)]) + 2
        lines.append(f"  {'joint':<{width}}{'type':<7}{'range':>24}{'effort limit':>15}")
        for j, limit in zip(self.joints, self.effort_limits):
            rng = f"[{j.range[0]:+.4f}, {j.range[1]:+.4f}]"
            lines.append(f"  {j.name:<{width}}{j.type:<7}{rng:>24}{limit:>15.4g}")
        lines.append(f"  {'link':<{width}}{'mass kg':>9}{'com (body frame) m':>30}")
        for link in self.links:
            com = np.array2string(link.com, precision=4, suppress_small=True)
            lines.append(f"  {link.name:<{width}}{link.mass:>9.4g}{com:>30}")
        return "\n".join(lines)
