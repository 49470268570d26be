"""Configurations placed by the zone: the nearest zone point to a configuration (for endpoints
that lie outside it), seeded start/goal pairs inside it, and the zone's choice among
inverse-kinematics solutions."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, SolverError
from zonetraj.model.kinematics import IKResult
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import Zone


def project_into_zone(robot: Robot, zone: Zone, q: np.ndarray, margin: float,
                      reach: float | None = None) -> np.ndarray:
    """The configuration (n,) nearest to ``q`` (n,) with g ≤ −2·margin inside the joint box.

    Distance is measured in range-normalized coordinates, Σᵢ ((pᵢ − qᵢ)/rangeᵢ)², so metres and
    radians weigh alike; solved by IPOPT from q itself (deterministic). With ``reach``, each
    joint moves at most that fraction of its range: the nearest point of a nonconvex zone may
    otherwise be passed over for a farther one.

    Raises:
        SolverError: IPOPT found no such point (the zone may be empty near q); with its status.
    """
    q = np.asarray(q, dtype=float)
    lo, hi = robot.bounds.T
    if reach is not None:
        lo, hi = np.maximum(lo, q - reach * (hi - lo)), np.minimum(hi, q + reach * (hi - lo))
    p = ca.SX.sym("p", robot.n)
    width = ca.DM(np.diff(robot.bounds, axis=1).ravel())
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


def pairs_in_zone(robot: Robot, zone: Zone, count: int, seed: int, *, min_separation: float = 0.3,
                  margin: float = 1e-2, project: bool = True) -> list[tuple[np.ndarray, np.ndarray]]:
    """``count`` (start, goal) pairs, each (n,), inside one connected part of the zone and at
    least ``min_separation`` apart in range-normalized distance (so they are real motions).

    Each endpoint is drawn uniformly in the joint box from ``numpy.random.default_rng(seed)`` and
    moved to the nearest point with g ≤ −2·margin (:func:`project_into_zone`), or, with
    ``project=False``, kept only if it lies in the zone with g ≤ −2·margin already (rejection:
    endpoints spread uniformly over that part of the zone, where projection puts every draw from
    outside on its margin); pairs that fail are drawn again, so the same seed gives the same
    pairs, and the first k pairs of a larger count are the pairs of count k.

    Raises:
        InputError: 100·count draws (1000·count without projection, which turns most draws down:
            about 94 % on rpr3) gave fewer pairs (the zone is too small or fragmented).
    """
    count = checks.integer(count, "count", minimum=0)
    rng = np.random.default_rng(checks.integer(seed, "seed", minimum=0))
    low, high = robot.bounds.T
    pairs: list[tuple[np.ndarray, np.ndarray]] = []
    tries = (100 if project else 1000) * count
    for _ in range(tries):
        if len(pairs) == count:
            break
        if not project:
            drawn = low + rng.random((2, robot.n)) * (high - low)
            if not np.all(zone.contains(drawn)) or np.any(zone.g(drawn) > -2 * margin):
                continue
            start, goal = drawn
        else:
            try:
                start, goal = (project_into_zone(robot, zone, low + rng.random(robot.n) * (high - low), margin)
                               for _ in range(2))
            except SolverError:
                continue
        if zone.part(start) == zone.part(goal) and np.linalg.norm((goal - start) / (high - low)) >= min_separation:
            pairs.append((start, goal))
    if len(pairs) < count:
        raise InputError(f"drew only {len(pairs)} of {count} start/goal pairs inside the zone at least "
                         f"{min_separation:g} apart in {tries} tries: lower min_separation or raise alpha")
    return pairs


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
