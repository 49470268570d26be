"""Stress test of the planner and its laws: many random start/goal pairs, every outcome accounted for.

    python scripts/stress_planning.py --pairs N --seed S [--model rpr3] [--range A:B] [--save FILE]
        [--workers K] [--intervals K] [--max-cpu-time SECONDS]
    python scripts/stress_planning.py --combine FILE [FILE …]

Pair i gets a mode (inside, free, outside) and an objective (energy at a fixed T, or time with a
free final time) in turn, so every combination is covered evenly; its endpoints are drawn from
the seed — for inside in one connected part of the zone (``zonetraj.zones.pairs_in_zone``, no
projection), otherwise uniformly in the joint box — and an energy plan's T is 1.2–3 times the
straight line's shortest feasible T. ``--model`` takes a built-in, a named arm (``ur5``: its
URDF from example-robot-data; its first plan per mode compiles for minutes) or a file. Every
successful plan is made into the laws the study makes (``zonetraj.study.options.DEFAULT_TIMINGS``:
the plan's own ``nlp`` law and ``toppra`` on its path, by ``zonetraj.plan_law`` with the
model's limits and the zone, as the study calls it). Each pair ends as exactly one of, the
first that applies:

- an unexpected exception: any class but the two below, from the plan or a law, printed with
  its traceback's last line;
- a false success: a plan or a law returned that fails this script's own dense check (below);
- a clean failure: ``SolverError`` or ``InputError`` from the planner or a law maker (a law that
  fails its own check), counted by status (the stage, the class, IPOPT's or TOPPRA's status and
  the constraint group);
- a success: the plan and all its laws pass the dense check.

The dense checks are written apart from the planner's and the laws' own, against the limits of
the model (``Limits.for_robot``) and the zone, never those a plan or law records. A plan: its
motion sampled at 10× the density of the planner's dense check (100 samples per interval), τ
recomputed with ``robot.dynamics.inverse``, and the endpoints, rest at both ends, the joint box,
the velocity, acceleration and effort limits (within 2 %), a fixed T, and for inside g(q) ≤ 1e-6
(the planner's zone tolerance) at every sample. A law, at every one of its samples (the 1 kHz a
controller is given): the endpoints, rest, the joint box, the 1 ms period, the velocity,
acceleration and effort limits to 1e-6 (``zonetraj.laws.checks.LIMIT_RTOL``) with τ recomputed
and the law's τ equal to it, q̇ the derivative of q (each step's Δq within h²·a/2 of the
trapezoid of q̇, twice the bound for |q̈| ≤ a), the nlp law's duration (the plan's, rounded up to
whole periods), and for inside every sample in the zone (exact membership, ``zone.contains``),
the nlp law's also g ≤ 1e-6 (it samples the plan's own motion). Then the CPU-time percentiles
of the plan calls and of the laws (``time.process_time``, this process only). Ctrl-C stops the
run and prints what ran so far.

``--workers K`` plans K pairs at once in spawned processes (the outcomes, in the pairs' order, are
the same for any K; the CPU times are each worker's). ``--range A:B`` runs pairs A … B−1 of the N
drawn (the corpus is the same for any range), and ``--save FILE`` writes the outcomes as JSON;
``--combine`` prints the summary of saved ranges of one corpus. Exit status 1 on an unexpected
exception, a false success or an interrupt.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import json
import multiprocessing
import signal
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from zonetraj._core.files import write_atomically
from zonetraj.errors import InputError, SolverError
from zonetraj.laws import MotionLaw, plan_law
from zonetraj.laws.checks import LIMIT_RTOL, RANGE_ATOL
from zonetraj.model import Limits, Robot, load_robot
from zonetraj.planning import Plan, PlanOptions, SolverOptions, TranscriptionOptions, plan, shortest_naive_duration
from zonetraj.planning.planner import LAW_PERIOD_S
from zonetraj.study.options import DEFAULT_TIMINGS
from zonetraj.zones import Zone, analyze, pairs_in_zone

MODES = ("inside", "free", "outside")
OBJECTIVES = ("energy", "time")
DURATION_FACTORS = (1.2, 3.0)  # an energy plan's T over the straight line's shortest feasible T
DENSER = 10  # samples per interval over the planner's dense check
ENDPOINT_TOLERANCE = 1e-6  # rad or m
REST_TOLERANCE = 1e-6  # rad/s or m/s
LIMIT_TOLERANCE = 0.02  # a fraction of each limit, for plans; laws are checked to LIMIT_RTOL
ZONE_TOLERANCE = 1e-6  # the planner's POINT_TOLERANCE for the zone, units of g
TAU_TOLERANCE = 1e-6  # a law's τ against the inverse dynamics, a fraction of 1 + max|τ| per joint
# The outcomes of a pair, the first that applies first (module docstring).
KINDS = ("unexpected", "false", "clean", "success")


@dataclass(frozen=True)
class Case:
    """One planning problem of the run."""

    index: int
    mode: str
    objective: str
    start: np.ndarray
    goal: np.ndarray
    duration_factor: float | None  # T over the straight line's shortest feasible T; None: free T


@dataclass(frozen=True)
class Outcome:
    """How one case ended: ``kind`` of KINDS, ``status`` (the stage and why, for clean failures),
    ``details`` (what broke, for unexpected exceptions and false successes), each stage's result
    (stage → "ok", "clean", "false" or "unexpected"), and the CPU time (s) of the plan call and
    of its laws."""

    index: int
    case: str
    kind: str
    status: str
    details: tuple[str, ...]
    stages: dict[str, str]
    plan_cpu_s: float
    laws_cpu_s: float


def cases(robot: Robot, zone: Zone, count: int, seed: int) -> list[Case]:
    """``count`` cases, modes and objectives in turn, endpoints and duration factors from ``seed``."""
    rng = np.random.default_rng(seed)
    combinations = [(mode, objective) for mode in MODES for objective in OBJECTIVES]
    chosen = [combinations[i % len(combinations)] for i in range(count)]
    inside = iter(pairs_in_zone(robot, zone, sum(mode == "inside" for mode, _ in chosen), seed, project=False)
                  if any(mode == "inside" for mode, _ in chosen) else [])
    low, high = robot.bounds.T
    drawn = []
    for index, (mode, objective) in enumerate(chosen):
        start, goal = next(inside) if mode == "inside" else (rng.uniform(low, high), rng.uniform(low, high))
        factor = rng.uniform(*DURATION_FACTORS) if objective == "energy" else None
        drawn.append(Case(index, mode, objective, start, goal, factor))
    return drawn


def _endpoint_problems(q: np.ndarray, qd: np.ndarray, case: Case) -> list[str]:
    """The endpoints and rest of samples q, q̇ (N, n) against ``case``."""
    problems = []
    for name, value, target in (("start", q[0], case.start), ("goal", q[-1], case.goal)):
        if np.abs(value - target).max() > ENDPOINT_TOLERANCE:
            problems.append(f"{name} off by {np.abs(value - target).max():.3g}")
    if np.abs(qd[[0, -1]]).max() > REST_TOLERANCE:
        problems.append(f"not at rest at the ends: |q̇| {np.abs(qd[[0, -1]]).max():.3g}")
    return problems


def _limit_problems(robot: Robot, limits: Limits, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, tau: np.ndarray,
                    box_tolerance: float, limit_tolerance: float) -> list[str]:
    """The joint box and the velocity, acceleration and effort limits of samples (N, n)."""
    problems = []
    low, high = robot.bounds.T
    box = np.maximum(low - q, q - high).max()
    if box > box_tolerance:
        problems.append(f"outside the joint box by {box:.3g}")
    for name, values, limit in (("velocity", qd, limits.velocity), ("acceleration", qdd, limits.acceleration),
                                ("effort", tau, limits.effort)):
        excess = (np.abs(values) / limit - 1).max()
        if excess > limit_tolerance:
            problems.append(f"{name} beyond its limit by {excess:.3g} of it")
    return problems


def dense_problems(robot: Robot, zone: Zone, limits: Limits, case: Case, duration_s: float | None,
                   result: Plan) -> list[str]:
    """What ``result`` of ``case`` at T = ``duration_s`` (None: free) breaks on samples 10× denser
    than the planner's dense check (empty: nothing)."""
    per_interval = DENSER * result.dense_per_interval
    _, q, qd, qdd = result.motion.sample(per_interval)
    tau = robot.dynamics.inverse(q, qd, qdd)
    problems = []
    if duration_s is not None and abs(result.duration_s - duration_s) > 1e-9 * duration_s:
        problems.append(f"duration {result.duration_s:.9g} s, asked {duration_s:.9g} s")
    problems += _endpoint_problems(q, qd, case)
    problems += _limit_problems(robot, limits, q, qd, qdd, tau, ENDPOINT_TOLERANCE, LIMIT_TOLERANCE)
    if case.mode == "inside":
        g = float(zone.g(q).max())
        if g > ZONE_TOLERANCE:
            problems.append(f"leaves the zone: g = {g:.3g}")
    return problems


