"""The split of a takt time over a cycle's moves, by three strategies, and the slowed law of
the speed-override baseline.

- ``energy_optimal``: durations T_i minimizing Σ E_i(T_i) subject to Σ T_i + dwell ≤ takt on the
  moves' fits (:class:`zonetraj.cells.front.Front`: convex, non-increasing, piecewise linear).
  The optimum equalizes the marginal costs, dE_i/dT_i = −λ for every move not at an end of its
  fit. On piecewise-linear fits the λ sweep is exact without bisection: every move starts at
  T_min, and the time is handed out segment by segment, steepest (most J saved per s) first
  — convexity keeps each move's segments in their order — until the takt is used; the segment
  it ends in gives λ. Only the move owning that segment ends between two of its measured points.
- ``speed_override``: one factor k for every move, T_i = k·T_min,i, filling the takt (industrial
  practice: the time-optimal laws slowed by one override, :func:`slowed_law`).
- ``time_optimal_wait``: every move at T_min,i, the rest of the takt waited at the last point.

Predicted energies are the fits' at the durations (energy-optimal plans there; for the speed
override a lower bound of the slowed time-optimal laws' energy, which :func:`slowed_law` lets
one measure), plus the idle time held at the last move's goal (``Front.hold_power_W``: 0 under
the mechanical models, where holding still does no work; the holding currents' copper loss
under ``copper`` and ``electrical``). The dwells are left out of every strategy's energy: the
same holds at the same points for the same time in all three.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from zonetraj._core import checks
from zonetraj._core.periods import sample_times
from zonetraj.cells.front import Front, check_dwell, steepest_segments
from zonetraj.errors import InputError
from zonetraj.laws.law import MotionLaw, check_sample_period
from zonetraj.model.robot import Robot

Strategy = Literal["energy_optimal", "speed_override", "time_optimal_wait"]
STRATEGIES: tuple[Strategy, ...] = get_args(Strategy)


@dataclass(frozen=True)
class TaktSplit:
    """The moves' durations under one strategy (module docstring).

    Attributes:
        strategy: ``energy_optimal`` | ``speed_override`` | ``time_optimal_wait``.
        durations_s: (moves,) T_i, s.
        predicted_energy_J: Σ E_i(T_i) on the fronts' fits plus the idle time's holding energy, J.
        idle_s: the takt's time left after the moves and the dwells, s, waited at the last point.
        marginal_J_per_s: the common dE_i/dT_i = −λ, J/s (≤ 0) of the moves not at an end of their
            fit for ``energy_optimal`` (0 when time is idle); None for the other strategies.
        takt_s: the takt, s (Σ T_min + dwell for the minimum).
    """

    strategy: Strategy
    durations_s: np.ndarray
    predicted_energy_J: float
    idle_s: float
    marginal_J_per_s: float | None = None
    takt_s: float = 0.0


def _budget(fronts: list[Front], dwell_s: float, takt_s: float | None) -> tuple[float, float]:
    """(the takt in s, the time beyond every move at T_min in s) of a takt (None: the minimum)."""
    if not fronts:
        raise InputError("a cycle needs at least one move: give one front per move")
    return check_takt([f.minimum_duration_s for f in fronts], dwell_s, takt_s)


def check_takt(minimum_durations_s: Sequence[float], dwell_s: float, takt_s: float | None) -> tuple[float, float]:
    """(the takt in s, the time beyond every move at its minimum duration in s) of a cycle whose
    moves take at least ``minimum_durations_s`` (s each) with ``dwell_s`` (s) of dwells in all,
    for the takt ``takt_s`` (s; None: the minimum).

    Raises:
        InputError: a negative dwell, or takt < Σ T_min + dwell (the message gives that minimum).
    """
    dwell = check_dwell(dwell_s)
    minimum = float(sum(minimum_durations_s)) + dwell
    if takt_s is None:
        return minimum, 0.0
    takt = checks.real(takt_s, "takt_s", positive=True)
    if takt < minimum * (1 - 1e-12):
        raise InputError(f"takt {takt:g} s is below the cycle's minimum {minimum:.6g} s (Σ T_min "
                         f"{minimum - dwell:.6g} s + dwell {dwell:g} s): give a takt of at least that, or the minimum")
    return takt, max(0.0, takt - minimum)


def _idle_energy_J(fronts: list[Front], idle_s: float) -> float:
    return idle_s * fronts[-1].hold_power_W


def split_takt(fronts: list[Front], dwell_s: float, takt_s: float | None) -> TaktSplit:
    """The energy-optimal durations of the moves (module docstring) for the takt ``takt_s`` (s;
    None: the minimum, every move at T_min) with ``dwell_s`` (s) of dwells in all.

    Raises:
        InputError: no fronts, a negative dwell, or takt < Σ T_min + dwell (the message gives that minimum).
    """
    takt, spare = _budget(fronts, dwell_s, takt_s)
    durations = np.array([f.minimum_duration_s for f in fronts])
    left, marginal = spare, 0.0
    for i, length, slope in steepest_segments(fronts):
        if left <= 0:
            break
        used = min(length, left)
        durations[i] += used
        left -= used
        marginal = slope
    if left > 0:
        marginal = 0.0  # every move at its fit's lowest point: the rest is idle
    # A takt ending exactly at a vertex leaves λ anywhere between the slopes around it; the
    # segment that last got time is reported.
    idle = max(0.0, left)
    energy = sum(f.energy_at(T) for f, T in zip(fronts, durations)) + _idle_energy_J(fronts, idle)
    return TaktSplit("energy_optimal", durations, float(energy), idle, marginal, takt)


def speed_override_split(fronts: list[Front], dwell_s: float, takt_s: float | None) -> TaktSplit:
    """One factor k ≥ 1 for every move, T_i = k·T_min,i, with Σ T_i + dwell = takt (s; None:
    the minimum, k = 1). Errors as :func:`split_takt`'s."""
    takt, spare = _budget(fronts, dwell_s, takt_s)
    minimum = np.array([f.minimum_duration_s for f in fronts])
    durations = minimum * (1 + spare / minimum.sum())
    energy = sum(f.energy_at(T) for f, T in zip(fronts, durations))
    return TaktSplit("speed_override", durations, float(energy), 0.0, None, takt)


