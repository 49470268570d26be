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
from zonetraj.model.passive import coulomb_friction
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
    result["zone"] = 0.0
    if zone_constraint is not None and zone_constraint.hard:
        result["zone"] = float(zone_constraint.violation(fractions, q).max())
    return result


def _peaks(values: np.ndarray, per_interval: int, jumps: np.ndarray | None = None) -> np.ndarray:
    """An upper bound of |values + jumps| on each step between consecutive samples, (S−1, n),
    from S samples (S, n) taken ``per_interval`` to an interval of a piecewise-smooth motion:
    ``values`` smooth within each interval, ``jumps`` (default 0) piecewise constant (dry
    friction F·sgn(q̇), which may switch inside a step: either end's is taken with either end's
    value). The bound is the larger end plus h²/8·|f''| (the most a function can bulge over a
    step h), f'' from the second differences of ``values`` inside the interval (not across its
    ends, where τ has kinks). Exact for quadratics, the error O(h³) otherwise."""
    second = np.zeros_like(values)
    second[1:-1] = np.abs(values[2:] - 2 * values[1:-1] + values[:-2])
    if per_interval > 1:
        second[::per_interval] = 0.0  # an interval's end: the differences would straddle a kink
    else:
        second[:] = 0.0
    jumps = np.zeros_like(values) if jumps is None else jumps
    ends = np.max([np.abs(v + j) for v in (values[:-1], values[1:]) for j in (jumps[:-1], jumps[1:])], axis=0)
    return ends + np.maximum(second[:-1], second[1:]) / 8


def _relative(values: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """Per joint (n,) the largest |value|/limit − 1 (0 − 1 where the limit is inf)."""
    finite = np.isfinite(limit)
    ratio = np.zeros(limit.shape)
    ratio[finite] = np.abs(values[:, finite]).max(axis=0) / limit[finite]
    return ratio - 1.0


def limit_excess(robot: Robot, motion, limits: Limits, per_interval: int,
                 speeds: tuple[float, ...] = (1.0,)) -> dict[str, np.ndarray]:
    """Per joint (n,) the largest |x|/limit − 1 of velocity, acceleration and effort over the
    whole of ``motion`` (< 0: within), from ``per_interval`` samples an interval (the motion's
    ``sample``). q̇ and q̈ on the samples at the motion's own speed (slowing only lowers them; a
    B-spline keeps its bounds everywhere by its convex hull); τ = ``robot.dynamics.inverse``
    (exact Coulomb friction, as a law's) with the bound of :func:`_peaks` between samples (the
    friction's jumps apart from the smooth rest), of
    the motion played at each speed factor λ of ``speeds`` (q̇·λ, q̈·λ²: a law slowed to whole
    controller periods plays it at λ ≤ 1, and τ then moves towards gravity's)."""
    _, q, qd, qdd = motion.sample(per_interval)
    effort = []
    for speed in speeds:
        moving = (qd * speed, qdd * speed**2)
        friction = coulomb_friction(robot.dynamics.frictionloss, *moving)
        tau = robot.dynamics.inverse(q, *moving)
        effort.append(_relative(_peaks(tau - friction, per_interval, friction), limits.effort))
    effort = np.max(effort, axis=0)
    return {"velocity": _relative(qd, limits.velocity), "acceleration": _relative(qdd, limits.acceleration),
            "effort": effort}


def most_violated(groups: dict[str, float]) -> tuple[str, float]:
    """The group with the largest violation and its value."""
    name = max(groups, key=groups.__getitem__)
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
