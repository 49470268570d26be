"""The takt split (zonetraj.cells.takt): a closed form, the optimality conditions on real fronts,
the baselines, and the slowed law of the speed override."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from zonetraj.cells.front import Front, FrontOptions, FrontPoint, cycle_front, energy_time_front, knee_index
from zonetraj.cells.takt import slowed_law, speed_override_split, split_takt, time_optimal_wait_split
from zonetraj.errors import InputError
from zonetraj.laws.law import MotionLaw
from zonetraj.planning import plan
from zonetraj.replay.engine import replay_model
from zonetraj.replay.inverse import mujoco_inverse

# Synthetic fronts E_i(T) = a_i/T from T_min,i to 3 T_min,i, sampled at SAMPLES geometric points.
SAMPLES = 400


@pytest.fixture(scope="module")
def carrier(planar2r):
    """A plan to fill the synthetic fronts' plan fields (the split reads durations and energies only)."""
    return plan(planar2r, np.zeros(2), np.full(2, 0.5), mode="naive", duration_s=1.0)


def synthetic(a: float, minimum_s: float, carrier) -> Front:
    durations = np.geomspace(minimum_s, 3 * minimum_s, SAMPLES)
    points = tuple(FrontPoint(duration_s=float(T), energy_J=a / T, plan=carrier, iterations=0, warm=True)
                   for T in durations[1:])
    return Front(mode="free", start=np.zeros(2), goal=np.zeros(2), minimum_duration_s=minimum_s, points=points,
                 knee_index=knee_index(durations[1:], a / durations[1:]), time_optimal=carrier,
                 time_optimal_energy_J=a / minimum_s, hold_power_W=0.0)


def test_the_split_of_two_inverse_fronts_is_the_closed_form(carrier):
    """min Σ aᵢ/Tᵢ s.t. ΣTᵢ = B: Tᵢ = B√aᵢ/Σ√aⱼ, E* = (Σ√aᵢ)²/B. The fit's chords lie above a/T by
    at most (1 − r^(−½))² of it over a step of ratio r, and the split's Tᵢ lands within a step
    of Tᵢ*: both bound the test's tolerances."""
    a, minimum, dwell, takt = np.array([1.0, 4.0]), np.array([0.5, 0.8]), 0.25, 3.25
    fronts = [synthetic(ai, mi, carrier) for ai, mi in zip(a, minimum)]
    budget = takt - dwell
    analytic = budget * np.sqrt(a) / np.sqrt(a).sum()
    assert np.all(analytic > minimum) and np.all(analytic < 3 * minimum)  # interior: the closed form holds
    best = np.sqrt(a).sum() ** 2 / budget
    step = 3 ** (1 / (SAMPLES - 1))
    gap = (1 - step ** -0.5) ** 2

    split = split_takt(fronts, dwell, takt)
    assert split.strategy == "energy_optimal" and split.idle_s == 0.0 and split.takt_s == takt
    assert split.durations_s.sum() == pytest.approx(budget, rel=1e-12)
    np.testing.assert_allclose(split.durations_s, analytic, rtol=step - 1)
    assert best <= split.predicted_energy_J <= best * (1 + gap)
    # λ = aᵢ/Tᵢ², the same for both moves at the optimum, within the fit's slopes over a step
    assert -split.marginal_J_per_s == pytest.approx(a[0] / analytic[0] ** 2, rel=2 * (step - 1))

    override = speed_override_split(fronts, dwell, takt)
    k = budget / minimum.sum()
    np.testing.assert_allclose(override.durations_s, k * minimum, rtol=1e-12)
    expected = (a / (k * minimum)).sum()
    assert expected <= override.predicted_energy_J <= expected * (1 + gap)

    wait = time_optimal_wait_split(fronts, dwell, takt)
    np.testing.assert_array_equal(wait.durations_s, minimum)
    assert wait.idle_s == pytest.approx(budget - minimum.sum(), rel=1e-12)
    assert wait.predicted_energy_J == pytest.approx((a / minimum).sum(), rel=1e-12)  # holding is free here

    # the order the closed form gives: (Σ√a)²/B ≤ Σ a/(k T_min) ≤ Σ a/T_min
    assert best < expected < (a / minimum).sum()
    assert split.predicted_energy_J < override.predicted_energy_J < wait.predicted_energy_J