def time_optimal_wait_split(fronts: list[Front], dwell_s: float, takt_s: float | None) -> TaktSplit:
    """Every move at T_min,i, the rest of the takt (s; None: the minimum) waited at the last
    point. Errors as :func:`split_takt`'s."""
    takt, spare = _budget(fronts, dwell_s, takt_s)
    energy = sum(f.time_optimal_energy_J for f in fronts) + _idle_energy_J(fronts, spare)
    return TaktSplit("time_optimal_wait", np.array([f.minimum_duration_s for f in fronts]), float(energy), spare,
                     None, takt)


def slowed_law(law: MotionLaw, factor: float, robot: Robot, *, dt: float | None = None) -> MotionLaw:
    """``law`` played ``factor`` = k (≥ 1) times slower: t' = k·t, q'(t') = q(t'/k), q̇' = q̇/k,
    q̈' = q̈/k², τ' recomputed by ``robot.dynamics.inverse`` (gravity does not slow down).

    Args:
        dt: None keeps the law's samples, at k times their period; a period (s) samples the slowed
            law at it instead, over k·T rounded up to whole periods (the factor grows by at most
            dt/(k·T) so that the last sample is the goal: ``info["slowed_by"]`` is the one used),
            q, q̇, q̈ between the law's samples by :meth:`MotionLaw.eval` (exact for a law of degree ≤ 5).

    Raises:
        InputError: factor not a number ≥ 1, a bad dt, or the law of another arm.
    """
    k = checks.real(factor, "speed factor", positive=True)
    if k < 1:
        raise InputError(f"speed factor {k:g} must be ≥ 1: a slowed law keeps its limits, a sped-up one may not")
    if law.model_hash != robot.model_hash:
        raise InputError(f"the law was made for the model {law.model_hash[:12]}, not {robot.name}'s "
                         f"({robot.model_hash[:12]}): slow it with the arm it was made for")
    if dt is None:
        t, q, qd, qdd = law.t * k, law.q, law.qd, law.qdd
    else:
        check_sample_period(dt)
        t, rounding = sample_times(k * law.duration_s, dt)
        k /= rounding
        state = law.eval(np.minimum(law.t[0] + t / k, law.t[-1]))
        q, qd, qdd = state.q, state.qd, state.qdd
    qd, qdd = qd / k, qdd / k**2
    tau = robot.dynamics.inverse(q, qd, qdd)
    info = {**law.info, "slowed_by": k, "slowed_from": law.method}
    return dataclasses.replace(law, t=t, q=q, qd=qd, qdd=qdd, tau=tau, info=info)
