"""Constraint violations of a motion, by group, each relative to the constraint's own scale.

Groups: ``joint_range`` (fraction of the joint's range), ``velocity``, ``acceleration``,
``effort`` (fractions of the limit), ``dynamics`` (|τ − inverse(q, q̇, q̈)| as a fraction of
the effort limit, or in N·m/N where unlimited; against the dynamics τ was made with: the NLP's
smoothed friction at its points, the exact Coulomb friction on dense samples), ``boundary``
(rest-to-rest and endpoint mismatch, in rad/m and rad/s, m/s), ``continuity`` (the motion's own,
``Motion.continuity()``: Hermite–Simpson's q and q̇ of each interval's end against the next knot,
0 for a B-spline) and ``zone`` (in the units of g; only for a hard zone bound,
``inside`` mode). 0 means satisfied.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.zone_modes import ZoneConstraint


def _excess(values: np.ndarray, limit: np.ndarray) -> float:
    """Largest (|value| − limit)/limit over samples and joints, ≥ 0; joints with inf limit ignored."""
    finite = np.isfinite(limit)
    if not finite.any():
        return 0.0
    return float(max(0.0, ((np.abs(values[:, finite]) - limit[finite]) / limit[finite]).max()))


def violations(robot: Robot, limits: Limits, fractions: np.ndarray, q: np.ndarray, qd: np.ndarray,
               qdd: np.ndarray, tau: np.ndarray, zone_constraint: ZoneConstraint | None,
               start: np.ndarray, goal: np.ndarray,
               friction: Literal["coulomb", "smooth"] = "coulomb") -> dict[str, float]:
    """Violations by group (see module docstring) of samples at time fractions (K,) with q, qd,
    qdd, tau (K, n), τ made with ``friction`` (``Dynamics.inverse``). Boundary conditions are
    checked at the samples with fraction 0 and 1."""
    lo, hi = robot.bounds.T
    width = hi - lo
    result = {
        "joint_range": float(max(0.0, (np.maximum(lo - q, q - hi) / width).max())),
        "velocity": _excess(qd, limits.velocity),
        "acceleration": _excess(qdd, limits.acceleration),
        "effort": _excess(tau, limits.effort),
    }
    scale = np.where(np.isfinite(limits.effort), limits.effort, 1.0)
    result["dynamics"] = float((np.abs(tau - robot.dynamics.inverse(q, qd, qdd, friction=friction)) / scale).max())
    first, last = np.argmin(fractions), np.argmax(fractions)
    result["boundary"] = float(max(np.abs(q[first] - start).max(), np.abs(q[last] - goal).max(),
                                   np.abs(qd[first]).max(), np.abs(qd[last]).max()))
    hard = zone_constraint is not None and zone_constraint.hard
    result["zone"] = float(zone_constraint.violation(fractions, q).max()) if hard else 0.0
    return result


def most_violated(groups: dict[str, float]) -> tuple[str, float]:
    """The group with the largest violation and its value."""
    name = max(groups, key=groups.get)
    return name, groups[name]


def at_limit(robot: Robot, limits: Limits, qd: np.ndarray, qdd: np.ndarray, tau: np.ndarray) -> list[str]:
    """'effort of q3 at 12/61 points'-style descriptions of the limits that are active (within 0.1 %)."""
    found = []
    for kind, values in (("effort", tau), ("velocity", qd), ("acceleration", qdd)):
        limit = getattr(limits, kind)
        for j, name in enumerate(robot.joint_names):
            count = int(np.sum(np.abs(values[:, j]) >= limit[j] * (1 - 1e-3)))
            if np.isfinite(limit[j]) and count:
                found.append(f"{kind} of {name} at {count}/{len(values)} points")
    return found