def law_problems(robot: Robot, zone: Zone, limits: Limits, case: Case, result: Plan, law: MotionLaw) -> list[str]:
    """What the law ``law`` of ``result`` (a plan of ``case``) breaks at its samples (empty:
    nothing), against the model's ``limits`` and ``zone``, not the law's own records."""
    tau = robot.dynamics.inverse(law.q, law.qd, law.qdd)
    h = np.diff(law.t)
    problems = []
    if np.abs(h - LAW_PERIOD_S).max() > 1e-9 * LAW_PERIOD_S:
        problems.append(f"samples {h.min():.9g}–{h.max():.9g} s apart, not every {LAW_PERIOD_S:g} s")
    problems += _endpoint_problems(law.q, law.qd, case)
    problems += _limit_problems(robot, limits, law.q, law.qd, law.qdd, tau, RANGE_ATOL, LIMIT_RTOL)
    tau_error = (np.abs(law.tau - tau) / (1 + np.abs(tau).max(axis=0))).max()
    if tau_error > TAU_TOLERANCE:
        problems.append(f"τ differs from the inverse dynamics by {tau_error:.3g} of 1 + max|τ|")
    # |q̈| ≤ a makes q̇ Lipschitz: a step's Δq is within h²·a/4 of the trapezoid of q̇; twice that.
    bound = np.where(np.isfinite(limits.acceleration), limits.acceleration, np.abs(law.qdd).max(axis=0))
    residual = np.abs(np.diff(law.q, axis=0) - h[:, None] * (law.qd[1:] + law.qd[:-1]) / 2)
    drift = (residual / (h[:, None] ** 2 * bound / 2 + 1e-12)).max()
    if drift > 1:
        problems.append(f"q̇ is not the derivative of q: a step's Δq is {drift:.3g}× its bound off the trapezoid of q̇")
    if law.method == "nlp" and not result.duration_s <= law.duration_s < result.duration_s + LAW_PERIOD_S + 1e-9:
        problems.append(f"duration {law.duration_s:.9g} s for a plan of {result.duration_s:.9g} s")
    if case.mode == "inside":
        outside = ~np.asarray(zone.contains(law.q), dtype=bool)
        if outside.any():
            problems.append(f"{int(outside.sum())} samples outside the zone")
        g = float(zone.g(law.q).max())
        if law.method == "nlp" and g > ZONE_TOLERANCE:
            problems.append(f"leaves the zone: g = {g:.3g}")
    return problems


