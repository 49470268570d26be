"""One pair compared across the modes on the paper's arm (plans, laws of every timing, MuJoCo
replays, failures as data), and the default endpoints on planar2r's zone bands."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.errors import SolverError
from zonetraj.model import motor_data_of
from zonetraj.planning import MODES, PlanOptions, TranscriptionOptions, plan
from zonetraj.study import Failure, LawResult, ModeResult, StudyOptions, compare_modes, default_endpoints, metrics_row
from zonetraj.study import comparison as comparison_module
from zonetraj.study.comparison import FREE_FROM_INSIDE, FREE_IS_INSIDE, FROM_FREE, FROM_FREE_FAILED
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def zone(rpr3):
    return analyze(rpr3, grid=61).zone


@pytest.fixture(scope="module")
def comparison(rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    return compare_modes(rpr3, zone, start, goal,
                         options=StudyOptions(transcription=TranscriptionOptions(intervals=25)))


def test_default_endpoints_lie_inside_the_zone(rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    assert zone.contains(start) and zone.contains(goal)
    assert np.all(rpr3.bounds[:, 0] <= start) and np.all(start <= rpr3.bounds[:, 1])


def test_every_mode_plans_and_every_timing_is_replayed(comparison):
    assert [r.mode for r in comparison.results] == list(MODES) and "line" in MODES
    assert not comparison.failures, comparison.failures
    for result in comparison.results:
        assert result.plan.duration_s == pytest.approx(comparison.duration_s)
        assert [law.timing for law in result.laws] == ["nlp", "toppra"]
        for law in result.laws:
            assert law.law.method == law.timing
            assert law.inverse.max_torque_error_fraction < 1e-6  # MuJoCo agrees with the law's τ
            assert law.track.at_goal
        # the equal-duration law is the plan's own motion at T (rounded up to whole 1 ms periods)
        assert 0 <= result.law("nlp").law.duration_s - comparison.duration_s < 1e-3


def test_energy_ordering_of_the_study(comparison):
    """Free relaxes inside, and both optimize what naive does not; line optimizes naive's timing
    on naive's path: E_free ≤ E_inside < E_naive and E_line < E_naive."""
    energy = {r.mode: r.plan.energy_J for r in comparison.results}
    assert energy["free"] <= energy["inside"] < energy["naive"]
    assert energy["line"] < energy["naive"]


def test_the_free_plan_notes_which_candidate_it_is(comparison):
    free, inside = comparison.result("free").plan, comparison.result("inside").plan
    if FREE_IS_INSIDE in free.notes:
        assert free.energy_J == inside.energy_J
    elif FREE_FROM_INSIDE in free.notes:
        assert free.start_from.startswith("a guess plan")
    else:
        assert free.start_from.endswith("from the straight line")


def test_zone_modes_keep_their_promise(comparison):
    fractions = {r.mode: r.plan.zone_time_fraction for r in comparison.results}
    assert fractions["inside"] == 1.0
    assert fractions["outside"] < fractions["inside"]
    rows = {(row["mode"], row["timing"]): row for row in comparison.rows()}
    assert rows["inside", "nlp"]["zone_time_fraction"] == 1.0  # the replayed motion too


def test_rows_hold_mujocos_numbers(comparison):
    rows = {(row["mode"], row["timing"]): row for row in comparison.rows()}
    assert len(rows) == len(MODES) * 2
    for result in comparison.results:
        for law in result.laws:
            row = rows[result.mode, law.timing]
            metrics = law.track.metrics
            assert row["energy_J"] == metrics.energy_J and row["positive_work_J"] == metrics.positive_work_J
            assert row["duration_s"] == law.law.duration_s and row["model_energy_J"] == law.law.energy_J
            assert row["peak_effort_fraction"] == np.nanmax(metrics.peak_effort_fraction)
            assert row["model_torque_error"] == law.inverse.max_torque_error_fraction
            assert row["solver_status"] == result.plan.solver_status and row["error"] is None
            # MuJoCo's tracked energy is the law's within the tracking's small difference
            assert row["energy_J"] == pytest.approx(law.law.energy_J, rel=5e-3)


def test_rows_hold_every_energy_model_of_the_track_replay(rpr3, comparison):
    """energy_<model>_J of the tracked τ and q̇: mechanical is energy_J; with η = 0 (rpr3's table)
    the bus never costs more than positive work nor that more than the mechanical energy; copper
    is ∫τᵀdiag(R/(k_t G)²)τ dt; the models needing motor data are None without them."""
    motors = motor_data_of(rpr3)
    assert motors is not None and motors.regeneration == 0
    rows = {(row["mode"], row["timing"]): row for row in comparison.rows()}
    for result in comparison.results:
        for law in result.laws:
            row, track = rows[result.mode, law.timing], law.track
            assert row["energy_mechanical_J"] == row["energy_J"]
            assert row["energy_bus_J"] <= row["energy_positive_J"] * (1 + 1e-12) <= row["energy_J"] * (1 + 1e-12)
            heat = (track.tau**2 * motors.resistance / (motors.torque_constant * motors.gear_ratio) ** 2).sum(axis=1)
            assert row["energy_copper_J"] == pytest.approx(np.trapezoid(heat, track.t), rel=1e-12)
            assert row["energy_electrical_J"] >= row["energy_bus_J"]  # the bus b(x) is increasing, the heat ≥ 0
            bare = metrics_row(result, law.timing)
            assert bare["energy_copper_J"] is None and bare["energy_electrical_J"] is None
            assert bare["energy_bus_J"] == row["energy_bus_J"]


