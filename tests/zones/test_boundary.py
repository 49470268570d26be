"""One criterion at the zone's boundary: ``contains`` ⇔ ``distance_outside`` ≤ 0, and every
endpoint the zone contains is accepted by the planner's ``inside`` endpoint check (moved, with a
note, when it lies in the boundary layer where g > −margin)."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.planning import PlanOptions, TranscriptionOptions, ZoneModeOptions, plan
from zonetraj.planning.zone_modes import BOUNDARY_REACH, endpoint_place, inside_endpoints

OPTIONS = ZoneModeOptions()
# rpr3's zone holds the band q3 = 0; these lie deep inside it and well outside it.
DEEP = np.array([0.5, 0.3, 0.0])


def boundary_points(robot, zone, count: int, seed: int) -> np.ndarray:
    """(count, n) points within ~1e-12 of the zone's edge, on either side: bisection on the
    score between DEEP and seeded random points outside the zone."""
    rng = np.random.default_rng(seed)
    low, high = robot.bounds.T
    far = low + rng.random((20 * count, robot.n)) * (high - low)
    far = far[~zone.contains(far)][:count]
    inner, outer = np.tile(DEEP, (len(far), 1)), far
    for _ in range(45):
        middle = 0.5 * (inner + outer)
        inside = zone.contains(middle)
        inner[inside], outer[~inside] = middle[inside], middle[~inside]
    return np.vstack([inner, outer])


@pytest.fixture(scope="module")
def near_edge(rpr3, rpr3_zone) -> np.ndarray:
    """Points at the edge, a seeded uniform sample of the box, and points in the boundary layer."""
    rng = np.random.default_rng(5)
    low, high = rpr3.bounds.T
    uniform = low + rng.random((20_000, rpr3.n)) * (high - low)
    return np.vstack([boundary_points(rpr3, rpr3_zone, 200, seed=4), uniform])


def test_contains_exactly_when_distance_outside_is_zero(rpr3_zone, near_edge):
    inside = rpr3_zone.contains(near_edge)
    distance = rpr3_zone.distance_outside(near_edge)
    assert 0.1 < inside.mean() < 0.9
    np.testing.assert_array_equal(inside, distance <= 0)
    np.testing.assert_array_equal(inside, rpr3_zone.score(near_edge) <= rpr3_zone.alpha)  # the definition
    assert np.all(distance >= 0)
    # the single points agree with the batch
    for q in near_edge[:400:7]:
        assert rpr3_zone.contains(q) == (rpr3_zone.distance_outside(q) <= 0)


def test_every_contained_endpoint_is_placed_inside_or_on_the_boundary_layer(rpr3_zone, near_edge):
    margin = OPTIONS.margin
    places = np.array([endpoint_place(rpr3_zone, q, margin) for q in near_edge])
    inside = rpr3_zone.contains(near_edge)
    np.testing.assert_array_equal(places == "outside", ~inside)
    np.testing.assert_array_equal(places == "inside", rpr3_zone.g(near_edge) <= -margin)
    assert (places == "boundary").sum() >= 200  # the edge points contained, and a layer of the sample


def test_the_planners_check_accepts_every_contained_point(rpr3, rpr3_zone, near_edge):
    """Of the edge points and the first 2,000 of the sample: each point the zone contains is
    accepted — kept when g certifies it, else moved by at most BOUNDARY_REACH of each range to
    g ≤ −2·margin (to IPOPT's tolerance; g ≤ −margin is what the planner needs) and noted —
    and each point it does not contain is refused."""
    margin = OPTIONS.margin
    points = near_edge[:2400]
    inside = rpr3_zone.contains(points)
    reach = BOUNDARY_REACH * (rpr3.bounds[:, 1] - rpr3.bounds[:, 0])
    moved = 0
    for q in points[inside]:
        notes: list[str] = []
        start, goal = inside_endpoints(rpr3, rpr3_zone, q, DEEP, OPTIONS, notes)
        assert endpoint_place(rpr3_zone, start, margin) == "inside" and rpr3_zone.contains(start)
        assert np.all(np.abs(start - q) <= reach + 1e-12)
        np.testing.assert_array_equal(goal, DEEP)
        if float(rpr3_zone.g(q)) > -margin:
            assert len(notes) == 1 and notes[0].startswith("start projected into the zone from its boundary layer")
            moved += 1
        else:
            assert notes == [] and np.array_equal(start, q)
    assert moved >= 200
    for q in points[~inside][::50]:
        with pytest.raises(InputError, match=r"not inside the zone \(score above alpha\): start"):
            inside_endpoints(rpr3, rpr3_zone, q, DEEP, OPTIONS, [])


def test_a_plan_between_edge_points_stays_inside(rpr3, rpr3_zone):
    start, goal = boundary_points(rpr3, rpr3_zone, 2, seed=11)[:2]
    assert rpr3_zone.contains(np.array([start, goal])).all()
    result = plan(rpr3, start, goal, zone=rpr3_zone, mode="inside", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=20)))
    assert result.solver_status == "Solve_Succeeded"
    assert [note.split(" ")[0] for note in result.notes if "projected" in note] == ["start", "goal"]
    assert rpr3_zone.contains_path(result.dense.q)
