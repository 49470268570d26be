"""Placing configurations by the zone: the zone's pick among inverse-kinematics solutions."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj._core.compiled import NumericFunction
from zonetraj.model import point_function, solve_ik
from zonetraj.zones import prefer_in_zone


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
