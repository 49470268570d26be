"""Configurations placed by the zone: the nearest zone point to a configuration (for endpoints
that lie outside it), and the zone's choice among inverse-kinematics solutions."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np

from zonetraj.errors import SolverError
from zonetraj.model.kinematics import IKResult
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import Zone


def project_into_zone(robot: Robot, zone: Zone, q: np.ndarray, margin: float) -> np.ndarray:
    """The configuration (n,) nearest to ``q`` (n,) with g ≤ −2·margin inside the joint box.

    Distance is measured in range-normalized coordinates, Σᵢ ((pᵢ − qᵢ)/rangeᵢ)², so metres and
    radians weigh alike; solved by IPOPT from q itself (deterministic).

    Raises:
        SolverError: IPOPT found no such point (the zone may be empty near q); with its status.
    """
    lo, hi = robot.bounds.T
    p = ca.SX.sym("p", robot.n)
    width = ca.DM(hi - lo)
    problem = {"x": p, "f": ca.sumsqr((p - ca.DM(q)) / width), "g": zone.g_expr(p)}
    solver = ca.nlpsol("zt_projection", "ipopt", problem,
                       {"print_time": False, "ipopt": {"sb": "yes", "print_level": 0, "tol": 1e-10}})
    result = solver(x0=q, lbx=lo, ubx=hi, lbg=-np.inf, ubg=-2 * margin)
    stats = solver.stats()
    if not stats["success"]:
        raise SolverError(f"projecting {np.round(q, 6).tolist()} into the zone failed ({stats['return_status']}): "
                          "give an endpoint inside the zone", solver="ipopt", status=str(stats["return_status"]),
                          iterations=int(stats["iter_count"]), violated="zone")
    return np.clip(np.asarray(result["x"]).ravel(), lo, hi)


def prefer_in_zone(found: IKResult, zone: Zone) -> IKResult:
    """``found`` with its choice made by the zone: among the solutions inside the zone (all of
    them if none is) the one with the lowest zone score."""
    inside = np.atleast_1d(zone.contains(found.solutions))
    score = np.atleast_1d(zone.score(found.solutions))
    pool = np.flatnonzero(inside) if inside.any() else np.arange(len(found.solutions))
    best = pool[np.argmin(score[pool])]
    chosen = "chose the one inside the zone" if inside.any() else "none is inside the zone; chose the one"
    reason = f"{len(found.solutions)} solution(s); {chosen} with the lowest zone score ({score[best]:.4g})"
    return dataclasses.replace(found, q=found.solutions[best], reason=reason)
