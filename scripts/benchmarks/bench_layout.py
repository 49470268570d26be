"""The CPU time of one layout candidate: the previous ranking (the cell's run with 2 front points
and no re-check, what ``zonetraj layout`` planned per candidate before the ranking cycle) against
the ranking cycle (:func:`zonetraj.layout.candidates.evaluate_candidate`: reachability, the
predictors, one speed factor and one energy plan per move), on the same candidates in one process.

    PYTHONPATH=$PWD python scripts/benchmarks/bench_layout.py [CELL.toml] [--poses X,Y,YAW ...]

CPU time (``time.process_time``), not wall: the machine may be shared. The compiled functions are
loaded by a first, untimed candidate.
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np

from zonetraj.cells.run import run_cell
from zonetraj.errors import InputError, SolverError
from zonetraj.layout.candidates import LayoutContext, candidate_cell, evaluate_candidate, given_pose
from zonetraj.layout.spec import read_layout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cell", nargs="?", default="models/cells/rpr3_pick_place.toml")
    parser.add_argument("--poses", nargs="*", default=["0,0,0", "0.1,-0.1,20"], help="x m, y m, yaw deg")
    args = parser.parse_args()
    layout = read_layout(args.cell)
    poses = [np.concatenate([np.array(p.split(","), float), np.zeros(3)]) for p in args.poses]
    with tempfile.TemporaryDirectory() as folder:
        context = LayoutContext.build(layout, f"{folder}/model.xml")
        evaluate_candidate(context, given_pose(layout.cell))
        for pose in poses:
            started = time.process_time()
            try:
                with tempfile.TemporaryDirectory() as scratch:
                    run = run_cell(candidate_cell(layout, pose), scratch, front_points=2, recheck=0)
            except (InputError, SolverError) as exc:
                print(f"{pose[:3].tolist()}: the cell's run failed: {exc}")
                continue
            before = time.process_time() - started
            row = evaluate_candidate(context, pose)
            print(f"{pose[:3].tolist()}: before {before:.2f} s of CPU "
                  f"({run.strategies['energy_optimal'].cycle.energy_J:.4f} J), "
                  f"after {row['task_cpu_s']:.2f} s ({row['cycle_energy_J']:.4f} J)", flush=True)


if __name__ == "__main__":
    main()
