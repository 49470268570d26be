"""The comparison study on the paper's arm, and its default endpoints on planar2r's zone bands."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from zonetraj.errors import SolverError
from zonetraj.planning import MODES, TranscriptionOptions, plan
from zonetraj.study import Failure, compare_modes, default_endpoints
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def zone(rpr3):
    return analyze(rpr3, grid=61).zone


@pytest.fixture(scope="module")
def comparison(rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    return compare_modes(rpr3, zone, start, goal, transcription=TranscriptionOptions(intervals=25))


def test_default_endpoints_lie_inside_the_zone(rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    assert zone.contains(start) and zone.contains(goal)
    assert np.all(rpr3.bounds[:, 0] <= start) and np.all(start <= rpr3.bounds[:, 1])


def test_every_mode_plans_and_is_retimed(comparison):
    assert [r.mode for r in comparison.results] == list(MODES)
    assert not comparison.failures, [r.error for r in comparison.failures]
    for result in comparison.results:
        assert result.plan.duration_s == pytest.approx(comparison.duration_s)
        assert result.law.method == "toppra"


def test_energy_ordering_of_the_study(comparison):
    """Free relaxes inside, and both optimize what naive does not: E_free ≤ E_inside ≤ E_naive."""
    energy = {r.mode: r.plan.energy_J for r in comparison.results}
    assert energy["free"] <= energy["inside"]
    assert energy["inside"] < energy["naive"]


def test_zone_modes_keep_their_promise(comparison):
    fractions = {r.mode: r.plan.zone_time_fraction for r in comparison.results}
    assert fractions["inside"] == 1.0
    assert fractions["outside"] < fractions["inside"]


def test_report_rows_match_plans_and_laws(comparison):
    rows = {row["mode"]: row for row in comparison.rows()}
    for result in comparison.results:
        row = rows[result.mode]
        assert row["energy_J"] == result.plan.energy_J
        assert row["law_duration_s"] == result.law.duration
        assert row["peak_effort_fraction"] == pytest.approx(
            np.max(np.abs(result.plan.dense.tau) / comparison.limits.effort))


def test_a_failed_law_is_reported_with_its_reason(comparison):
    error = SolverError("TOPPRA found no feasible timing: test", solver="toppra", status="FailUncontrollable")
    failure = Failure.of(error)
    broken = dataclasses.replace(comparison, results=[
        dataclasses.replace(comparison.results[0], law=None, failure=failure), *comparison.results[1:]])
    assert broken.failures == [broken.results[0]]
    assert "toppra law failed: TOPPRA found no feasible timing: test" in broken.table()
    row = broken.rows()[0]
    assert row["failure"] == {"message": "TOPPRA found no feasible timing: test", "solver": "toppra",
                              "status": "FailUncontrollable", "iterations": None, "violated": None}
    assert row["energy_J"] == comparison.results[0].plan.energy_J  # the plan survives a failed law


def test_outside_plan_really_leaves_the_zone(planar2r, planar2r_zone):
    """By exact membership, not the smooth g (which lies up to the zone's band above score − α):
    on planar2r, start and goal lie in one band of the zone, so the middle of the motion can be
    and must be outside it."""
    zone = planar2r_zone
    start, goal = default_endpoints(planar2r, zone)
    outside = plan(planar2r, start, goal, zone=zone, mode="outside", duration_s=3.0,
                   transcription=TranscriptionOptions(intervals=20))
    t = outside.dense.t / outside.duration_s
    middle = (t > 0.3) & (t < 0.7)
    assert zone.contains(start) and zone.contains(goal)
    assert not zone.contains(outside.path[middle]).any()


def test_default_endpoints_share_a_connected_part_of_the_zone(planar2r, planar2r_zone):
    start, goal = default_endpoints(planar2r, planar2r_zone)
    assert planar2r_zone.part(start) == planar2r_zone.part(goal)


def test_energy_optimal_beats_the_straight_line_on_the_dense_samples_too(planar2r, planar2r_zone):
    """On planar2r's default study the energy optimum is close to the straight line; with the
    energy integrated on the collocation points only, IPOPT placed the motion's work between
    them and its dense energy exceeded the line's by 1.6 % (32.3 J > 31.8 J). Integrated on the
    4N+1 check points it may exceed it only by the regularization's share and the quadrature's
    error (0.1 % allowed; the optimum here is all but the straight line)."""
    start, goal = default_endpoints(planar2r, planar2r_zone)
    optimal, naive = (plan(planar2r, start, goal, zone=planar2r_zone, mode=mode, duration_s=3.0)
                      for mode in ("free", "naive"))
    assert optimal.energy_J <= naive.energy_J * (1 + 1e-3)
    # The check-point quadrature still sees a little less than the dense samples (0.4 % here).
    assert optimal.objective_value == pytest.approx(optimal.energy_J, rel=5e-3)