def test_a_failed_law_is_reported_with_its_reason_and_keeps_the_plan(comparison):
    error = SolverError("TOPPRA found no feasible timing: test", solver="toppra", status="FailUncontrollable")
    inside = comparison.result("inside")
    broken = ModeResult("inside", inside.plan, laws=[LawResult("toppra", failure=Failure.of(error, "timing"))])
    row = metrics_row(broken, "toppra")
    assert row["error"] == "TOPPRA found no feasible timing: test" and row["failed_stage"] == "timing"
    assert row["solver_status"] == "FailUncontrollable" and row["energy_J"] is None and row["iterations"] > 0
    assert broken.failures == [Failure("timing", "TOPPRA found no feasible timing: test", "toppra",
                                       "FailUncontrollable")]


def test_a_duration_that_cannot_be_met_fails_every_mode_as_data(rpr3, zone):
    """Far too short a duration: every plan fails with IPOPT's report, the naive line with its
    limit check; nothing is raised."""
    start, goal = default_endpoints(rpr3, zone)
    failed = compare_modes(rpr3, zone, start, goal, options=StudyOptions(
        duration_s=0.05, replay=False, transcription=TranscriptionOptions(intervals=10)))
    assert len(failed.failures) == len(MODES)
    assert all(f.stage == "planning" for f in failed.failures)
    naive = failed.result("naive").failure
    assert naive.status == "not optimized" and naive.violated in ("velocity", "acceleration", "effort")
    rows = failed.rows()
    assert all(row["energy_J"] is None and row["error"] for row in rows)


def test_outside_plan_really_leaves_the_zone(planar2r, planar2r_zone):
    """By exact membership, not the smooth g (which lies up to the zone's band above score − α):
    on planar2r, start and goal lie in one band of the zone, so the middle of the motion can be
    and must be outside it."""
    zone = planar2r_zone
    start, goal = default_endpoints(planar2r, zone)
    outside = plan(planar2r, start, goal, zone=zone, mode="outside", duration_s=3.0,
                   options=PlanOptions(transcription=TranscriptionOptions(intervals=20)))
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


def _recording_plan(monkeypatch, fail_free_from_line: bool = False) -> list[tuple]:
    """The study's plan() calls as (mode, guess, plan); with ``fail_free_from_line`` the free
    solve from the straight line raises the SolverError IPOPT would."""
    calls: list[tuple] = []

    def recording(*args, **kwargs):
        mode, guess = kwargs["mode"], kwargs["options"].guess
        if fail_free_from_line and mode == "free" and guess is None:
            raise SolverError("IPOPT failed (Maximum_Iterations_Exceeded): test", solver="ipopt",
                              status="Maximum_Iterations_Exceeded")
        calls.append((mode, guess, plan(*args, **kwargs)))
        return calls[-1][2]

    monkeypatch.setattr(comparison_module, "plan", recording)
    return calls


def test_the_zone_modes_of_a_large_arm_start_from_the_free_solve_which_runs_once(rpr3, zone, monkeypatch):
    """from_free_joints at rpr3's 3 joints makes it a large arm: the free solve from the straight
    line runs first and once, inside and outside start from that very plan and say so, and the
    free mode still keeps the cheapest of its candidates."""
    calls = _recording_plan(monkeypatch)
    start, goal = default_endpoints(rpr3, zone)
    options = StudyOptions(timings=(), replay=False, transcription=TranscriptionOptions(intervals=25),
                           from_free_joints=rpr3.n)
    compared = compare_modes(rpr3, zone, start, goal, options=options)
    assert not compared.failures, compared.failures
    from_line = [result for mode, guess, result in calls if mode == "free" and guess is None]
    assert len(from_line) == 1
    guesses = {mode: guess for mode, guess, _ in calls if mode != "free"}
    assert guesses["inside"] is from_line[0] and guesses["outside"] is from_line[0]
    assert guesses["naive"] is None and guesses["line"] is None
    for mode in ("inside", "outside"):
        planned = compared.result(mode).plan
        assert planned.start_from.startswith("a guess plan") and FROM_FREE in planned.notes
    energies = [result.energy_J for mode, _, result in calls if mode in ("free", "inside")]
    assert compared.result("free").plan.energy_J == min(energies)


def test_the_zone_modes_start_from_the_straight_line_when_the_free_solve_fails(rpr3, zone, monkeypatch):
    calls = _recording_plan(monkeypatch, fail_free_from_line=True)
    start, goal = default_endpoints(rpr3, zone)
    options = StudyOptions(timings=(), replay=False, transcription=TranscriptionOptions(intervals=25),
                           from_free_joints=rpr3.n)
    compared = compare_modes(rpr3, zone, start, goal, options=options)
    assert {mode: guess for mode, guess, _ in calls if mode in ("inside", "outside")} == {"inside": None,
                                                                                        "outside": None}
    for mode in ("inside", "outside"):
        assert any(note.startswith(FROM_FREE_FAILED) and "Maximum_Iterations_Exceeded" in note
                   for note in compared.result(mode).plan.notes)
    assert compared.result("free").plan is not None  # from the inside plan, as without the rule