def test_the_minimum_takt_puts_every_move_at_its_minimum_time(carrier):
    fronts = [synthetic(1.0, 0.5, carrier), synthetic(2.0, 1.0, carrier)]
    for split in (split_takt(fronts, 1.0, None), speed_override_split(fronts, 1.0, None),
                  time_optimal_wait_split(fronts, 1.0, None)):
        np.testing.assert_array_equal(split.durations_s, [0.5, 1.0])
        assert split.idle_s == 0.0 and split.takt_s == 2.5
        assert split.predicted_energy_J == pytest.approx(1.0 / 0.5 + 2.0 / 1.0, rel=1e-12)


def test_a_takt_beyond_the_fronts_is_idle_at_the_last_point(carrier):
    fronts = [synthetic(1.0, 0.5, carrier), synthetic(2.0, 1.0, carrier)]
    fronts[-1] = dataclasses.replace(fronts[-1], hold_power_W=3.0)
    split = split_takt(fronts, 0.0, 10.0)
    np.testing.assert_allclose(split.durations_s, [1.5, 3.0], rtol=1e-12)
    assert split.idle_s == pytest.approx(10.0 - 4.5) and split.marginal_J_per_s == 0.0
    assert split.predicted_energy_J == pytest.approx(1 / 1.5 + 2 / 3.0 + 3.0 * split.idle_s, rel=1e-9)
    wait = time_optimal_wait_split(fronts, 0.0, 10.0)
    assert wait.predicted_energy_J == pytest.approx(1 / 0.5 + 2 / 1.0 + 3.0 * (10.0 - 1.5), rel=1e-12)


def test_a_takt_below_the_minimum_is_refused_with_the_minimum(carrier):
    fronts = [synthetic(1.0, 0.5, carrier), synthetic(2.0, 1.0, carrier)]
    for split in (split_takt, speed_override_split, time_optimal_wait_split):
        with pytest.raises(InputError, match=r"takt 2 s is below the cycle's minimum 2.5 s \(Σ T_min 1.5 s \+ dwell "
                                             r"1 s\)"):
            split(fronts, 1.0, 2.0)
    with pytest.raises(InputError, match="at least one move"):
        split_takt([], 0.0, None)


@pytest.fixture(scope="module")
def moves(rpr3):
    """Two rpr3 moves' free fronts of 5 points: PAIR_A and back along another way."""
    pairs = [(np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])),
             (np.array([2.5, -0.22, 1.5]), np.array([1.0, 0.2, -0.5]))]
    return [energy_time_front(rpr3, start, goal, None, "free", front=FrontOptions(points=5, recheck=0))
            for start, goal in pairs]


def _subgradient(front: Front, T: float) -> tuple[float, float]:
    """(left, right) derivatives of the fit at T: −inf at T_min, 0 beyond the last vertex."""
    durations, _ = front.hull
    slopes = np.concatenate([[-np.inf], front.slopes, [0.0]])
    i = int(np.searchsorted(durations, T, side="left"))
    at_vertex = i < len(durations) and np.isclose(durations[i], T, rtol=1e-12, atol=0)
    return (slopes[i], slopes[i + 1]) if at_vertex else (slopes[i], slopes[i])


@pytest.mark.parametrize("share", [0.1, 0.4, 0.8])
def test_the_split_equalizes_marginal_costs_on_real_fronts(moves, share):
    """The KKT conditions of min Σ E_i(T_i), Σ T_i = B on convex fits: −λ within every move's
    subgradient; and no exchange of time between two moves lowers the energy."""
    minimum = sum(f.minimum_duration_s for f in moves)
    longest = sum(f.hull[0][-1] for f in moves)
    dwell = 0.5
    takt = minimum + dwell + share * (longest - minimum)
    split = split_takt(moves, dwell, takt)
    assert split.durations_s.sum() + dwell == pytest.approx(takt, rel=1e-12) and split.idle_s == 0.0
    marginal = split.marginal_J_per_s
    for front, T in zip(moves, split.durations_s):
        left, right = _subgradient(front, T)
        assert left - 1e-9 * abs(marginal) <= marginal <= right + 1e-9 * abs(marginal)
    energy = split.predicted_energy_J
    assert energy == pytest.approx(sum(f.energy_at(T) for f, T in zip(moves, split.durations_s)), rel=1e-12)
    for delta, (i, j) in itertools.product((1e-3, 1e-2, 1e-1), itertools.permutations(range(2))):
        moved = split.durations_s.copy()
        moved[i] += delta
        moved[j] -= delta
        if moved[j] >= moves[j].minimum_duration_s:
            assert sum(f.energy_at(T) for f, T in zip(moves, moved)) >= energy * (1 - 1e-12)
    assert split.predicted_energy_J <= speed_override_split(moves, dwell, takt).predicted_energy_J * (1 + 1e-12)
    cycle = np.array(cycle_front(moves, dwell))
    assert energy == pytest.approx(np.interp(takt, cycle[:, 0], cycle[:, 1]), rel=1e-9)