def describe(case: Case) -> str:
    T = "free T" if case.duration_factor is None else f"T = {case.duration_factor:.3g}× the shortest"
    return (f"#{case.index} {case.mode}/{case.objective} {np.round(case.start, 4).tolist()} -> "
            f"{np.round(case.goal, 4).tolist()}, {T}")


def _clean_status(exc: SolverError | InputError) -> str:
    """The class, the solver's status and the violated group of a clean failure; an
    InputError's message up to its first colon."""
    if isinstance(exc, InputError):
        return f"InputError {str(exc).split(':')[0]}"
    return " ".join(["SolverError", *([exc.status] if exc.status else []),
                     *([f"(violates {exc.violated})"] if exc.violated else [])])


def run_case(robot: Robot, zone: Zone, limits: Limits, case: Case, options: PlanOptions,
             make_law: Callable[..., MotionLaw] = plan_law) -> Outcome:
    """Plan ``case``, make the laws of a successful plan with ``make_law`` (``plan_law``'s
    signature), and check each; never raises but KeyboardInterrupt."""
    stages: dict[str, str] = {}
    found: dict[str, list[str]] = {kind: [] for kind in KINDS}

    def attempt(stage: str, action: Callable[..., object], *args, **kwargs) -> object | None:
        try:
            return action(*args, **kwargs)
        except (SolverError, InputError) as exc:
            stages[stage] = "clean"
            found["clean"].append(f"{stage}: {_clean_status(exc)}")
        except Exception as exc:  # exactly what this script is here to count
            stages[stage] = "unexpected"
            found["unexpected"].append(f"{stage}: {traceback.format_exception(exc)[-1].strip()}")
        return None

    def checked(stage: str, problems: list[str]) -> None:
        stages[stage] = "false" if problems else "ok"
        if problems:
            found["false"].append(f"{stage}: {'; '.join(problems)}")

    started = time.process_time()
    duration = (None if case.duration_factor is None
                else case.duration_factor * shortest_naive_duration(robot, case.start, case.goal, limits))
    result = attempt("plan", plan, robot, case.start, case.goal, zone=zone, mode=case.mode,
                     objective=case.objective, duration_s=duration, options=options)
    plan_cpu = time.process_time() - started
    if isinstance(result, Plan):
        checked("plan", dense_problems(robot, zone, limits, case, duration, result))
        for timing in DEFAULT_TIMINGS:
            stage = f"{timing} law"
            law = attempt(stage, make_law, robot, result, timing, limits=limits, zone=zone)
            if isinstance(law, MotionLaw):
                checked(stage, law_problems(robot, zone, limits, case, result, law))
    laws_cpu = time.process_time() - started - plan_cpu
    kind = next(kind for kind in KINDS if found[kind] or kind == "success")
    return Outcome(case.index, describe(case), kind, found["clean"][0] if kind == "clean" else "",
                   tuple(found[kind]) if kind in ("unexpected", "false") else (), stages, plan_cpu, laws_cpu)


