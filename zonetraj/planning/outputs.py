"""The planning stage's files: a plan's ``plan.json`` and ``path.csv`` (:meth:`Plan.write`), its
figure ``plan.png`` and the solve's ``timings.json``, each written atomically; what ``zonetraj
plan`` and the study write. Figures import matplotlib, only when drawn."""

from __future__ import annotations

import json
from pathlib import Path

from zonetraj._core.files import save_png, write_atomically
from zonetraj.model.robot import Robot
from zonetraj.planning.result import Plan
from zonetraj.zones.zone import Zone

PLAN_FILE = "plan.json"  # also what marks a folder as an earlier plan's output, which a plan may replace
FIGURE = "plan.png"
TIMINGS_FILE = "timings.json"


def write_plan(plan: Plan, robot: Robot, zone: Zone | None, out_dir: str | Path, figure: bool = True) -> list[Path]:
    """OUT/plan.json, OUT/path.csv and, with ``figure``, OUT/plan.png (the path over ``zone``, if
    given; :func:`zonetraj.planning.plots.plan_figure`); the paths written."""
    out = Path(out_dir)
    written = plan.write(out)
    if not figure:
        return written
    from zonetraj.planning.plots import plan_figure  # matplotlib only when drawing

    return [*written, save_png(plan_figure(plan, robot.bounds, zone), out / FIGURE)]


def write_timings(plan: Plan, out_dir: str | Path) -> Path:
    """OUT/timings.json: the plan's solve time (``{"solve_s": wall_time_s}``), apart from
    plan.json so that identical runs write identical plans."""
    return write_atomically(Path(out_dir) / TIMINGS_FILE, json.dumps({"solve_s": plan.wall_time_s}) + "\n")
