"""Benchmark of the planner: the B-spline motion against Hermite–Simpson collocation, in one run.

    python scripts/benchmarks/bench_planning.py [--repeats 3] [--zone7 DIR/zone.json] [--rpr3-only]
                                                [--target-only] [--chain7-only]

Every row is ``zonetraj.planning.plan`` on the benchmark pair at T = 2 s (the straight-line
start, the B-spline's smoothed first stage and any fallback included), repeated ``--repeats``
times: IPOPT's iterations, the median IPOPT wall time (``Plan.wall_time_s``: all solves of the
plan) and per iteration, the median wall time of the whole ``plan`` call (checks included), the
objective and the dense energy, and which representation produced the plan. Beside each
B-spline row its IPOPT time as a multiple of Hermite–Simpson's at N = 50 (the default before the
B-spline) and, for energy plans, N = 100 (the planner the issue measured against), solved in
the same run, and its change against N = 50: of the dense energy for energy plans, of the
objective for the others.

Tables:
1. rpr3, the modes inside, free, outside (and line, B-spline only) × the objectives energy,
   effort, time (free final time) and time_energy (free final time).
2. chain7 (7 joints) free and inside for energy on the study's first pair in its default zone
   (``zonetraj.study.draw_pairs``, seed 0) at the study's T (``pair_duration``: 2× the straight
   line's shortest); its zone from ``--zone7`` (``zonetraj analyze chain7``) or analyzed here
   (about a minute).
3. How the time grows with the joints n and the knot spans: rpr3, skew5 and chain7 free/energy
   at 40, 80 and 120 spans.
Then the targets: rpr3 inside/energy ≤ 0.2× Hermite–Simpson N = 100 and ≤ 0.5 s; chain7
inside/energy ≤ 1.5× free/energy's CPU time (``time.process_time`` of the ``plan`` call, the
"CPU s" column) in the same run. ``--target-only``: the rpr3 inside/energy row and its target
only; ``--chain7-only``: table 2's B-spline rows and its target only.
Times depend on the machine's load (printed); the ratios are of one run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from zonetraj.errors import ZonetrajError
from zonetraj.model import Limits, load_robot
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan
from zonetraj.study import draw_pairs, pair_duration
from zonetraj.zones import analyze, load_zone

RPR3_PAIR = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))
CHAIN7_PAIR = (np.array([0.0, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0]), np.array([1.5, -0.2, 0.5, -1.0, 0.5, 2.0, 0.5]))
SKEW5_PAIR = (np.array([0.3, -0.4, 0.0, -0.6, 0.2]), np.array([1.5, 0.5, 0.2, 0.6, 1.2]))
DURATION_S = 2.0
FREE_TIME = ("time", "time_energy")  # objectives solved with a free final time
BSPLINE = TranscriptionOptions()
HERMITE_SIMPSON = {N: TranscriptionOptions(representation="hermite_simpson", intervals=N) for N in (50, 100)}
RATIO_TARGET, TIME_TARGET_S, CHAIN7_TARGET = 0.2, 0.5, 1.5  # the last: inside's CPU time over free's

HEADER = (f"{'arm':<7}{'mode':<8}{'objective':<12}{'motion':<9}{'won':<5}{'iter':>6}{'IPOPT s':>9}{'ms/it':>7}"
          f"{'plan s':>8}{'CPU s':>8}{'objective':>11}{'energy J':>10}{'÷HS50':>7}{'÷HS100':>8}{'Δ HS50':>9}")


def measure(robot, zone, pair, mode: str, objective: str, transcription: TranscriptionOptions,
            repeats: int, duration_s: float = DURATION_S) -> dict | None:
    """The medians of ``repeats`` plans at ``duration_s`` (s; a free final time for FREE_TIME),
    None if the plan fails (the error is printed)."""
    duration_s = None if objective in FREE_TIME else duration_s
    ipopt, total, cpu, result = [], [], [], None
    for _ in range(repeats):
        started, started_cpu = time.perf_counter(), time.process_time()
        try:
            result = plan(robot, *pair, zone=zone, mode=mode, objective=objective, duration_s=duration_s,
                          options=PlanOptions(transcription=transcription))
        except ZonetrajError as error:  # a failed row is reported, and the benchmark goes on
            print(f"{robot.name} {mode} {objective} {label(transcription)}: {error}", file=sys.stderr)
            return None
        total.append(time.perf_counter() - started)
        cpu.append(time.process_time() - started_cpu)
        ipopt.append(result.wall_time_s)
    median = statistics.median(ipopt)
    return {"iterations": result.iterations, "ipopt_s": median, "ms_per_iteration": 1e3 * median / result.iterations,
            "plan_s": statistics.median(total), "cpu_s": statistics.median(cpu), "objective": result.objective_value,
            "energy": result.energy_J,
            "won": "BS" if result.representation == "bspline" else "HS"}


def label(transcription: TranscriptionOptions) -> str:
    name = "BS" if transcription.representation == "bspline" else "HS"
    return f"{name}{transcription.intervals or ''}"


def row_line(robot, mode: str, objective: str, transcription, row: dict, references: dict) -> str:
    def ratio(N: int) -> str:
        reference = references.get(N)
        return f"{row['ipopt_s'] / reference['ipopt_s']:.2f}" if reference and transcription is BSPLINE else "—"

    reference, key = references.get(50), "energy" if objective == "energy" else "objective"
    change = (f"{100 * (row[key] / reference[key] - 1):+.2f}%" if reference and transcription is BSPLINE else "—")
    return (f"{robot.name:<7}{mode:<8}{objective:<12}{label(transcription):<9}{row['won']:<5}{row['iterations']:>6}"
            f"{row['ipopt_s']:>9.3f}{row['ms_per_iteration']:>7.2f}{row['plan_s']:>8.3f}{row['cpu_s']:>8.3f}"
            f"{row['objective']:>11.4g}"
            f"{row['energy']:>10.4f}{ratio(50):>7}{ratio(100):>8}{change:>9}")


def compare(robot, zone, pair, mode: str, objective: str, repeats: int, with_hs100: bool,
            duration_s: float = DURATION_S, with_hs50: bool = True) -> dict:
    """Hermite–Simpson (N = 50 if asked, and 100 if asked) then the B-spline at ``duration_s``
    (s), printed; the rows by label."""
    print(f"bench: {robot.name} {mode} {objective}", file=sys.stderr, flush=True)
    rows, references = {}, {}
    schemes = [] if mode == "line" else [*([HERMITE_SIMPSON[50]] if with_hs50 else []),
                                         *([HERMITE_SIMPSON[100]] if with_hs100 else [])]
    for transcription in [*schemes, BSPLINE]:
        row = measure(robot, zone, pair, mode, objective, transcription, repeats, duration_s)
        if row is None:
            continue
        if transcription is not BSPLINE:
            references[transcription.intervals] = row
        rows[label(transcription)] = row
        print(row_line(robot, mode, objective, transcription, row, references), flush=True)
    return rows


def chain7_zone(path: Path | None):
    if path is not None:
        return load_zone(path)
    print("bench: analyzing chain7 (about a minute; pass --zone7 to reuse a zone)", file=sys.stderr, flush=True)
    return analyze(load_robot("chain7")).zone


def chain7_pair(robot, zone) -> tuple[tuple[np.ndarray, np.ndarray], float]:
    """The study's first pair of ``robot`` in ``zone`` (seed 0: both ends inside it) and its T, s
    (the study's, 2× the straight line's shortest within the robot's limits)."""
    pair = draw_pairs(robot, zone, 1, seed=0)[0]
    return (pair.start, pair.goal), pair_duration(robot, pair.start, pair.goal, Limits.for_robot(robot))


def scaling(repeats: int) -> None:
    """free/energy time against n (rpr3, skew5, chain7) and the knot spans."""
    print("\nfree/energy, B-spline: IPOPT s (iterations, ms/iteration) by knot spans")
    spans = (40, 80, 120)
    print(f"{'arm':<7}{'n':>3}" + "".join(f"{k:>24}" for k in spans))
    for name, pair in (("rpr3", RPR3_PAIR), ("skew5", SKEW5_PAIR), ("chain7", CHAIN7_PAIR)):
        robot = load_robot(name)
        cells = []
        for k in spans:
            print(f"bench: {name} free energy {k} spans", file=sys.stderr, flush=True)
            row = measure(robot, None, pair, "free", "energy", TranscriptionOptions(intervals=k), repeats)
            cells.append("failed" if row is None else
                         f"{row['ipopt_s']:.2f} ({row['iterations']}, {row['ms_per_iteration']:.1f})")
        print(f"{name:<7}{robot.n:>3}" + "".join(f"{c:>24}" for c in cells), flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="plans per row; the medians are shown (default 3)")
    parser.add_argument("--zone7", type=Path, help="zone.json of chain7 (else it is analyzed here)")
    parser.add_argument("--rpr3-only", action="store_true", help="only table 1")
    parser.add_argument("--target-only", action="store_true", help="only rpr3 inside/energy and its target")
    parser.add_argument("--chain7-only", action="store_true", help="only table 2 (chain7) and its target")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; pair A at T = {DURATION_S} s "
          "(free final time for time and time_energy)")
    target: dict = {}
    rows_of_table_1 = ([] if args.chain7_only else [("inside", "energy")] if args.target_only else
                       [(mode, objective) for mode in ("inside", "free", "outside", "line")
                        for objective in ("energy", "effort", "time", "time_energy")])
    if rows_of_table_1:
        rpr3 = load_robot("rpr3")
        rpr3_zone = analyze(rpr3).zone
        print(HEADER)
    for mode, objective in rows_of_table_1:
        rows = compare(rpr3, rpr3_zone, RPR3_PAIR, mode, objective, args.repeats, with_hs100=objective == "energy")
        if (mode, objective) == ("inside", "energy"):
            target = rows
    chain7_rows: dict[str, dict] = {}
    if not (args.rpr3_only or args.target_only):
        chain7, zone7 = load_robot("chain7"), chain7_zone(args.zone7)
        pair7, duration7 = chain7_pair(chain7, zone7)
        print(f"\nchain7: zone fraction {zone7.fraction:.3f}, {len(zone7.terms)} elements; the study's first pair "
              f"{np.round(pair7[0], 3).tolist()} → {np.round(pair7[1], 3).tolist()} at T = {duration7:.3f} s")
        print(HEADER)
        for mode in ("free", "inside"):
            rows = compare(chain7, zone7, pair7, mode, "energy", 1, with_hs100=False, duration_s=duration7,
                           with_hs50=not args.chain7_only)
            if "BS" in rows:
                chain7_rows[mode] = rows["BS"]
        if not args.chain7_only:
            scaling(1)
    print()
    bspline, reference = target.get("BS"), target.get("HS100")
    if bspline and reference:
        ratio = bspline["ipopt_s"] / reference["ipopt_s"]
        print(f"target rpr3 inside/energy ≤ {RATIO_TARGET}× Hermite–Simpson N = 100: "
              f"{'met' if ratio <= RATIO_TARGET else 'NOT met'} ({ratio:.2f}×); ≤ {TIME_TARGET_S} s: "
              f"{'met' if bspline['ipopt_s'] <= TIME_TARGET_S else 'NOT met'} ({bspline['ipopt_s']:.2f} s, "
              f"{bspline['iterations']} iterations)")
    if len(chain7_rows) == 2:
        inside, free = chain7_rows["inside"], chain7_rows["free"]
        ratio = inside["cpu_s"] / free["cpu_s"]
        print(f"target chain7 inside/energy ≤ {CHAIN7_TARGET}× free/energy's CPU time: "
              f"{'met' if ratio <= CHAIN7_TARGET else 'NOT met'} ({ratio:.2f}×: inside {inside['cpu_s']:.1f} s, "
              f"{inside['iterations']} iterations; free {free['cpu_s']:.1f} s, {free['iterations']} iterations)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
