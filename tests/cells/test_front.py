"""Energy–time fronts on rpr3 (zonetraj.cells.front): the continuation, its re-checks, the fit."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from zonetraj.cells import front as front_module
from zonetraj.cells.front import (
    FIRST_POINT_LEAD,
    FrontOptions,
    cycle_front,
    energy_time_front,
    held_guess,
    hold_power_W,
    lower_hull,
    recheck_indices,
)
from zonetraj.errors import InputError, SolverError
from zonetraj.model.energy import copper_loss_J, motor_data_of
from zonetraj.planning import ObjectiveOptions, PlanOptions
from zonetraj.planning._bspline_starts import STRAIGHT_LINE

PAIR_A = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))
# The planner's energy objective adds ρ∫Σ(q̈/q̈_max)²dt, under 0.2 % of rpr3's energies
# (zonetraj.planning.objectives), and changes with T: energy optima at two durations, each within
# IPOPT's tol (1e-8) of its NLP's optimum, may differ by that share in the wrong direction.
REGULARIZATION_SHARE = 2e-3


@pytest.fixture(scope="module")
def progress() -> list[tuple[int, int]]:
    return []


@pytest.fixture(scope="module")
def front(rpr3, progress):
    """PAIR_A's free front with the defaults (8 points, span 3) and 2 re-checks."""
    return energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(recheck=2),
                             on_point=lambda i, total: progress.append((i, total)))


def test_points_run_from_above_the_minimum_time_to_span_times_it(front, progress):
    durations = np.array([p.duration_s for p in front.points])
    T_min = front.minimum_duration_s
    assert len(front.points) == 8 and np.all(np.diff(durations) > 0)
    np.testing.assert_allclose(durations[[0, -1]], [(1 + FIRST_POINT_LEAD) * T_min, 3 * T_min], rtol=1e-12)
    assert front.time_optimal.objective == "time" and front.time_optimal.duration_s == T_min
    assert all(p.plan.objective == "energy" and p.plan.mode == "free" for p in front.points)
    assert progress == [(i, 8) for i in range(1, 9)]


def test_the_front_does_not_rise_with_the_duration(front):
    """Each point an energy optimum at its T; a longer move may do the shorter one and hold still
    (no mechanical work), so E(T) is non-increasing up to the regularization's share."""
    energies = np.array([front.time_optimal_energy_J, *(p.energy_J for p in front.points)])
    assert np.all(energies[1:] <= energies[:-1] * (1 + REGULARIZATION_SHARE))
    assert energies[-1] < energies[0] / 2  # and it does fall: at 3 T_min far below the time-optimal energy


def test_warm_and_cold_solves_agree_at_the_rechecks(front):
    """At the re-checks the warm continuation is no worse than a cold solve by more than the
    regularization's share (it may be better: a cold solve may stop at another local optimum),
    and the point keeps the lower of the two."""
    checked = [i for i, p in enumerate(front.points) if p.cold_energy_J is not None]
    assert set(checked) == recheck_indices(8, 2) and len(checked) == 2
    for i in checked:
        point = front.points[i]
        assert point.warm_energy_J <= point.cold_energy_J * (1 + REGULARIZATION_SHARE)
        assert point.energy_J == min(point.warm_energy_J, point.cold_energy_J)
        assert point.cold_cpu_time_s > 0
    assert all(p.warm for i, p in enumerate(front.points) if i not in checked)


def test_each_point_keeps_its_lowest_solve_and_repairs_rises(front):
    """The kept energy is the lowest of the point's solves; the solve from the neighbour held at
    the goal ran exactly where the others rose above the neighbour's energy."""
    before = front.time_optimal_energy_J
    for point in front.points:
        solved = [e for e in (point.warm_energy_J, point.cold_energy_J, point.held_energy_J) if e is not None]
        assert point.energy_J == min(solved)
        first = min(e for e in (point.warm_energy_J, point.cold_energy_J) if e is not None)
        assert point.held_energy_J is None or first > before
        assert point.held == (point.held_energy_J is not None and point.energy_J == point.held_energy_J < first)
        before = point.energy_J


def test_the_held_guess_is_the_neighbour_then_its_goal(front):
    neighbour = front.points[2].plan
    longer = 1.4 * neighbour.duration_s
    guess = held_guess(neighbour, longer)
    assert guess.duration_s == longer
    t = np.linspace(0.0, longer, 400)
    _, q, qd, _ = guess.motion.evaluate(t)
    expected = neighbour.motion.evaluate(np.minimum(t, neighbour.duration_s))[1]
    span = np.ptp(expected, axis=0).max()
    np.testing.assert_allclose(q, expected, atol=1e-3 * span)  # a fit of as many spans: close, not exact
    np.testing.assert_array_equal(q[[0, -1]], expected[[0, -1]])
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)


