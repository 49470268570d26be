"""A smooth joint-space path through waypoints that stays in the joint ranges and the zone.

The waypoints (thinned to a spacing of at least MIN_SPACING_FRACTION of the path's length) are
joined by a C² cubic spline q = p(s) in the chord-length parameter s (the cumulative joint-space
distance between waypoints, mixed rad and m, so |p'(s)| ≈ 1). A cubic
spline can overshoot between waypoints — past a joint range when waypoints sit on it, or out of
a curved zone — so the spline is checked densely (CHECKS_PER_INTERVAL points inside every knot
interval) and, wherever it leaves, the midpoint of the straight segment between the two
waypoints is inserted as a new knot and the spline is fitted again. Each insertion halves the
local knot spacing, which shrinks a cubic's overshoot about fourfold, so a few rounds suffice;
after MAX_REFINEMENTS rounds the path is rejected with the place it leaves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import toppra
from scipy.spatial import cKDTree

from zonetraj.errors import InputError
from zonetraj.laws.checks import RANGE_ATOL
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

CHECKS_PER_INTERVAL = 16
MAX_REFINEMENTS = 8
# A waypoint closer than this fraction of the path's length to the previous one kept is dropped:
# planners sample densely near the rest ends (1e-5 apart), and a spline through knots that close
# turns the waypoints' rounding into third derivatives of 1e6 and more, i.e. jerk spikes.
MIN_SPACING_FRACTION = 1e-2
# Resolution of the polyline used to measure distances to the path.
DEVIATION_SAMPLES_PER_INTERVAL = 32


@dataclass(frozen=True)
class JointPath:
    """The interpolated path.

    Attributes:
        spline: toppra's cubic spline p(s), s in [0, length].
        knots: (K, n) the knots (the given waypoints, thinned, plus inserted midpoints), rad or m.
        s_knots: (K,) their path parameters.
        inserted: how many midpoints the overshoot refinement inserted.
    """

    spline: toppra.SplineInterpolator
    knots: np.ndarray
    s_knots: np.ndarray
    inserted: int

    @property
    def length(self) -> float:
        """The path parameter's range (joint-space chord length)."""
        return float(self.s_knots[-1])

    def __call__(self, s: np.ndarray, order: int = 0) -> np.ndarray:
        """p(s), p'(s) or p''(s) for s (M,) → (M, n)."""
        return self.spline(np.asarray(s, dtype=float), order)

    def waypoint_distance(self, waypoints: np.ndarray) -> float:
        """The largest distance of the given waypoints (K, n) from the path: 0 unless thinning
        dropped some (then about their spacing² × curvature)."""
        return float(self.deviation(np.asarray(waypoints, dtype=float)).max())

    def deviation(self, q: np.ndarray) -> np.ndarray:
        """(N,) joint-space distance from each configuration q (N, n) to the path."""
        s = _dense_parameters(self.s_knots, DEVIATION_SAMPLES_PER_INTERVAL, include_knots=True)
        vertices = self(s)
        tree = cKDTree(vertices)
        _, nearest = tree.query(q)
        best = np.full(len(q), np.inf)
        for offset in (-1, 0):  # the segments on either side of the nearest vertex
            start = np.clip(nearest + offset, 0, len(vertices) - 2)
            a, b = vertices[start], vertices[start + 1]
            ab = b - a
            along = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
            best = np.minimum(best, np.linalg.norm(q - (a + along[:, None] * ab), axis=1))
        return best


def _dense_parameters(s_knots: np.ndarray, per_interval: int, include_knots: bool = False) -> np.ndarray:
    """Evenly spaced parameters inside each knot interval (and the knots themselves if asked)."""
    fractions = np.arange(0 if include_knots else 1, per_interval + 1) / (per_interval + 1)
    inner = (s_knots[:-1, None] + np.diff(s_knots)[:, None] * fractions).ravel()
    return np.append(inner, s_knots[-1]) if include_knots else inner