# A worker's arm, zone, limits and plan options (_start_worker).
_WORKER: dict[str, object] = {}


def _start_worker(model: str, options: PlanOptions) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it ends the pool
    robot = load_robot(model)
    _WORKER.update(robot=robot, zone=analyze(robot).zone, limits=Limits.for_robot(robot), options=options)


def _run_in_worker(case: Case) -> Outcome:
    return run_case(_WORKER["robot"], _WORKER["zone"], _WORKER["limits"], case, _WORKER["options"])  # type: ignore[arg-type]


def summary(outcomes: list[Outcome]) -> list[str]:
    """The report's lines: counts by outcome, the clean failures by status, each unexpected
    exception and false success, the stages' results and the CPU-time percentiles."""
    by_kind = {kind: [o for o in outcomes if o.kind == kind] for kind in KINDS}
    lines = [f"successes (the plan and its {' and '.join(DEFAULT_TIMINGS)} laws pass the dense checks): "
             f"{len(by_kind['success'])}",
             f"clean failures: {len(by_kind['clean'])}"]
    lines += [f"  {count:5d}  {status}"
              for status, count in collections.Counter(o.status for o in by_kind["clean"]).most_common()]
    lines.append(f"unexpected exceptions: {len(by_kind['unexpected'])}")
    lines += [f"  {o.case}: {detail}" for o in by_kind["unexpected"] for detail in o.details]
    lines.append(f"false successes (fail the dense checks): {len(by_kind['false'])}")
    lines += [f"  {o.case}: {detail}" for o in by_kind["false"] for detail in o.details]
    for stage in ("plan", *(f"{timing} law" for timing in DEFAULT_TIMINGS)):
        results = collections.Counter(o.stages[stage] for o in outcomes if stage in o.stages)
        lines.append(f"{stage}s made: {sum(results.values())}, "
                     + ", ".join(f"{what} {results[what]}" for what in ("ok", "clean", "false", "unexpected")))
    for what, times in (("plan", [o.plan_cpu_s for o in outcomes]),
                        ("laws (per plan)", [o.laws_cpu_s for o in outcomes if o.stages.get("plan") == "ok"])):
        if times:
            p50, p90, p99 = np.percentile(times, [50, 90, 99])
            lines.append(f"{what} CPU time, s: p50 {p50:.2f}, p90 {p90:.2f}, p99 {p99:.2f}, max {max(times):.2f}, "
                         f"total {sum(times):.1f}")
    return lines


