"""Benchmark of the default study: the wall time of `zonetraj run` by stage.

    python scripts/benchmarks/bench_study.py [--pairs N] [--out DIR] [--cold]

Runs `zonetraj run rpr3` (the default pairs unless --pairs; --cold with an empty compile cache)
in a fresh process, as a user would, and prints its wall time by stage from DIR/timings.json:
analysis (zone analysis, its files and figures, drawing the pairs), planning (the straight
line's shortest duration and every plan), timing (every motion law), replay (MuJoCo's inverse
and track replays), report (every file, the figures and the report). Against the baselines of
the same run: each stage's share of the total, the time per pair and per law, and the total
against the budget the default pair count is chosen for (BUDGET_S).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from zonetraj.planning import MODES
from zonetraj.study import DEFAULT_PAIRS

# The default pair count in the zone and its two default controls (1170 stages): 275 s of stages on
# the idle 2-core machine of README's record; the budget leaves room for a slower machine.
BUDGET_S = 360.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=DEFAULT_PAIRS)
    parser.add_argument("--out", type=Path, help="the study's folder (default: a temporary one)")
    parser.add_argument("--cold", action="store_true", help="an empty compile cache (ZONETRAJ_CACHE_DIR)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        out = args.out or Path(scratch) / "study"
        env = {**os.environ, **({"ZONETRAJ_CACHE_DIR": str(Path(scratch) / "cache")} if args.cold else {})}
        command = [sys.executable, "-m", "zonetraj.cli", "run", "--out", str(out)]
        if args.pairs != DEFAULT_PAIRS:
            command += ["--pairs", str(args.pairs)]
        started = time.perf_counter()
        done = subprocess.run(command, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - started
        if done.returncode not in (0, 1):  # 1: a step failed, which the report lists
            sys.exit(f"zonetraj run failed ({done.returncode}):\n{done.stderr[-2000:]}")
        timings = json.loads((out / "timings.json").read_text())
    stages, total = timings["stages_s"], timings["total_s"]
    laws = args.pairs * len(MODES) * 2
    print(f"zonetraj run rpr3, {args.pairs} pairs × {len(MODES)} modes × 2 timings ({laws} laws), "
          f"{'cold' if args.cold else 'warm'} compile cache")
    print(f"{'stage':<10}{'s':>8}{'share':>8}{'per pair s':>12}")
    for name, seconds in stages.items():
        print(f"{name:<10}{seconds:>8.1f}{seconds / total:>8.1%}{seconds / args.pairs:>12.2f}")
    print(f"{'total':<10}{total:>8.1f}{1:>8.0%}{total / args.pairs:>12.2f}   (process wall time {wall:.1f} s, "
          f"startup and imports {wall - total:.1f} s)")
    print(f"against the {BUDGET_S:g} s budget: {wall / BUDGET_S:.2f}×; per law: planning + timing + replay "
          f"{(stages.get('planning', 0) + stages.get('timing', 0) + stages.get('replay', 0)) / laws * 1000:.0f} ms")


if __name__ == "__main__":
    main()
