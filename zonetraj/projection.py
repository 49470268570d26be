"""The nearest zone point to a configuration, for endpoints that lie outside the zone."""

from __future__ import annotations

import casadi as ca
import numpy as np

from zonetraj.errors import SolverError
from zonetraj.robot import Robot


def project_into_zone(robot: Robot, zone, q: np.ndarray, margin: float) -> np.ndarray:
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
    status = solver.stats()["return_status"]
    if not solver.stats()["success"]:
        raise SolverError(f"projecting {np.round(q, 6).tolist()} into the zone failed ({status}): "
                          "give an endpoint inside the zone")
    return np.clip(np.asarray(result["x"]).ravel(), lo, hi)
