"""The cell's task points as configurations: joint values checked against the arm, tool
positions (and orientations) solved by IK (:func:`zonetraj.model.solve_ik`) with the branch chosen by the zone
(:func:`zonetraj.zones.prefer_in_zone`: inside it, lowest score) or by the holding effort."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from zonetraj._core import checks
from zonetraj.cells.spec import CellSpec, IKChoice, PointSpec
from zonetraj.errors import InputError
from zonetraj.model.kinematics import IKResult, point_function, solve_ik
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.zones.placement import prefer_in_zone
from zonetraj.zones.zone import Zone


@dataclass(frozen=True)
class CellPoint:
    """A resolved task point: its configuration ``q`` (n,), the tool position there (3,) m
    (None without a tool), the orientation asked of the tool (``rpy``, rad, or None), and how q
    was found (``given``, or the IK's solutions and reason)."""

    name: str
    q: np.ndarray
    tool_xyz: np.ndarray | None
    source: str
    ik_choice: IKChoice | None = None
    ik_solutions: np.ndarray | None = None
    reason: str = "given as joint values"
    rpy: tuple[float, float, float] | None = None

    def to_dict(self) -> dict:
        return {"name": self.name, "q": self.q.tolist(), "source": self.source,
                "tool_xyz": None if self.tool_xyz is None else self.tool_xyz.tolist(),
                "tool_rpy": None if self.rpy is None else list(self.rpy), "ik_choice": self.ik_choice,
                "ik_solutions": None if self.ik_solutions is None else self.ik_solutions.tolist(),
                "reason": self.reason}


def holding_effort(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Σᵢ (Gᵢ(q)/τ_max,i)² at each configuration q (k, n): the effort of holding still there
    (τ = G(q) and springs), each joint's share of its effort limit (1 where unlimited); with
    equal motors the holding copper loss is proportional to it."""
    q = np.atleast_2d(q)
    rest = np.zeros_like(q)
    limit = Limits.for_robot(robot).effort
    scale = np.where(np.isfinite(limit), limit, 1.0)
    return np.sum((robot.dynamics.inverse(q, rest, rest) / scale) ** 2, axis=1)


def prefer_least_holding(robot: Robot, found: IKResult) -> IKResult:
    """``found`` with its choice made by :func:`holding_effort`: the least effort to hold."""
    effort = holding_effort(robot, found.solutions)
    best = int(np.argmin(effort))
    reason = (f"{len(found.solutions)} solution(s); chose the one with the least holding effort Σ(G_i/τ_max,i)² "
              f"({effort[best]:.4g}; the holding copper loss with equal motors)")
    return dataclasses.replace(found, q=found.solutions[best], reason=reason)


def _resolve(robot: Robot, point: PointSpec, tool: str | None, zone: Zone | None, where: str) -> CellPoint:
    tool_xyz = None if tool is None else lambda q: np.asarray(point_function(robot, tool)(q)[0], float).ravel()
    if point.q is not None:
        q = checks.vector(point.q, f"{where} q", robot.n, robot.joint_names)
        lo, hi = robot.bounds.T
        outside = np.flatnonzero((q < lo) | (q > hi))
        if outside.size:
            j = int(outside[0])
            raise InputError(f"{where} q: joint {robot.joint_names[j]!r} = {q[j]:g} is outside its range "
                             f"[{lo[j]:g}, {hi[j]:g}]: give a value inside it")
        return CellPoint(point.name, q, None if tool_xyz is None else tool_xyz(q), "q")
    assert point.xyz is not None and tool is not None  # read_cell: exactly one of q, xyz; xyz needs a tool
    try:
        found = solve_ik(robot, np.asarray(point.xyz), tool, None if point.rpy is None else np.asarray(point.rpy))
    except InputError as exc:
        raise InputError(f"{where} xyz: {exc}") from None
    if point.ik_choice == "zone":
        if zone is not None:
            found = prefer_in_zone(found, zone)
    else:
        found = prefer_least_holding(robot, found)
    return CellPoint(point.name, found.q, tool_xyz(found.q) if tool_xyz else None, "ik", point.ik_choice,
                     found.solutions, found.reason, point.rpy)


def resolve_points(spec: CellSpec, robot: Robot, zone: Zone | None) -> dict[str, CellPoint]:
    """Every point of ``spec`` as a configuration of ``robot`` (module docstring).

    Raises:
        InputError: joint values of the wrong count or outside the joint box, a tool
            position (or pose) out of reach, or an orientation asked of an arm of fewer than 6
            joints (naming the point).
    """
    return {name: _resolve(robot, point, spec.tool, zone, f"{spec.path}: [points.{name}]")
            for name, point in spec.points.items()}