def test_energies_are_the_plans_energies_under_the_model(front):
    for point in front.points:
        assert point.energy_J == pytest.approx(point.plan.energy_J, rel=1e-12)  # the mechanical model
    assert front.time_optimal_energy_J == pytest.approx(front.time_optimal.energy_J, rel=1e-12)
    assert front.hold_power_W == 0.0  # holding still does no mechanical work


def test_the_fit_is_a_convex_non_increasing_hull_below_every_point(front):
    durations, energies = front.hull
    assert durations[0] == front.minimum_duration_s and energies[0] == front.time_optimal_energy_J
    slopes = front.slopes
    assert np.all(slopes < 0) and np.all(np.diff(slopes) >= 0)
    for point in front.points:
        assert front.energy_at(point.duration_s) <= point.energy_J * (1 + 1e-12)
    on_hull = [p for p in front.points if p.duration_s in durations]
    assert on_hull and all(front.energy_at(p.duration_s) == pytest.approx(p.energy_J, rel=1e-12) for p in on_hull)
    beyond = durations[-1] * 1.5
    assert front.energy_at(beyond) == energies[-1] and front.marginal_J_per_s(beyond) == 0.0


def test_the_marginal_cost_is_the_fits_slope(front):
    durations, _ = front.hull
    for left, right in itertools.pairwise(durations):
        T, h = (2 * left + right) / 3, (right - left) / 10
        difference = (front.energy_at(T + h) - front.energy_at(T - h)) / (2 * h)
        assert front.marginal_J_per_s(T) == pytest.approx(difference, rel=1e-9)
    assert front.marginal_J_per_s(durations[0]) == front.slopes[0]  # from the right at a vertex


def test_the_knee_is_the_point_farthest_below_the_chord(front):
    durations = np.array([p.duration_s for p in front.points])
    energies = np.array([p.energy_J for p in front.points])
    x, y = (durations - durations[0]) / np.ptp(durations), (energies - energies.min()) / np.ptp(energies)
    below = (y[0] + (y[-1] - y[0]) * x) - y
    assert 0 < front.knee_index < 7 and np.all(below <= below[front.knee_index])


def test_rows_for_pareto_csv(front):
    rows = front.rows("pick")
    assert [r["duration_s"] for r in rows] == [p.duration_s for p in front.points]
    assert rows[0] == {"move": "pick", "mode": "free", "duration_s": front.points[0].duration_s,
                       "energy_J": front.points[0].energy_J}


def test_the_cycle_front_runs_from_the_minimum_to_every_move_at_its_last_vertex(front):
    cycle = np.array(cycle_front([front, front], dwell_s=0.5))
    durations, energies = front.hull
    np.testing.assert_allclose(cycle[0], [2 * durations[0] + 0.5, 2 * energies[0]], rtol=1e-12)
    np.testing.assert_allclose(cycle[-1], [2 * durations[-1] + 0.5, 2 * energies[-1]], rtol=1e-9)
    slopes = np.diff(cycle[:, 1]) / np.diff(cycle[:, 0])
    assert np.all(slopes < 0) and np.all(np.diff(slopes) >= -1e-9 * np.abs(slopes[1:]))
    with pytest.raises(InputError, match="dwell_s = -1 must be ≥ 0"):
        cycle_front([front], dwell_s=-1.0)


def test_energy_at_refuses_durations_below_the_minimum(front):
    with pytest.raises(InputError, match=r"below the move's time-optimal duration"):
        front.energy_at(front.minimum_duration_s * 0.9)


def test_lower_hull_drops_points_above_it():
    x = np.array([3.0, 0.0, 1.0, 2.0, 4.0])
    y = np.array([0.9, 4.0, 3.0, 1.5, 0.5])  # (1, 3) lies above the chord from (0, 4) to (2, 1.5)
    assert lower_hull(x, y).tolist() == [1, 3, 0, 4]


def test_holding_costs_the_copper_loss_of_gravitys_currents(rpr3):
    motors = motor_data_of(rpr3)
    options = PlanOptions(objective_options=ObjectiveOptions(energy_model="copper", motors=motors))
    q = PAIR_A[1]
    gravity = rpr3.dynamics.G(q)
    assert np.abs(gravity).max() > 0
    expected = copper_loss_J(np.array([0.0, 1.0]), np.array([gravity, gravity]), motors)  # 1 s of it
    assert hold_power_W(rpr3, q, options) == pytest.approx(expected, rel=1e-12)
    assert hold_power_W(rpr3, q, PlanOptions()) == 0.0


