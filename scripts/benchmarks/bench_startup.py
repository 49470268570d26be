"""Benchmark of the command line's start-up: how long `zonetraj --help` and a refused argument
take, against importing MuJoCo and CasADi in the same run.

    python scripts/benchmarks/bench_startup.py [--repeats N]

Each command runs in a fresh process, as a user types it, N times (default 7); the median wall
time is printed with its ratio to the baseline, a fresh `python -c "import mujoco, casadi"`
(every command that reads an arm needs both). Target (issue 13): about the baseline, counted
as met up to 1.5× it (the arm's file is read and checked on top).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_RATIO = 1.5  # "about the time of importing mujoco and casadi"


def median_wall_s(command: list[str], repeats: int) -> float:
    """The median wall time of ``command`` in a fresh process, s."""
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        subprocess.run(command, capture_output=True)
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    zonetraj = [sys.executable, "-m", "zonetraj.cli"]
    with tempfile.TemporaryDirectory() as scratch:
        out = str(Path(scratch) / "out")
        commands = {
            "zonetraj --help": [*zonetraj, "--help"],
            "info with an unknown model": [*zonetraj, "info", "no-such-arm"],
            "plan with a start outside the joint box": [*zonetraj, "plan", "rpr3", "--start", "100,0,0", "--goal",
                                                        "0,0,0", "--duration", "2", "--out", out],
            "run with a start outside the joint box": [*zonetraj, "run", "--start", "100,0,0", "--goal", "0,0,0",
                                                       "--out", out],
            "check of a missing law file": [*zonetraj, "check", "rpr3", str(Path(scratch) / "missing.csv")],
            "replay of a missing law file": [*zonetraj, "replay", "rpr3", str(Path(scratch) / "missing.csv")],
        }
        baseline = median_wall_s([sys.executable, "-c", "import mujoco, casadi"], args.repeats)
        print(f"baseline: import mujoco, casadi in a fresh process, median of {args.repeats}: {baseline:.3f} s")
        print(f"| command | median s | × baseline | target ≤ {TARGET_RATIO:g}× |")
        print("|---|---|---|---|")
        for label, command in commands.items():
            seconds = median_wall_s(command, args.repeats)
            ratio = seconds / baseline
            print(f"| {label} | {seconds:.3f} | {ratio:.2f} | {'met' if ratio <= TARGET_RATIO else 'NOT met'} |")


if __name__ == "__main__":
    main()