def _cubic(start: np.ndarray, goal: np.ndarray, duration: float, t: np.ndarray):
    """q, q̇, q̈ (K, n) at t (K,) of the cubic rest-to-rest law from start to goal in ``duration`` s."""
    sigma, delta = (t / duration)[:, None], goal - start
    return (start + delta * (3 * sigma**2 - 2 * sigma**3), delta * (6 * sigma - 6 * sigma**2) / duration,
            delta * (6 - 12 * sigma) / duration**2)


PAIR = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))


def test_slowed_law_scales_time_velocity_and_acceleration(rpr3):
    """A cubic rest-to-rest law slowed k times: t·k, q̇/k, q̈/k², q the same, τ MuJoCo's mj_inverse
    of the slowed state (the same model, up to rounding)."""
    duration, k = 1.0, 2.5
    t = np.linspace(0.0, duration, 201)
    law = MotionLaw.from_samples(rpr3, (t, *_cubic(*PAIR, duration, t)), method="test")
    slow = slowed_law(law, k, rpr3)
    np.testing.assert_array_equal(slow.q, law.q)
    np.testing.assert_allclose(slow.t, k * t, rtol=1e-15)
    np.testing.assert_allclose(slow.qd, law.qd / k, rtol=1e-15)
    np.testing.assert_allclose(slow.qdd, law.qdd / k**2, rtol=1e-15)
    # q̇ is the derivative in the slowed time: central differences err by h²/6·|q⃛| at most
    h, jerk = slow.t[1] - slow.t[0], 12 * np.abs(PAIR[1] - PAIR[0]).max() / (k * duration) ** 3
    np.testing.assert_allclose(np.gradient(slow.q, slow.t, axis=0)[1:-1], slow.qd[1:-1], atol=h**2 / 6 * jerk * 1.01)
    reference = mujoco_inverse(replay_model(rpr3), slow.q, slow.qd, slow.qdd)
    np.testing.assert_allclose(slow.tau, reference, atol=1e-9 * np.abs(reference).max())
    assert not np.allclose(slow.tau, law.tau)  # gravity stays: τ is not τ/k²
    assert slow.info["slowed_by"] == k and slow.method == "test"
    assert slowed_law(law, 1.0, rpr3).energy_J == pytest.approx(law.energy_J, rel=1e-12)


def test_slowed_law_at_a_period_ends_on_whole_periods(rpr3):
    """Resampled at dt: k·T rounded up to whole periods, the factor grown to match, and the
    samples those of the cubic of that duration (the law's quintic interpolation is exact for it)."""
    duration, k, dt = 1.0, 2.3456, 1e-3
    t = np.linspace(0.0, duration, 201)
    law = MotionLaw.from_samples(rpr3, (t, *_cubic(*PAIR, duration, t)), method="test")
    slow = slowed_law(law, k, rpr3, dt=dt)
    periods = int(np.ceil(k * duration / dt))
    assert len(slow.t) == periods + 1 and slow.t[-1] == pytest.approx(periods * dt, rel=1e-12)
    assert slow.info["slowed_by"] == pytest.approx(periods * dt / duration, rel=1e-12) and slow.info["slowed_by"] >= k
    for got, expected in zip((slow.q, slow.qd, slow.qdd), _cubic(*PAIR, periods * dt, slow.t)):
        np.testing.assert_allclose(got, expected, atol=1e-9)
    np.testing.assert_allclose(slow.tau, rpr3.dynamics.inverse(*_cubic(*PAIR, periods * dt, slow.t)), atol=1e-8)
    np.testing.assert_array_equal(slow.q[-1], law.q[-1])
    with pytest.raises(InputError, match="sample period"):
        slowed_law(law, k, rpr3, dt=0.5)


def test_slowed_law_refuses_speeding_up_and_other_arms(rpr3, planar2r):
    t = np.linspace(0.0, 1.0, 11)
    zeros = np.zeros((11, 3))
    law = MotionLaw.from_samples(rpr3, (t, zeros + 0.5, zeros, zeros), method="test")
    with pytest.raises(InputError, match=r"speed factor 0\.5 must be ≥ 1"):
        slowed_law(law, 0.5, rpr3)
    with pytest.raises(InputError, match="not planar2r's"):
        slowed_law(law, 2.0, planar2r)
