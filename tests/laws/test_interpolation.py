"""The path between waypoints: thinning, no overshoot past the ranges or out of the zone, the
distance to the path, and bad paths named by place."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from tests.laws.ellipse_zone import CURVED, EllipseZone
from zonetraj.errors import InputError
from zonetraj.laws.interpolation import interpolate_path


def edge_path():
    """q2 runs along its upper bound 0.5 while q3 swings: a spline through it bulges past 0.5."""
    s = np.linspace(0, 1, 9)
    q2 = np.minimum(0.5, 0.2 + 1.2 * s)
    return np.column_stack([1 + s, q2, 1.2 * np.sin(3 * s)])


def test_plain_spline_overshoots_but_refined_path_stays_in_the_ranges(rpr3):
    path = edge_path()
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    fine = np.linspace(0, s[-1], 20001)
    assert CubicSpline(s, path)(fine)[:, 1].max() > 0.5 + 1e-3  # the problem is real
    joint_path = interpolate_path(rpr3, path)
    assert joint_path.inserted > 0
    q = joint_path(np.linspace(0, joint_path.length, 200001))
    assert q[:, 1].max() <= 0.5 + 1e-6  # the joint-range tolerance of the law check (laws.md)
    assert np.allclose(joint_path(joint_path.s_knots[[0, -1]]), path[[0, -1]])


def test_refinement_keeps_a_curved_path_inside_a_zone(rpr3):
    zone = EllipseZone()
    theta = np.linspace(-1.2, 1.2, 5)  # five waypoints just inside the ellipse's edge
    path = np.column_stack([1 + 0.3 * theta, 0.2985 * np.cos(theta), 1.4925 * np.sin(theta)])
    s = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    assert not zone.contains(CubicSpline(s, path)(np.linspace(0, s[-1], 20001))).all()  # the problem is real
    joint_path = interpolate_path(rpr3, path, zone)
    assert joint_path.inserted > 0
    assert zone.contains(joint_path(np.linspace(0, joint_path.length, 100001))).all()


@pytest.mark.parametrize("path, zone, message", [
    (np.array([[0.5, 0.0, 0.0], [1.0, 0.7, 0.0]]), None, "waypoint 1 .* outside the range of joint 2"),
    (np.array([[0.5, 0.0, 0.0], [1.0, 0.35, 0.0]]), EllipseZone(), "waypoint 1 .* outside the zone"),
    (np.array([[1.0, 0.0, -1.2], [1.0, 0.0, 1.2]]), EllipseZone(centre=(0.0, 0.0), radii=(0.3, 1.3)), None),
    (np.array([[1.0, 0.15, -1.0], [1.0, -0.15, 1.0]]),
     type("Annulus", (EllipseZone,), {"contains": lambda self, q: np.abs(self.g(q) + 0.25) <= 0.25})(),
     "straight segment between knots 0 and 1 .* leaves the zone"),
    (np.array([[1.0, 0.0, 0.0]] * 3), None, "all the same configuration"),
    (np.zeros((4, 2)), None, r"\(K, n\) array"),
])
def test_bad_paths_are_rejected_with_the_place(rpr3, path, zone, message):
    if message is None:  # a straight segment inside a convex zone needs no refinement
        assert interpolate_path(rpr3, path, zone).inserted == 0
        return
    with pytest.raises(InputError, match=message):
        interpolate_path(rpr3, path, zone)


def test_dense_waypoints_are_thinned_and_the_path_still_passes_near_them(rpr3):
    s = np.linspace(0, 1, 5001) ** 3  # clustered at the start, like a planner's rest-to-rest samples
    dense = np.column_stack([0.5 + 2 * s, 0.2 * np.sin(np.pi * s), np.cos(np.pi * s)])
    joint_path = interpolate_path(rpr3, dense)
    assert len(joint_path.knots) <= 1 / 0.01 + 2  # kept waypoints are ≥ 1 % of the length apart (laws.md)
    assert np.min(np.diff(joint_path.s_knots)) >= 0.01 * joint_path.length * 0.999
    assert np.array_equal(joint_path.knots[[0, -1]], dense[[0, -1]])
    assert 0 < joint_path.waypoint_distance(dense) < 1e-3
    assert interpolate_path(rpr3, CURVED).waypoint_distance(CURVED) < 1e-12  # nothing dropped: through every one


def test_deviation_matches_brute_force_distance(rpr3):
    joint_path = interpolate_path(rpr3, CURVED)
    rng = np.random.default_rng(0)
    points = joint_path(rng.uniform(0, joint_path.length, 50)) + rng.normal(0, 0.05, (50, 3))
    dense = joint_path(np.linspace(0, joint_path.length, 400001))
    brute = np.array([np.linalg.norm(dense - p, axis=1).min() for p in points])
    assert np.allclose(joint_path.deviation(points), brute, atol=1e-5)
