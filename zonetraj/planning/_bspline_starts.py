"""The B-spline solves of one plan: two starts from the straight line, and the better kept.

The planning NLPs have several local optima, and which one IPOPT reaches moves with small
changes of the start (docs/planning.md, "The guard"). From the straight line a plan therefore
runs two starts at its K spans and keeps the lower objective:

1. the direct start: the exact NLP from the straight line;
2. the coarse start: the NLP at half the spans from the straight line — for an energy
   objective with the energy smoothed (ε = SMOOTHING_FRACTION of the straight line's mean
   mechanical power, no slacks) — whose motion then starts the exact NLP at K spans.

``SolverOptions.starts`` may run one of them only. A guess plan (``started_from`` not the
straight line) is solved once, exactly, from the guess.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from zonetraj.model.energy import mechanical_energy_J
from zonetraj.model.robot import Robot
from zonetraj.planning._bspline_nlp import BSplineNLP
from zonetraj.planning._nlp import NLPProblem, NLPSolution, Structure
from zonetraj.planning.options import STARTS, Start
from zonetraj.planning.result import Motion

STRAIGHT_LINE = "the straight line"
# ε of the coarse start's smoothed stage as a fraction of the straight line's mean mechanical
# power (W): scaled to the motion, for an ε fixed by the arm's limits over-smoothed cheap motions.
SMOOTHING_FRACTION = 0.05


def smoothing_W(robot: Robot, line: Motion) -> float:
    """ε (W) of a smoothed stage: SMOOTHING_FRACTION of ``line``'s mean mechanical power
    ∫Σ|τᵢq̇ᵢ|dt / T on its dense samples (the smallest positive float for a motion without work)."""
    t, q, qd, qdd = line.sample(10)
    power = mechanical_energy_J(t, robot.dynamics.inverse(q, qd, qdd), qd) / line.duration_s
    return max(SMOOTHING_FRACTION * power, np.finfo(float).tiny)


def solve_exact(problem: NLPProblem) -> NLPSolution:
    """One B-spline solve of ``problem`` from its guess."""
    return BSplineNLP.of(Structure.of(problem), problem.intervals, problem.ipopt_options).solve(problem)


def coarse_spans(intervals: int) -> int:
    """The coarse start's knot spans: half the plan's."""
    return intervals // 2


def _coarse_start(problem: NLPProblem) -> tuple[list[NLPSolution], NLPSolution | None]:
    """The coarse start's solves in order, and the exact solve at the problem's spans from its
    motion (None if the coarse solve failed)."""
    # Half the spans: with an even number of spans the coarse knots are fine knots, so the coarse
    # motion is exactly a spline of the fine ones (knot insertion), within the same bounds.
    coarse = dataclasses.replace(problem, intervals=coarse_spans(problem.intervals))
    if problem.objective.power_weight > 0:
        coarse = dataclasses.replace(coarse, smoothing_W=smoothing_W(problem.robot, problem.guess))
    first = solve_exact(coarse)
    if not first.success:
        return [first], None
    refined = solve_exact(dataclasses.replace(problem, guess=first.motion))
    return [first, refined], refined


def solve_bspline(problem: NLPProblem, started_from: str,
                  starts: tuple[Start, ...] = STARTS) -> tuple[NLPSolution, str]:
    """The kept solution (with the iterations and IPOPT time of every solve) and how it was
    started; a failed solution only if no start succeeded. ``starts``: which of the two run
    from the straight line (the coarse one only with at least 4 spans)."""
    if started_from != STRAIGHT_LINE:
        return solve_exact(problem), started_from
    runs: list[tuple[NLPSolution, str]] = []  # each start's last solve, and how it started
    solves: list[NLPSolution] = []
    coarse = coarse_spans(problem.intervals)
    if "direct" in starts or coarse < 2:
        solves.append(solve_exact(problem))
        runs.append((solves[-1], STRAIGHT_LINE))
    if "coarse" in starts and coarse >= 2:
        coarse_solves, refined = _coarse_start(problem)
        solves += coarse_solves
        runs.append((refined or coarse_solves[-1], f"a {coarse}-span plan from the straight line"))
    succeeded = [run for run in runs if run[0].success]
    kept, how = min(succeeded, key=lambda run: run[0].objective) if succeeded else runs[0]
    total = dataclasses.replace(kept, iterations=sum(s.iterations for s in solves),
                                wall_time_s=sum(s.wall_time_s for s in solves))
    if len(runs) == 1:
        return total, how
    others = [f"{other}: {s.objective:.6g}" if s.success else f"{other}: failed" for s, other in runs if s is not kept]
    return total, f"{how}, the lower objective ({kept.objective:.6g}) of two starts ({'; '.join(others)})"
