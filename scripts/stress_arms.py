"""Energy plans on a real arm: iterations, CPU time, energy and outcome of every case.

    python scripts/stress_arms.py --arm ur5 [--pairs 3] [--seed 0] [--modes inside,free,outside,line]
        [--factor 2] [--intervals K] [--starts direct,coarse] [--ipopt KEY=VALUE …] [--scaling PARTS]
        [--from-free] [--workers W]

The pairs are the study's (``zonetraj.study.draw_pairs`` inside the arm's default zone,
``zonetraj.analyze``, as ``zonetraj run`` draws them) and each is planned for energy in each
mode at the study's T (``zonetraj.study.pair_duration``: ``--factor`` × the straight line's
shortest T within the limits) from the direct start (``SolverOptions(starts=("direct",))``;
``--starts`` chooses others; ``--scaling`` the parts of the NLP scaled by the limits,
``SolverOptions.scaling``, comma-separated, ``none`` for none).
``--from-free`` starts inside and outside from the pair's free plan (``plan(..., guess=free)``;
free then runs first); their iterations and CPU time are their own solve's, without the free
plan's. Printed per case: arm, pair, mode, status, IPOPT iterations (all solves of the plan),
CPU s (``time.process_time`` of the ``plan`` call: the solves, the checks and any compile),
the plan's energy (J, its dense samples); then per mode and overall the failures and the median
and worst iterations. The first plan of an arm and mode may compile its NLP for minutes (then
cached in ZONETRAJ_CACHE_DIR): ``--warm-up`` plans the first pair once first, unmeasured.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import cast

import numpy as np

import zonetraj
from zonetraj.errors import SolverError
from zonetraj.model import Limits, Robot
from zonetraj.planning import MODES, SCALING_PARTS, Mode, Plan, SolverOptions, TranscriptionOptions
from zonetraj.study import Pair, draw_pairs, pair_duration
from zonetraj.zones import Zone

DEFAULT_MODES: tuple[Mode, ...] = ("inside", "free", "outside", "line")
GUIDED_MODES = ("inside", "outside")  # what --from-free starts from the free plan


@dataclass(frozen=True)
class Case:
    """One plan of the run: the outcome, IPOPT's iterations, the CPU time (s) and the energy (J;
    NaN on failure)."""

    arm: str
    pair: str
    mode: str
    status: str
    iterations: int
    cpu_s: float
    energy_J: float

    @property
    def failed(self) -> bool:
        return not np.isfinite(self.energy_J)

    def line(self) -> str:
        return (f"{self.arm:7s} {self.pair:4s} {self.mode:8s} {self.status:32s} {self.iterations:6d} "
                f"{self.cpu_s:8.1f} {self.energy_J:12.6g}")


@dataclass(frozen=True)
class Settings:
    """What every plan of the run shares."""

    factor: float
    transcription: TranscriptionOptions
    solver: SolverOptions
    from_free: bool


def plan_case(robot: Robot, zone: Zone, limits: Limits, pair: Pair, mode: Mode, settings: Settings,
              guess: Plan | None = None) -> tuple[Case, Plan | None]:
    """Plan ``pair`` for energy in ``mode`` (from ``guess`` if given): its Case and the plan."""
    duration = pair_duration(robot, pair.start, pair.goal, limits, settings.factor)
    started = time.process_time()
    try:
        options = zonetraj.PlanOptions(limits=limits, guess=guess, transcription=settings.transcription,
                                       solver=settings.solver)
        result = zonetraj.plan(robot, pair.start, pair.goal, zone=zone, mode=mode, objective="energy",
                               duration_s=duration, options=options)
    except SolverError as exc:
        cpu = time.process_time() - started
        return Case(robot.name, pair.name, mode, exc.status or exc.violated or "SolverError",
                    exc.iterations or 0, cpu, float("nan")), None
    cpu = time.process_time() - started
    return Case(robot.name, pair.name, mode, result.solver_status, result.iterations, cpu, result.energy_J), result


def pair_cases(robot: Robot, zone: Zone, limits: Limits, pair: Pair, modes: tuple[Mode, ...],
               settings: Settings) -> list[Case]:
    """Every mode of ``pair``, in ``modes``' order (free first with ``from_free``)."""
    free_first: tuple[Mode, ...] = ("free", *(m for m in modes if m != "free"))
    order = free_first if settings.from_free else modes
    free: Plan | None = None
    cases: dict[str, Case] = {}
    for mode in order:
        guess = free if settings.from_free and mode in GUIDED_MODES else None
        cases[mode], result = plan_case(robot, zone, limits, pair, mode, settings, guess)
        if mode == "free":
            free = result
    return [cases[mode] for mode in modes]


def summary(cases: list[Case]) -> str:
    """Failures and the median and worst iterations of ``cases``, and their total CPU time."""
    its = [c.iterations for c in cases]
    return (f"{len(cases)} cases, {sum(c.failed for c in cases)} failed; iterations median "
            f"{np.median(its):.0f}, worst {max(its)}; CPU {sum(c.cpu_s for c in cases):.0f} s")


