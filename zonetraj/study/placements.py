"""Matched placements: the same motion placed in the zone and in its complement, each planned free.

The paper's claim in its direct form — does putting a task where the zone is make it cheaper?
A motion is a joint displacement Δq (n,), drawn from the study's seed; it is *placed* by choosing
a start s with s and s + Δq both in the joint box and both in one region, the zone or its
complement (exact membership, ``Zone.contains``), P times per region. Every placement of one
motion is planned ``free`` (the zone ignored) for minimum energy at one common T: the largest of
the placements' own :func:`~zonetraj.study.comparison.pair_duration`, so that the straight line of
every placement keeps the limits at it. Beside each plan's energy, each row holds what a designer
could compute without planning, along the straight segment s → s + Δq: the inertia predictor (the
mean of ΔqᵀM(q)Δq) and the mean zone score, and the potential climbed, which bounds any
rest-to-rest energy from below (:func:`gravity_bound_J`). :mod:`zonetraj.study.placement_summary`
says what the rows show.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, ZonetrajError
from zonetraj.model.robot import Robot
from zonetraj.planning.result import Plan
from zonetraj.study.comparison import Failure, free_plan, pair_duration
from zonetraj.study.options import StudyOptions
from zonetraj.study.pairs import MIN_PAIR_DISTANCE
from zonetraj.zones.zone import Zone

Region = Literal["zone", "complement"]
REGIONS: tuple[Region, ...] = ("zone", "complement")
# Placements of each motion per region: three give a mean that one bad local optimum cannot swing.
DEFAULT_PER_REGION = 3
# Starts drawn at once per motion and per try; a motion whose starts give fewer than P placements
# in either region is drawn again (on rpr3 a quarter to a third of the box is zone).
_CANDIDATES = 400
# Motions drawn before giving up, per motion asked for.
_MOTION_TRIES = 50
# Gauss–Legendre nodes of the straight-segment means: exact for the polynomial part, and the
# elements are trigonometric polynomials in the angles, whose error at 32 nodes is below 1e-15
# for displacements up to 2π.
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(32)
# The columns of placements.csv, in order (docs/study.md, "Matched placements").
COLUMNS = ("motion", "placement", "region", "start", "goal", "duration_s", "energy_J", "zone_share", "zone_score",
           "line_zone_score", "inertia_predictor", "potential_rise_J", "energy_above_gravity_J", "solver_status",
           "iterations", "failed_stage", "error")


@dataclass(frozen=True)
class Placement:
    """One placement of a motion: ``start`` and ``goal`` = start + Δq, (n,) each, rad or m, both
    in ``region``; ``index`` counts from 1 within the motion and region."""

    motion: str
    region: Region
    index: int
    start: np.ndarray
    goal: np.ndarray


@dataclass(frozen=True)
class MatchedMotion:
    """A motion ``delta`` (n,), rad or m, and its placements, the zone's first."""

    name: str
    delta: np.ndarray
    placements: list[Placement]


def motion_names(count: int) -> list[str]:
    """m01, m02, … (zero-padded to sort in order; at least two digits)."""
    width = max(2, len(str(count)))
    return [f"m{k:0{width}d}" for k in range(1, count + 1)]


