"""Placing configurations by the zone: seeded pairs inside it, and the zone's pick among
inverse-kinematics solutions."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model import point_function, solve_ik
from zonetraj.zones import pairs_in_zone, prefer_in_zone


def test_ik_finds_both_elbows_and_the_zone_picks_the_one_inside(rpr3, rpr3_zone):
    zone = rpr3_zone
    q = np.array([0.7, -0.3, 1.2])  # the other elbow, q3' = π − 1.2, needs q2' ≈ 0.062: inside the box
    target = NumericFunction(point_function(rpr3, "tool"))(q)[0]
    result = prefer_in_zone(solve_ik(rpr3, target, "tool"), zone)
    assert len(result.solutions) == 2
    for solution in result.solutions:
        np.testing.assert_allclose(NumericFunction(point_function(rpr3, "tool"))(solution)[0], target, atol=1e-6)
    scores = zone.score(result.solutions)
    inside = zone.contains(result.solutions)
    assert inside.any()
    assert zone.contains(result.q)
    assert zone.score(result.q) == pytest.approx(scores[inside].min())
    assert "inside the zone" in result.reason


def test_seeded_pairs_lie_inside_one_part_of_the_zone_far_apart_and_repeat(rpr3, rpr3_zone):
    pairs = pairs_in_zone(rpr3, rpr3_zone, 6, seed=3, min_separation=0.4)
    low, high = rpr3.bounds.T
    assert len(pairs) == 6
    for start, goal in pairs:
        assert np.all(rpr3_zone.g(np.array([start, goal])) <= -2e-2 + 1e-6)  # IPOPT's tolerance
        assert rpr3_zone.part(start) == rpr3_zone.part(goal)
        assert np.linalg.norm((goal - start) / (high - low)) >= 0.4
    again = pairs_in_zone(rpr3, rpr3_zone, 6, seed=3, min_separation=0.4)
    np.testing.assert_array_equal(np.array(pairs), np.array(again))
    other = pairs_in_zone(rpr3, rpr3_zone, 6, seed=4, min_separation=0.4)
    assert not np.array_equal(np.array(pairs), np.array(other))


def test_pairs_drawn_without_projection_spread_inside_the_zone(rpr3, rpr3_zone):
    """Rejection keeps each endpoint where it was drawn: none sits on the margin's level set, where
    projection puts the draws from outside, and a larger count extends a smaller one."""
    kept = pairs_in_zone(rpr3, rpr3_zone, 6, seed=3, min_separation=0.4, project=False)
    projected = pairs_in_zone(rpr3, rpr3_zone, 6, seed=3, min_separation=0.4)
    g_kept, g_projected = (rpr3_zone.g(np.array(pairs).reshape(-1, rpr3.n)) for pairs in (kept, projected))
    assert np.all(g_kept <= -2e-2) and np.all(rpr3_zone.contains(np.array(kept).reshape(-1, rpr3.n)))
    assert not np.any(np.isclose(g_kept, -2e-2, atol=1e-6)) and np.any(np.isclose(g_projected, -2e-2, atol=1e-6))
    fewer = pairs_in_zone(rpr3, rpr3_zone, 4, seed=3, min_separation=0.4, project=False)
    np.testing.assert_array_equal(np.array(fewer), np.array(kept[:4]))


def test_pairs_farther_apart_than_the_box_allows_are_refused(rpr3, rpr3_zone):
    with pytest.raises(InputError, match=r"drew only 0 of 2 start/goal pairs .* lower min_separation"):
        pairs_in_zone(rpr3, rpr3_zone, 2, seed=0, min_separation=2.0)  # the box's normalized diagonal is √3