def _scaling_name(scaling: tuple[str, ...] | None) -> str:
    return "the planner's rule" if scaling is None else ",".join(scaling) or "none"


def _ipopt_value(text: str) -> int | float | str:
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--arm", default="ur5", help="named arm, MJCF/URDF file or built-in (default ur5)")
    parser.add_argument("--pairs", type=int, default=3, help="how many drawn pairs (default 3)")
    parser.add_argument("--seed", type=int, default=0, help="the seed of the pairs (default 0)")
    parser.add_argument("--modes", default=",".join(DEFAULT_MODES),
                        help=f"comma-separated modes (default {','.join(DEFAULT_MODES)})")
    parser.add_argument("--factor", type=float, default=2.0,
                        help="T over the straight line's shortest T (default 2, the study's)")
    parser.add_argument("--intervals", type=int, help="the B-spline's knot spans (default: the planner's)")
    parser.add_argument("--ipopt", action="append", default=[], metavar="KEY=VALUE",
                        help="an IPOPT option over the planner's (repeatable)")
    parser.add_argument("--starts", default="direct",
                        help="the B-spline's starts from the straight line, comma-separated (default direct)")
    parser.add_argument("--scaling", help="the NLP's parts scaled by the limits, comma-separated "
                        f"({', '.join(SCALING_PARTS)}) or none (default: the planner's)")
    parser.add_argument("--from-free", action="store_true", help="start inside and outside from the free plan")
    parser.add_argument("--warm-up", action="store_true", help="plan the first pair once first, unmeasured")
    parser.add_argument("--workers", type=int, default=1, help="pairs planned in parallel processes (default 1)")
    args = parser.parse_args()
    modes = tuple(cast(Mode, m) for m in args.modes.split(",") if m)
    if args.pairs < 1 or args.workers < 1:
        parser.error("--pairs and --workers must be at least 1")
    if not modes or not set(modes) <= set(MODES) - {"naive"}:
        parser.error(f"--modes {args.modes}: give modes of {', '.join(DEFAULT_MODES)}")
    if any("=" not in option for option in args.ipopt):
        parser.error("--ipopt takes KEY=VALUE")
    ipopt = {key: _ipopt_value(value) for key, value in (option.split("=", 1) for option in args.ipopt)}
    scaling = {} if args.scaling is None else {"scaling": tuple(p for p in args.scaling.split(",") if p != "none")}
    if not set(scaling.get("scaling", ())) <= set(SCALING_PARTS):
        parser.error(f"--scaling {args.scaling}: give parts of {', '.join(SCALING_PARTS)}, or none")
    settings = Settings(args.factor, TranscriptionOptions(intervals=args.intervals),
                        SolverOptions(ipopt=ipopt, starts=tuple(args.starts.split(",")), **scaling), args.from_free)

    robot = zonetraj.load_robot(args.arm)
    zone = zonetraj.analyze(robot).zone
    limits = Limits.for_robot(robot)
    pairs = draw_pairs(robot, zone, args.pairs, seed=args.seed)
    print(f"{robot.name}: {len(pairs)} pairs (seed {args.seed}) × {', '.join(modes)}, energy at T = "
          f"{args.factor:g}× the shortest; zone fraction {zone.fraction:.3f}; intervals "
          f"{args.intervals or 'default'}; starts {args.starts}; ipopt {ipopt or 'default'}; "
          f"scaling {_scaling_name(settings.solver.scaling)}; "
          f"from free: {args.from_free}", flush=True)
    if args.warm_up:
        pair_cases(robot, zone, limits, pairs[0], modes, settings)
    print(f"{'arm':7s} {'pair':4s} {'mode':8s} {'status':32s} {'its':>6s} {'CPU s':>8s} {'energy J':>12s}", flush=True)
    cases: list[Case] = []
    try:
        if args.workers == 1:
            for pair in pairs:
                for case in pair_cases(robot, zone, limits, pair, modes, settings):
                    print(case.line(), flush=True)
                    cases.append(case)
        else:
            with ProcessPoolExecutor(args.workers) as pool:
                jobs = [pool.submit(pair_cases, robot, zone, limits, pair, modes, settings) for pair in pairs]
                for job in jobs:
                    for case in job.result():
                        print(case.line(), flush=True)
                        cases.append(case)
    except KeyboardInterrupt:
        print(f"interrupted after {len(cases)} cases", file=sys.stderr)
    for mode in modes:
        of_mode = [c for c in cases if c.mode == mode]
        if of_mode:
            print(f"{mode}: {summary(of_mode)}")
    if cases:
        print(f"all: {summary(cases)}")
    return 1 if any(c.failed for c in cases) else 0


if __name__ == "__main__":
    sys.exit(main())