def draw_motions(robot: Robot, zone: Zone, count: int, seed: int, *, per_region: int = DEFAULT_PER_REGION,
                 min_distance: float = MIN_PAIR_DISTANCE) -> list[MatchedMotion]:
    """``count`` motions from ``numpy.random.default_rng(seed)``, each placed ``per_region`` times
    in the zone and in its complement.

    A motion is Δq = b − a of two points drawn uniformly in the joint box, kept when at least
    ``min_distance`` long in range-normalized coordinates (the study's pairs' rule). Its starts
    are drawn uniformly in the box of the s for which s and s + Δq are both in the joint box;
    the first ``per_region`` with both endpoints in the zone, and those with both outside it,
    are its placements (goal = s + Δq in floating point, so goal − start is Δq to rounding).
    A motion without enough of either is drawn again. The first k motions of a larger count are
    the motions of count k.

    Raises:
        InputError: count or per_region < 1, or too few motions could be placed (a region too
            small for displacements this long).
    """
    count = checks.integer(count, "--placements", minimum=1)
    per_region = checks.integer(per_region, "per_region", minimum=1)
    rng = np.random.default_rng(checks.integer(seed, "seed", minimum=0))
    low, high = robot.bounds.T
    width = high - low
    motions: list[MatchedMotion] = []
    names = motion_names(count)
    for _ in range(_MOTION_TRIES * count):
        if len(motions) == count:
            break
        a, b = low + rng.random((2, robot.n)) * width
        delta = b - a
        if np.linalg.norm(delta / width) < min_distance:
            continue
        s_low, s_high = low - np.minimum(delta, 0), high - np.maximum(delta, 0)
        starts = s_low + rng.random((_CANDIDATES * per_region, robot.n)) * (s_high - s_low)
        goals = starts + delta
        in_box = np.all((goals >= low) & (goals <= high), axis=1)  # rounding may step past a bound
        start_in, goal_in = zone.contains(starts), zone.contains(goals)
        chosen = {"zone": np.flatnonzero(in_box & start_in & goal_in)[:per_region],
                  "complement": np.flatnonzero(in_box & ~start_in & ~goal_in)[:per_region]}
        if min(len(k) for k in chosen.values()) < per_region:
            continue
        name = names[len(motions)]
        placements = [Placement(name, region, i + 1, starts[k], goals[k])
                      for region in REGIONS for i, k in enumerate(chosen[region])]
        motions.append(MatchedMotion(name, delta, placements))
    if len(motions) < count:
        raise InputError(f"placed only {len(motions)} of {count} motions {per_region} times each in the zone and in "
                         f"its complement in {_MOTION_TRIES * count} draws: ask for fewer placements or raise alpha")
    return motions


def segment_mean(values: Callable[[np.ndarray], float | np.ndarray], start: np.ndarray, goal: np.ndarray) -> float:
    """The mean of ``values`` (q (N, n) → (N,)) along the straight segment start → goal ((n,)
    each), by 32-point Gauss–Legendre quadrature over s ∈ [0, 1]."""
    s = (_NODES + 1) / 2
    q = start + s[:, None] * (goal - start)
    return float(_WEIGHTS @ np.asarray(values(q), dtype=float) / 2)


def inertia_predictor(robot: Robot, start: np.ndarray, goal: np.ndarray) -> float:
    """The mean of ΔqᵀM(q)Δq along the straight segment start → goal ((n,) each, Δq = goal −
    start), kg·m² (rad²; J·s² for any mix of joints): twice the kinetic energy the segment would
    have at unit speed of its parameter — the simplest inertia measure of a motion."""
    delta = goal - start
    return segment_mean(lambda q: np.einsum("i,kij,j->k", delta, robot.dynamics.M(q), delta), start, goal)


def potential_rise_J(robot: Robot, start: np.ndarray, goal: np.ndarray) -> float:
    """V(goal) − V(start), J: the rise of the potential energy (gravity and joint springs), as the
    line integral of the conservative generalized force G(q) + Kₛ(q − q_s) along the straight
    segment (exact for any path: it is a gradient).

    :func:`gravity_bound_J` turns it into a lower bound of any rest-to-rest motion's energy.
    """
    dynamics, delta = robot.dynamics, goal - start

    def force(q: np.ndarray) -> np.ndarray:
        rest = np.zeros_like(q)
        return (dynamics.G(q) + dynamics.passive(q, rest, rest)) @ delta  # passive at rest: the springs alone

    return segment_mean(force, start, goal)


def gravity_bound_J(robot: Robot, rise_J: float) -> float:
    """The least ∫Σ|τᵢq̇ᵢ|dt, J, of any rest-to-rest motion whose potential rises by ``rise_J``
    (:func:`potential_rise_J`), whatever its path: its kinetic energy is 0 at both ends, so
    ∫Στᵢq̇ᵢdt = rise + the damping and friction losses (≥ 0), and ∫Σ|τᵢq̇ᵢ|dt ≥ |∫Στᵢq̇ᵢdt|. That
    is |rise| for an arm without damping and friction loss (descending costs the braking), and
    max(0, rise) with them (the losses may take up a descent)."""
    dynamics = robot.dynamics
    lossless = not (dynamics.damping.any() or dynamics.frictionloss.any())
    return abs(rise_J) if lossless else max(0.0, rise_J)


