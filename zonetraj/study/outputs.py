"""Results written with their figures: a plan (``plan.json``, ``path.csv``, ``plan.png``), a
motion law (``law.csv``, ``law.json``, ``law.png``) and a comparison study (each mode's plan
and law in ``DIR/MODE/``, ``comparison.json``, ``comparison.png``). Every file is written
atomically. Imports matplotlib."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

from zonetraj._core.files import save_png, write_atomically
from zonetraj.laws.law import MotionLaw
from zonetraj.laws.plots import law_figure
from zonetraj.model.robot import Robot
from zonetraj.planning.plots import plan_figure
from zonetraj.planning.result import Plan
from zonetraj.study.comparison import Comparison
from zonetraj.study.plots import comparison_figure
from zonetraj.zones.zone import Zone


def write_plan(plan: Plan, robot: Robot, zone: Zone | None, out_dir: str | Path) -> list[Path]:
    """OUT/plan.json, OUT/path.csv and OUT/plan.png (the path over ``zone``, if given)."""
    out_dir = Path(out_dir)
    return [*plan.write(out_dir), save_png(plan_figure(plan, robot.bounds, zone), out_dir / "plan.png")]


def write_law(law: MotionLaw, robot: Robot, out_dir: str | Path) -> list[Path]:
    """OUT/law.csv, OUT/law.json and OUT/law.png."""
    out_dir = Path(out_dir)
    return [*law.to_csv(out_dir / "law.csv"), save_png(law_figure(law, robot), out_dir / "law.png")]


def write_comparison(comparison: Comparison, out_dir: str | Path,
                     progress: Callable[[str], None] | None = None) -> list[Path]:
    """Each mode's plan and law in OUT/MODE/ (what the mode produced before any failure), then
    OUT/comparison.json and OUT/comparison.png; returns every path written."""
    out_dir = Path(out_dir)
    say = progress or (lambda message: None)
    written: list[Path] = []
    for result in comparison.results:
        if result.plan is None:
            continue
        say(f"{result.mode}: writing {out_dir / result.mode}/")
        written += write_plan(result.plan, comparison.robot, comparison.zone, out_dir / result.mode)
        if result.law is not None:
            written += write_law(result.law, comparison.robot, out_dir / result.mode)
    written.append(write_atomically(out_dir / "comparison.json", json.dumps(comparison.to_dict(), indent=1) + "\n"))
    written.append(save_png(comparison_figure(comparison), out_dir / "comparison.png"))
    return written