def test_a_front_under_the_copper_model_measures_copper(rpr3):
    motors = motor_data_of(rpr3)
    options = PlanOptions(objective_options=ObjectiveOptions(energy_model="copper", motors=motors))
    front = energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=2, recheck=0), options=options)
    for point in front.points:
        dense = point.plan.dense
        assert point.energy_J == pytest.approx(copper_loss_J(dense.t, dense.tau, motors), rel=1e-12)
    assert front.energy_model == "copper" and front.hold_power_W == hold_power_W(rpr3, front.goal, options)


@pytest.mark.parametrize(("kwargs", "message"), [({"points": 1}, "points = 1 must be an integer ≥ 2"),
                                                  ({"span": 1.01}, "span 1.01 must exceed 1.05"),
                                                  ({"recheck": 9}, "recheck 9 must be at most points = 8")])
def test_bad_arguments(kwargs, message):
    with pytest.raises(InputError, match=message):
        FrontOptions(**kwargs)


def _failing(monkeypatch, warm: bool, cold: bool):
    """front.plan failing the warm energy solves (those with a guess) and/or the cold ones."""
    real = front_module.plan

    def plan(robot, start, goal, zone, mode, objective, *, duration_s=None, options=PlanOptions()):
        if objective == "energy" and (warm if options.guess is not None else cold):
            raise SolverError("IPOPT failed (Restoration_Failed)", solver="ipopt", status="Restoration_Failed")
        return real(robot, start, goal, zone, mode, objective, duration_s=duration_s, options=options)

    monkeypatch.setattr(front_module, "plan", plan)


def test_a_failed_warm_point_is_solved_cold(rpr3, monkeypatch):
    _failing(monkeypatch, warm=True, cold=False)
    front = energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=2, recheck=1))
    assert all(not p.warm and p.warm_energy_J is None for p in front.points)
    assert all(p.plan.start_from == STRAIGHT_LINE for p in front.points)
    rechecked = front.points[-1]  # the retry is the re-check: its time is the point's
    assert rechecked.cold_energy_J == rechecked.energy_J and rechecked.cold_cpu_time_s is None
    assert rechecked.cold_status == rechecked.plan.solver_status


def test_a_failed_recheck_is_recorded(rpr3, monkeypatch):
    _failing(monkeypatch, warm=False, cold=True)
    front = energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=2, recheck=1))
    rechecked = front.points[-1]
    assert rechecked.warm and rechecked.cold_energy_J is None and rechecked.cold_status == "Restoration_Failed"
    assert front.points[0].cold_status is None


def test_a_warm_solve_rising_above_its_neighbour_is_solved_again_from_the_hold(rpr3, monkeypatch):
    """The stretched warm solves made three times costlier (their dense τ tripled): each rises
    above its neighbour, the solve from the held neighbour runs and is kept."""
    real = front_module.plan

    def plan(robot, start, goal, zone, mode, objective, *, duration_s=None, options=PlanOptions()):
        result = real(robot, start, goal, zone, mode, objective, duration_s=duration_s, options=options)
        guess = options.guess
        if objective == "energy" and guess is not None and guess.duration_s != duration_s:  # stretched, not held
            result = dataclasses.replace(result, dense=dataclasses.replace(result.dense, tau=3 * result.dense.tau))
        return result

    monkeypatch.setattr(front_module, "plan", plan)
    front = energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=3, recheck=0))
    before = front.time_optimal_energy_J
    for point in front.points:
        assert point.warm_energy_J > before and point.held and point.warm
        assert point.energy_J == point.held_energy_J < point.warm_energy_J
        before = point.energy_J


def test_a_point_failing_warm_and_cold_raises_with_its_status(rpr3, monkeypatch):
    _failing(monkeypatch, warm=True, cold=True)
    with pytest.raises(SolverError, match=r"point at T = [\d.]+ s failed warm and cold: IPOPT failed") as failed:
        energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=2, recheck=0))
    assert failed.value.status == "Restoration_Failed" and failed.value.solver == "ipopt"


def test_the_guess_of_the_options_is_not_used_for_the_first_plan(front, rpr3):
    """The continuation replaces the options' guess: a front with a guess gives the same T_min."""
    options = PlanOptions(guess=front.points[-1].plan)
    again = energy_time_front(rpr3, *PAIR_A, None, "free", front=FrontOptions(points=2, recheck=0), options=options)
    assert again.minimum_duration_s == front.minimum_duration_s


@pytest.mark.parametrize("points", [2, 3, 8, 9])
def test_rechecks_are_distinct_and_include_the_last_point(points):
    for recheck in range(points + 1):
        chosen = recheck_indices(points, recheck)
        assert len(chosen) == recheck and chosen <= set(range(points))
        assert recheck == 0 or points - 1 in chosen
        assert (0 in chosen) == (recheck == points)  # the first, warm from the time-optimal plan, last of all
