"""The inside retry through the zone (zonetraj.planning.zone_path) on rpr3, whose default
endpoints' straight line leaves its zone: the waypoints join the endpoints inside the zone, the
motion through them rests on the endpoints, a failed inside solve solved again from it keeps the
zone and counts both solves, and the default leaves 3-joint arms to Hermite–Simpson."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.planning import PlanOptions, TranscriptionOptions, ZoneModeOptions, plan, planner, zone_path
from zonetraj.planning._bspline_starts import STRAIGHT_LINE
from zonetraj.study import default_endpoints

MARGIN = ZoneModeOptions().margin
SPANS = TranscriptionOptions(intervals=25)


@pytest.fixture(scope="module")
def endpoints(rpr3, rpr3_zone):
    start, goal = default_endpoints(rpr3, rpr3_zone)
    assert zone_path.line_leaves_zone(rpr3_zone, start, goal, MARGIN)  # what makes the path start apply
    return start, goal


def test_the_waypoints_join_the_endpoints_inside_the_zone(rpr3, rpr3_zone, endpoints):
    start, goal = endpoints
    waypoints = zone_path.zone_waypoints(rpr3, rpr3_zone, start, goal, MARGIN)
    np.testing.assert_array_equal(waypoints[0], start)
    np.testing.assert_array_equal(waypoints[-1], goal)
    s = np.linspace(0.0, 1.0, zone_path.EDGE_POINTS + 2)[:, None, None]
    checked = waypoints[:-1] + s * (waypoints[1:] - waypoints[:-1])  # every segment's checked points
    assert rpr3_zone.g(checked.reshape(-1, rpr3.n)).max() <= -MARGIN
    again = zone_path.zone_waypoints(rpr3, rpr3_zone, start, goal, MARGIN)
    np.testing.assert_array_equal(again, waypoints)  # seeded: a plan is deterministic


def test_the_motion_through_the_waypoints_rests_on_the_endpoints(rpr3, rpr3_zone, endpoints):
    start, goal = endpoints
    waypoints = zone_path.zone_waypoints(rpr3, rpr3_zone, start, goal, MARGIN)
    motion = zone_path.waypoint_motion(waypoints, 2.0, 28, 3)
    _, q, qd, _ = motion.evaluate(np.array([0.0, 2.0]))
    np.testing.assert_array_equal(q, [start, goal])
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)


def _failing_first_solve(monkeypatch) -> list:
    """The planner's B-spline solve from its start made to fail as IPOPT's iteration cap does
    (its motion and counts kept); the retry's solve_exact is the real one. Returns the
    failed solutions."""
    failed = []
    real = planner.solve_bspline

    def failing(problem, started_from, starts):
        solution, how = real(problem, started_from, starts)
        failed.append(dataclasses.replace(solution, success=False, status="Maximum_Iterations_Exceeded"))
        return failed[-1], how

    monkeypatch.setattr(planner, "solve_bspline", failing)
    return failed


def test_a_failed_inside_solve_is_solved_again_from_the_path_on_a_large_enough_arm(rpr3, rpr3_zone, endpoints,
                                                                                   monkeypatch):
    failed = _failing_first_solve(monkeypatch)
    options = PlanOptions(transcription=SPANS, zone_options=ZoneModeOptions(path_retry_joints=rpr3.n))
    through = plan(rpr3, *endpoints, zone=rpr3_zone, mode="inside", duration_s=2.0, options=options)
    assert through.start_from.startswith("a path through the zone") and through.representation == "bspline"
    assert through.start_from.endswith(f"after the solve from {STRAIGHT_LINE} failed")
    assert through.zone_time_fraction == 1.0
    assert through.iterations > failed[0].iterations  # both solves counted
    assert any("solved again from a path through the zone" in note for note in through.notes)
    default = plan(rpr3, *endpoints, zone=rpr3_zone, mode="inside", duration_s=2.0,
                   options=PlanOptions(transcription=SPANS))
    assert "Hermite–Simpson" in default.start_from  # 3 joints < the default 6: straight to the fallback


def test_no_roadmap_path_leaves_the_failure_to_the_fallback_and_says_so(rpr3, rpr3_zone, endpoints, monkeypatch):
    _failing_first_solve(monkeypatch)
    monkeypatch.setattr(zone_path, "ROADMAP_SAMPLES", 0)  # the endpoints alone: their segment leaves the zone
    assert zone_path.zone_waypoints(rpr3, rpr3_zone, *endpoints, MARGIN) is None
    options = PlanOptions(transcription=SPANS, zone_options=ZoneModeOptions(path_retry_joints=rpr3.n))
    result = plan(rpr3, *endpoints, zone=rpr3_zone, mode="inside", duration_s=2.0, options=options)
    assert "Hermite–Simpson" in result.start_from
    assert any("no roadmap path" in note for note in result.notes)


def test_a_bad_path_retry_setting_is_one_line_naming_it():
    with pytest.raises(InputError, match="path_retry_joints = 0 must be an integer ≥ 1"):
        ZoneModeOptions(path_retry_joints=0)