def _outside(robot: Robot, zone: ZoneLike | None, q: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """(M,) True where q (M, n) leaves a joint range (beyond RANGE_ATOL) or the zone; the reasons."""
    bounds = robot.bounds
    below = q < bounds[:, 0] - RANGE_ATOL
    above = q > bounds[:, 1] + RANGE_ATOL
    bad = (below | above).any(axis=1)
    reasons = [f"the range of joint {j + 1} {tuple(bounds[j])}" for j in range(robot.n)
               if (below[:, j] | above[:, j]).any()]
    if zone is not None:
        out_of_zone = ~np.asarray(zone.contains(q), dtype=bool)
        if out_of_zone.any():
            reasons.append("the zone")
        bad |= out_of_zone
    return bad, reasons


def _distinct_waypoints(robot: Robot, path: np.ndarray, spacing_fraction: float) -> np.ndarray:
    """The waypoints checked for shape and thinned to ``spacing_fraction`` of the path's length
    (first and last kept exactly)."""
    if isinstance(path, (str, bytes)):
        raise InputError(f"a path is a (K, n) array of waypoints, got the string {path[:60]!r}: read the file first "
                         "(e.g. a plan's Plan.path)")
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != robot.n:
        raise InputError(f"a path is a (K, n) array of waypoints with n = {robot.n} joints for {robot.name}, "
                         f"got shape {path.shape}")
    if not np.all(np.isfinite(path)):
        raise InputError("the path holds NaN or inf: give finite waypoints")
    length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
    if length <= 1e-9:
        raise InputError("the path's waypoints are all the same configuration: a motion needs two distinct waypoints")
    spacing = spacing_fraction * length
    kept = [path[0]]
    for q in path[1:-1]:
        if np.linalg.norm(q - kept[-1]) >= spacing:
            kept.append(q)
    if len(kept) > 1 and np.linalg.norm(path[-1] - kept[-1]) < spacing:
        kept.pop()  # the last waypoint is kept exactly; drop its too-close predecessor instead
    kept.append(path[-1])
    return np.array(kept)


def interpolate_path(robot: Robot, path: np.ndarray, zone: ZoneLike | None = None, *,
                     spacing_fraction: float = MIN_SPACING_FRACTION) -> JointPath:
    """The refined spline through the waypoints ``path`` (K, n) (see the module docstring),
    thinned to ``spacing_fraction`` of the path's length (coarser: smoother, less faithful).

    Raises:
        InputError: the path is malformed; a waypoint is outside the joint ranges or the zone;
            or the spline still leaves them after MAX_REFINEMENTS rounds (the message names the
            waypoints between which it leaves).
    """
    knots = _distinct_waypoints(robot, path, spacing_fraction)
    bad, reasons = _outside(robot, zone, knots)
    if bad.any():
        k = int(np.argmax(bad))
        raise InputError(f"waypoint {k} q = {knots[k]} is outside {' and '.join(reasons)}: "
                         "move it inside (a path must start inside to stay inside)")
    given = len(knots)
    round_ = 0
    while True:
        s_knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(knots, axis=0), axis=1))])
        spline = toppra.SplineInterpolator(s_knots, knots)
        s = _dense_parameters(s_knots, CHECKS_PER_INTERVAL)
        bad, reasons = _outside(robot, zone, spline(s))
        if not bad.any():
            return JointPath(spline=spline, knots=knots, s_knots=s_knots, inserted=len(knots) - given)
        intervals = np.unique(np.searchsorted(s_knots, s[bad]) - 1)
        if round_ == MAX_REFINEMENTS:
            i = int(intervals[0])
            raise InputError(f"the interpolated path leaves {' and '.join(reasons)} between knots {i} and {i + 1} "
                             f"(q = {knots[i]} → {knots[i + 1]}) even after {MAX_REFINEMENTS} refinements: "
                             "give a denser path there, or move its waypoints off the boundary")
        midpoints = 0.5 * (knots[intervals] + knots[intervals + 1])
        mid_bad, mid_reasons = _outside(robot, zone, midpoints)
        if mid_bad.any():
            i = int(intervals[np.argmax(mid_bad)])
            raise InputError(f"the straight segment between knots {i} and {i + 1} (q = {knots[i]} → {knots[i + 1]}) "
                             f"leaves {' and '.join(mid_reasons)}: the path is too coarse there; give more waypoints")
        knots = np.insert(knots, intervals + 1, midpoints, axis=0)
        round_ += 1
