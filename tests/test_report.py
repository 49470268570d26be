"""The comparison study and the main job (`zonetraj run`) on the paper's arm."""

from __future__ import annotations

import json

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.report import MODES, compare_modes, default_endpoints
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def zone(rpr3):
    return analyze(rpr3, grid=61).zone


@pytest.fixture(scope="module")
def comparison(rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    return compare_modes(rpr3, zone, start, goal, intervals=25)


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
            np.max(np.abs(result.plan.dense.tau) / comparison.robot.effort_limits))


def test_run_writes_the_whole_pipeline(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "--grid", "41", "--intervals", "20", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for mode in MODES:
        assert (out / mode / "plan.json").is_file() and (out / mode / "law.csv").is_file()
        assert mode in printed
    report = json.loads((out / "comparison.json").read_text())
    assert [m["mode"] for m in report["modes"]] == list(MODES)
    assert (out / "zone.json").is_file() and (out / "comparison.png").stat().st_size > 10_000
    assert any((out / "figures").glob("*.png"))


def test_run_rejects_a_bad_start(tmp_path, capsys):
    assert main(["run", "--start", "1,2", "--out", str(tmp_path / "x")]) == 2
    assert "--start has 2 values but rpr3 has 3 joints" in capsys.readouterr().err


def test_a_failed_law_is_reported_with_its_reason(comparison):
    import dataclasses

    broken = dataclasses.replace(comparison, results=[
        dataclasses.replace(comparison.results[0], law=None, error="TOPPRA found no feasible timing: test"),
        *comparison.results[1:]])
    assert broken.failures == [broken.results[0]]
    assert "toppra law failed: TOPPRA found no feasible timing: test" in broken.table()


def test_outside_plan_really_leaves_the_zone():
    """By exact membership, not the smooth g (which lies up to the zone's band above score − α):
    on planar2r, start and goal lie in one band of the zone, so the middle of the motion can be
    and must be outside it."""
    from zonetraj.planning import plan
    from zonetraj.robot import MODELS_DIR, load_robot

    robot = load_robot(MODELS_DIR / "planar2r.xml")
    zone = analyze(robot, grid=101).zone
    start, goal = default_endpoints(robot, zone)
    outside = plan(robot, start, goal, zone=zone, mode="outside", duration_s=3.0, intervals=20)
    t = outside.dense.t / outside.duration_s
    middle = (t > 0.3) & (t < 0.7)
    assert zone.contains(start) and zone.contains(goal)
    assert not zone.contains(outside.path[middle]).any()


def test_default_endpoints_share_a_connected_part_of_the_zone():
    from zonetraj.robot import MODELS_DIR, load_robot

    robot = load_robot(MODELS_DIR / "planar2r.xml")
    zone = analyze(robot, grid=101).zone
    start, goal = default_endpoints(robot, zone)
    assert zone.part(start) == zone.part(goal)


def test_energy_optimal_beats_the_straight_line_on_the_dense_samples_too():
    """On planar2r's default study the energy optimum is close to the straight line; with the
    energy integrated on the collocation points only, IPOPT placed the motion's work between
    them and its dense energy exceeded the line's by 1.6 % (32.3 J > 31.8 J). Integrated on the
    4N+1 check points it may exceed it only by the regularization's share and the quadrature's
    error (0.1 % allowed; the optimum here is all but the straight line)."""
    from zonetraj.planning import plan
    from zonetraj.robot import MODELS_DIR, load_robot

    robot = load_robot(MODELS_DIR / "planar2r.xml")
    zone = analyze(robot, grid=101).zone
    start, goal = default_endpoints(robot, zone)
    optimal, naive = (plan(robot, start, goal, zone=zone, mode=mode, duration_s=3.0, intervals=50)
                      for mode in ("free", "naive"))
    assert optimal.energy_J <= naive.energy_J * (1 + 1e-3)
    # The check-point quadrature still sees a little less than the dense samples (0.4 % here).
    assert optimal.objective_value == pytest.approx(optimal.energy_J, rel=5e-3)