@dataclass
class PlacementResult:
    """One placement's plan at its motion's common ``duration_s`` (NaN when none was found), or
    the failure that stopped it."""

    placement: Placement
    duration_s: float
    plan: Plan | None = None
    failure: Failure | None = None


def _cells(q: np.ndarray) -> str:
    return ",".join(map(repr, q.tolist()))


def placement_row(robot: Robot, zone: Zone, result: PlacementResult) -> dict[str, Any]:
    """The row of placements.csv (:data:`COLUMNS`) of one result: the plan's energy (∫Σ|τᵢq̇ᵢ|dt
    on its dense samples, J), its share of dense samples in the zone and mean zone score along
    its path, and the straight segment's mean zone score, inertia predictor and potential rise.
    None where a number is missing."""
    p, plan, failure = result.placement, result.plan, result.failure
    rise = potential_rise_J(robot, p.start, p.goal)
    return {
        "motion": p.motion, "placement": p.index, "region": p.region, "start": _cells(p.start),
        "goal": _cells(p.goal), "duration_s": None if np.isnan(result.duration_s) else result.duration_s,
        "energy_J": None if plan is None else plan.energy_J,
        "zone_share": None if plan is None else plan.zone_time_fraction,
        "zone_score": None if plan is None else float(np.mean(zone.score(plan.path))),
        "line_zone_score": segment_mean(zone.score, p.start, p.goal),
        "inertia_predictor": inertia_predictor(robot, p.start, p.goal), "potential_rise_J": rise,
        "energy_above_gravity_J": None if plan is None else plan.energy_J - gravity_bound_J(robot, rise),
        "solver_status": failure.code if failure else (None if plan is None else plan.solver_status),
        "iterations": None if plan is None else plan.iterations,
        "failed_stage": None if failure is None else failure.stage,
        "error": None if failure is None else failure.message,
    }


@dataclass
class PlacementStudy:
    """The motions, one :class:`PlacementResult` per placement in the motions' order, and the
    settings they were planned with (their limits given)."""

    robot: Robot
    zone: Zone
    motions: list[MatchedMotion]
    results: list[PlacementResult]
    options: StudyOptions
    seed: int

    def rows(self) -> list[dict[str, Any]]:
        """The rows of placements.csv, placement by placement."""
        return [placement_row(self.robot, self.zone, result) for result in self.results]

    @property
    def failures(self) -> list[PlacementResult]:
        return [r for r in self.results if r.failure is not None]


def run_placements(robot: Robot, zone: Zone, motions: list[MatchedMotion], *, seed: int,
                   options: StudyOptions = StudyOptions(),
                   progress: Callable[[str], None] | None = None) -> PlacementStudy:
    """Plan every placement of every motion ``free`` for minimum energy at its motion's common T
    (s): ``options.duration_s``, else the largest of its placements' own :func:`pair_duration`
    at ``options.duration_factor`` (a placement whose own T cannot be found fails, and the
    others keep the T of the rest). ``options``' limits, transcription and solver for every
    solve; its timings and replay are not used (plans only). A failure is the result's, never
    raised. ``progress`` is told each plan before it starts ("m03 zone 2")."""
    limits = options.limits_of(robot)
    options = dataclasses.replace(options, limits=limits)
    say = progress or (lambda label: None)
    results: list[PlacementResult] = []
    for motion in motions:
        own = [PlacementResult(p, float("nan")) for p in motion.placements]
        durations = []
        for result in own if options.duration_s is None else ():
            try:
                durations.append(pair_duration(robot, result.placement.start, result.placement.goal,
                                               limits, options.duration_factor))
            except ZonetrajError as exc:
                result.failure = Failure.of(exc, "duration")
        common = options.duration_s if options.duration_s is not None else max(durations, default=float("nan"))
        at = dataclasses.replace(options, duration_s=None if np.isnan(common) else common)
        for result in own:
            result.duration_s = common
            if result.failure is not None or at.duration_s is None:
                continue
            p = result.placement
            say(f"{p.motion} {p.region} {p.index}")
            try:
                result.plan = free_plan(robot, zone, p.start, p.goal, inside=None, options=at)
            except ZonetrajError as exc:
                result.failure = Failure.of(exc, "planning")
        results += own
    return PlacementStudy(robot=robot, zone=zone, motions=motions, results=results, options=options, seed=seed)
