"""Where a failed ``inside`` solve starts again when the straight line leaves the zone: a path
through the zone.

From the straight line, an inside plan must first bring the motion into the zone. On the
Panda's first study pair the line is outside the zone for 69 % of its length (g up to 0.18)
and IPOPT, from it, never reached a feasible point: the adaptive μ rose to 8, the energy slacks
grew under the barrier and the dual infeasibility to 10⁶–10¹² (docs/planning.md, "Real
arms"). A path that is inside the zone from the start removes that phase; where the line
works (UR5) it was no better, so the planner uses the path after a failed solve only
(``ZoneModeOptions.path_retry_joints``).

The path is found on a roadmap in the zone's joints (the other joints do not change g): up to
ROADMAP_SAMPLES configurations drawn uniformly in the box (seed 0, so a plan is deterministic),
those with g ≤ −margin kept as nodes with start and goal; each joined to its ROADMAP_NEIGHBOURS
nearest (range-normalized distance) where g ≤ −margin at EDGE_POINTS points of the segment;
the shortest path between the endpoints (Dijkstra), then shortened by joining each waypoint
to the farthest later one it sees. The motion follows the polyline with the straight line's
rest-to-rest law on its normalized length (the joints outside the zone's move with that
length), fitted as a B-spline; its corners are rounded by the fit, so it is a start, not a
feasible motion.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from zonetraj.model.robot import Robot
from zonetraj.planning.bspline import BSplineMotion
from zonetraj.zones.zone import Zone

# In the Panda's 6 zone joints 40 000 draws gave ~12 000 nodes in its zone (30 % of the box) and
# one connected roadmap, in about 2 s of CPU.
ROADMAP_SAMPLES = 40_000
ROADMAP_NEIGHBOURS = 12
EDGE_POINTS = 10
# The straight line is checked on this many points for leaving the zone.
LINE_POINTS = 201


def line_leaves_zone(zone: Zone, start: np.ndarray, goal: np.ndarray, margin: float) -> bool:
    """Whether the straight line start → goal ((n,) each) has g > −margin at one of LINE_POINTS."""
    sigma = np.linspace(0.0, 1.0, LINE_POINTS)[:, None]
    return bool(np.max(zone.g(start + sigma * (goal - start))) > -margin)


def _clear(zone: Zone, start: np.ndarray, joints: list[int], a: np.ndarray, b: np.ndarray, margin: float,
           points: int) -> np.ndarray:
    """Whether each segment a → b ((E, d) each, zone joints) keeps g ≤ −margin at ``points``
    interior points, (E,) bool; the other joints at ``start``'s values."""
    clear = np.ones(len(a), dtype=bool)
    full = np.tile(start, (len(a), 1))
    for s in np.linspace(0.0, 1.0, points + 2)[1:-1]:
        full[:, joints] = a + s * (b - a)
        clear &= zone.g(full) <= -margin
    return clear


def zone_waypoints(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, margin: float) -> np.ndarray | None:
    """Waypoints (W, n) from ``start`` to ``goal`` whose segments keep g ≤ −margin (at their
    check points, module docstring), or None when the roadmap does not join the endpoints."""
    joints = list(zone.joints)
    low, high = robot.bounds[joints].T
    span = np.where(high > low, high - low, 1.0)
    draws = low + np.random.default_rng(0).random((ROADMAP_SAMPLES, len(joints))) * span
    full = np.tile(start, (len(draws), 1))
    full[:, joints] = draws
    nodes = np.vstack([start[joints], goal[joints], draws[zone.g(full) <= -margin]])
    neighbours = min(ROADMAP_NEIGHBOURS, len(nodes) - 1)
    found = cKDTree(nodes / span).query(nodes / span, neighbours + 1)
    distance, index = np.asarray(found[0])[:, 1:].ravel(), np.asarray(found[1])[:, 1:].ravel()  # not itself
    a = np.repeat(np.arange(len(nodes)), neighbours)
    clear = _clear(zone, start, joints, nodes[a], nodes[index], margin, EDGE_POINTS)
    graph = coo_matrix((distance[clear], (a[clear], index[clear])), shape=(len(nodes),) * 2).tocsr()
    length, previous = dijkstra(graph, directed=False, indices=[0], return_predecessors=True)
    length, previous = length[0], previous[0]
    if not np.isfinite(length[1]):
        return None
    route = [1]
    while route[-1] != 0:
        route.append(int(previous[route[-1]]))
    path = nodes[route[::-1]]
    kept, k = [0], 0
    while k < len(path) - 1:  # the farthest later waypoint each one sees (its neighbour always does)
        later = np.arange(k + 1, len(path))
        seen = _clear(zone, start, joints, np.repeat(path[k:k + 1], len(later), 0), path[later], margin,
                      2 * EDGE_POINTS)
        seen[0] = True
        k = int(later[np.flatnonzero(seen)[-1]])
        kept.append(k)
    path = path[kept]
    fraction = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path / span, axis=0), axis=1))])
    fraction /= max(fraction[-1], np.finfo(float).tiny)
    waypoints = start + fraction[:, None] * (goal - start)  # the joints outside the zone's
    waypoints[:, joints] = path
    return waypoints


def waypoint_motion(waypoints: np.ndarray, duration_s: float, control_points: int, degree: int) -> BSplineMotion:
    """The polyline through ``waypoints`` (W, n) over ``duration_s`` with the rest-to-rest law
    3σ² − 2σ³ on its normalized length, fitted as a B-spline of ``control_points`` per joint."""
    length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(waypoints, axis=0), axis=1))])
    length /= max(length[-1], np.finfo(float).tiny)
    t = np.linspace(0.0, duration_s, 8 * control_points)
    sigma = t / duration_s
    along = 3 * sigma**2 - 2 * sigma**3
    q = np.stack([np.interp(along, length, waypoints[:, j]) for j in range(waypoints.shape[1])], axis=1)
    return BSplineMotion.fit(t, q, duration_s, control_points, degree)