def _parse_range(text: str, count: int) -> range:
    try:
        first, stop = (int(part) for part in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--range {text!r} must be A:B, two whole numbers") from None
    if not 0 <= first < stop <= count:
        raise argparse.ArgumentTypeError(f"--range {text!r} must satisfy 0 ≤ A < B ≤ --pairs ({count})")
    return range(first, stop)


def combine(paths: list[str]) -> int:
    """Print the summary of the outcomes saved by ``--save`` in ``paths``: ranges of one corpus."""
    runs = [json.loads(Path(path).read_text()) for path in paths]
    corpus = {(run["model"], run["model_hash"], run["seed"], run["pairs"]) for run in runs}
    if len(corpus) != 1:
        print(f"error: the files hold different corpora (model, seed, pairs): {sorted(c[::2] for c in corpus)}",
              file=sys.stderr)
        return 2
    outcomes = [Outcome(**{**o, "details": tuple(o["details"])}) for run in runs for o in run["outcomes"]]
    indices = [o.index for o in outcomes]
    if len(set(indices)) != len(indices):
        print("error: the files share pairs: combine disjoint ranges", file=sys.stderr)
        return 2
    model, _, seed, pairs = corpus.pop()
    print(f"{model}: {len(outcomes)} of the {pairs} pairs from seed {seed} in {len(runs)} files"
          + (f" ({cut} interrupted)" if (cut := sum(run["interrupted"] for run in runs)) else ""))
    print("\n".join(summary(outcomes)))
    return 1 if any(o.kind in ("unexpected", "false") for o in outcomes) else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pairs", type=int, default=100, help="how many pairs (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="the seed of the pairs (default 0)")
    parser.add_argument("--model", default="rpr3", help="built-in or named arm, MJCF or URDF file (default rpr3)")
    parser.add_argument("--range", help="run only pairs A … B−1 of the --pairs drawn, as A:B (default all)")
    parser.add_argument("--save", help="write the outcomes to this JSON file (for --combine)")
    parser.add_argument("--combine", nargs="+", metavar="FILE", help="print the summary of --save files and stop")
    parser.add_argument("--workers", type=int, default=1,
                        help="processes planning pairs at once, each with its own arm and zone (default 1)")
    parser.add_argument("--intervals", type=int, help="the B-spline's knot spans (default: the planner's)")
    parser.add_argument("--max-cpu-time", type=float, default=SolverOptions.max_cpu_time_s,
                        help=f"CPU-time cap of one IPOPT solve, s (default {SolverOptions.max_cpu_time_s:g})")
    args = parser.parse_args()
    if args.combine:
        return combine(args.combine)
    if args.pairs < 1 or args.workers < 1:
        parser.error("--pairs and --workers must be at least 1")
    try:
        chosen = _parse_range(args.range, args.pairs) if args.range else range(args.pairs)
    except argparse.ArgumentTypeError as exc:
        parser.error(str(exc))

    robot = load_robot(args.model)
    zone = analyze(robot).zone
    limits = Limits.for_robot(robot)
    options = PlanOptions(limits=limits, transcription=TranscriptionOptions(intervals=args.intervals),
                          solver=SolverOptions(max_cpu_time_s=args.max_cpu_time))
    drawn = cases(robot, zone, args.pairs, args.seed)[chosen.start:chosen.stop]
    print(f"{robot.name}: pairs {chosen.start}–{chosen.stop - 1} of {args.pairs} from seed {args.seed}, modes "
          f"{', '.join(MODES)} × objectives {', '.join(OBJECTIVES)}, laws {', '.join(DEFAULT_TIMINGS)}; "
          f"zone fraction {zone.fraction:.3f}")

    outcomes: list[Outcome] = []
    interrupted = False
    # Spawned workers (not forked: the parent's BLAS and CasADi threads do not survive a fork);
    # imap keeps the cases' order, so the outcomes are the same for any number of workers.
    pool = (multiprocessing.get_context("spawn").Pool(args.workers, _start_worker, (args.model, options))
            if args.workers > 1 else None)
    try:
        ran = (pool.imap(_run_in_worker, drawn) if pool is not None
               else (run_case(robot, zone, limits, case, options) for case in drawn))
        for outcome in tqdm(ran, total=len(drawn), desc="stress", unit="pair", file=sys.stderr, dynamic_ncols=True):
            outcomes.append(outcome)
            if outcome.kind in ("unexpected", "false"):
                tqdm.write(f"{outcome.kind}: {outcome.case}: {'; '.join(outcome.details)}", file=sys.stderr)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if pool is not None:  # the workers' pairs in progress are dropped, not waited for
            pool.terminate()
            pool.join()

    print(f"\n{len(outcomes)} of {len(drawn)} pairs run{' (interrupted)' if interrupted else ''}")
    print("\n".join(summary(outcomes)))
    if args.save:
        write_atomically(args.save, json.dumps({
            "model": robot.name, "model_hash": robot.model_hash, "seed": args.seed, "pairs": args.pairs,
            "range": [chosen.start, chosen.stop], "interrupted": interrupted,
            "outcomes": [dataclasses.asdict(o) for o in outcomes]}, indent=1) + "\n")
    return 1 if interrupted or any(o.kind in ("unexpected", "false") for o in outcomes) else 0


if __name__ == "__main__":
    sys.exit(main())
