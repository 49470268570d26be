"""Run the documented runs, keep their outputs under docs/runs/, and rewrite the numbers the docs print from them.

    python scripts/record_runs.py              # run, record, rewrite (about 3 min on 2 cores)
    python scripts/record_runs.py --docs-only  # rewrite the docs from what docs/runs/ holds

The documented runs: the default `zonetraj run` (rpr3, every default) in a fresh process, kept as
docs/runs/default/ (metrics.csv, pairs.csv, study.json); the plans between rpr3's default
endpoints on smoothed and unsmoothed paths (docs/runs/laws/smoothed_paths.json, as
scripts/examples/smoothed_paths.py prints them); the two minimum-time plans and their laws of
scripts/examples/compare_timing.py (docs/runs/laws/timing.json). docs/runs/machine.json records
the CPU, OS, Python and package versions, docs/runs/constraints.txt the same versions for pip.

Rewritten from the records: the verdict bullets and per-mode table of README.md and
docs/study.md, the controls' sentences and table, docs/study.md's energy-model table (as
`zonetraj.study.verdicts` and the report print them), docs/laws.md's
smoothed-path and timing tables, and the "Recorded by" line above each, which names the date,
machine and versions. tests/study/test_documented.py checks that the docs are what this script
writes from docs/runs/ (quick) and that a fresh run agrees with the records within measured
tolerances (slow).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import textwrap
import tomllib
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj import Limits, PlanOptions, analyze, compare_modes, load_robot, plan, ruckig_law, toppra_law
from zonetraj._core.files import write_atomically
from zonetraj.laws import interpolate_path, toppra_timing
from zonetraj.study import (
    Bullets,
    StudyOptions,
    Table,
    control_verdicts,
    controls_blocks,
    default_endpoints,
    markdown,
    read_metrics,
    region_effects,
    report_blocks,
    summarize,
)

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "docs" / "runs"
DEFAULT_RUN = RUNS / "default"
SMOOTHED = RUNS / "laws" / "smoothed_paths.json"
TIMING = RUNS / "laws" / "timing.json"
MACHINE = RUNS / "machine.json"
CONSTRAINTS = RUNS / "constraints.txt"
KEPT_FILES = ("metrics.csv", "pairs.csv", "study.json")
# scripts/examples/compare_timing.py's minimum-time plans (tests/laws/test_from_plans.py's ENDPOINTS).
TIMING_PLANS = {"free": ([0.5, -0.3, -1.0], [2.5, 0.3, 1.0]), "inside": ([0.5, -0.45, 0.0], [2.5, 0.45, 0.0])}
SMOOTHED_GRIDPOINTS = 4000
# What the docs print about the machine, in this order (every version is in constraints.txt).
NAMED_PACKAGES = ("numpy", "scipy", "casadi", "mujoco", "toppra", "ruckig")

RECORDED = "Recorded by `python scripts/record_runs.py`"
VERDICTS = "The verdict of `zonetraj run`"  # the line above the verdict list in README.md and docs/study.md
MODE_TABLE = "| mode | pairs |"
CONTROLS = "The controls of `zonetraj run`"  # the line above the controls' list and table
CONTROLS_TABLE = "| region | built |"
ENERGY_MODELS = "The verdict of `zonetraj run` under each energy model"  # docs/study.md, "Energy models"
ENERGY_TABLE = "| energy model |"
SMOOTHED_TABLE = "| plan | kept |"
TIMING_TABLE = "| plan | NLP s |"
VERDICT_DOCUMENTS = ("README.md", "docs/study.md")
LAWS_DOCUMENT = "docs/laws.md"
WIDTH = 100  # the docs' line width
_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


# --- the records -------------------------------------------------------------------------------

def project_packages() -> list[str]:
    """The distributions pyproject.toml's dependencies and test extra name (extras' own
    distributions included: dask[distributed] → dask, distributed), sorted."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    names: set[str] = set()
    for requirement in [*project["dependencies"], *project["optional-dependencies"]["test"]]:
        name, extras = re.match(r"\s*([A-Za-z0-9_.-]+)(?:\[([^\]]*)\])?", requirement).groups()
        names.add(name)
        names.update(e.strip() for e in (extras or "").split(",") if e.strip() and _installed(e.strip()))
    return sorted(names, key=str.lower)


def _installed(name: str) -> bool:
    try:
        importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return False
    return True


def _cpu_model() -> str:
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        found = re.search(r"^model name\s*:\s*(.+)$", cpuinfo.read_text(), re.MULTILINE)
        if found:
            return found[1].strip()
    return platform.processor() or platform.machine()


def machine_record() -> dict[str, Any]:
    """This machine and the versions of the project's packages (machine.json)."""
    return {"date": datetime.now(UTC).strftime("%Y-%m-%d"), "cpu": _cpu_model(), "cores": os.cpu_count(),
            "os": platform.platform(), "python": platform.python_version(),
            "blas_threads": {v: os.environ.get(v) for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")},
            "packages": {name: importlib.metadata.version(name) for name in project_packages() if _installed(name)}}


def record_default_run() -> None:
    """README's first command, `zonetraj run` with every default, in a fresh process as a user
    runs it; its rows, pairs and settings kept in docs/runs/default/."""
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch) / "run"
        done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "run", "--out", str(out)],
                              stdout=subprocess.DEVNULL)
        if done.returncode not in (0, 1):  # 1: a step failed, which the verdict reports
            raise SystemExit(f"`zonetraj run` exited {done.returncode}")
        DEFAULT_RUN.mkdir(parents=True, exist_ok=True)
        for name in KEPT_FILES:
            write_atomically(DEFAULT_RUN / name, (out / name).read_text(encoding="utf-8"))


def smoothed_paths() -> dict[str, Any]:
    """Per mode planned between rpr3's default endpoints: the waypoints, those the smoothed path
    keeps, the largest distance of a dropped one, and TOPPRA's minimum time (margin 0,
    SMOOTHED_GRIDPOINTS) on the smoothed path and on the spline through every waypoint, s."""
    robot = load_robot("rpr3")
    zone = analyze(robot).zone
    start, goal = default_endpoints(robot, zone)
    comparison = compare_modes(robot, zone, start, goal, options=StudyOptions(timings=(), replay=False))
    modes = {}
    for result in comparison.results:
        waypoints, kept_zone = result.plan.path, zone if result.mode == "inside" else None
        smoothed = interpolate_path(robot, waypoints, kept_zone)
        every = interpolate_path(robot, waypoints, kept_zone, spacing_fraction=0.0)
        smoothed_s, every_s = (toppra_timing(robot, path, comparison.limits, gridpoints=SMOOTHED_GRIDPOINTS,
                                             margin=0.0).duration_s for path in (smoothed, every))
        modes[result.mode] = {"waypoints": len(waypoints), "kept": len(smoothed.knots),
                              "waypoint_distance": smoothed.waypoint_distance(waypoints), "smoothed_s": smoothed_s,
                              "every_waypoint_s": every_s}
    return {"gridpoints": SMOOTHED_GRIDPOINTS, "modes": modes}


def timing_plans() -> dict[str, Any]:
    """scripts/examples/compare_timing.py's numbers: per plan its endpoints, the NLP's minimum
    time, TOPPRA's (margin 0 and 1 %, unrounded), Ruckig's duration, s, and its largest deviation."""
    robot = load_robot("rpr3")
    limits, zone = Limits.for_robot(robot), analyze(robot).zone
    plans = {}
    for mode, (start, goal) in TIMING_PLANS.items():
        result = plan(robot, np.array(start), np.array(goal), zone=zone, mode=mode, objective="time",
                      options=PlanOptions(limits=limits))
        law_zone = zone if mode == "inside" else None
        exact, default = (toppra_law(robot, result.path, limits, zone=law_zone, margin=m) for m in (0.0, 0.01))
        jerk_limited = ruckig_law(robot, result.path, limits, zone=law_zone)
        plans[mode] = {"start": start, "goal": goal, "nlp_s": result.duration_s,
                       "toppra_margin_0_s": exact.info["unrounded_duration"],
                       "toppra_margin_1_s": default.info["unrounded_duration"], "ruckig_s": jerk_limited.duration_s,
                       "ruckig_max_deviation": jerk_limited.info["max_deviation"]}
    return {"plans": plans}


def _write_json(path: Path, value: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, json.dumps(value, indent=1, allow_nan=False) + "\n")


def record() -> None:
    """Every documented run, and the machine it ran on."""
    machine = machine_record()
    record_default_run()
    _write_json(SMOOTHED, smoothed_paths())
    _write_json(TIMING, timing_plans())
    _write_json(MACHINE, machine)
    write_atomically(CONSTRAINTS, "# The versions of docs/runs/machine.json: pip install -c docs/runs/constraints.txt "
                     "-e \".[test]\"\n" + "".join(f"{n}=={v}\n" for n, v in machine["packages"].items()))


# --- what the docs print -----------------------------------------------------------------------

def load(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def recorded_line(machine: dict[str, Any], what: str) -> str:
    """The line above a documented table or list: the command, date, machine and versions."""
    versions = ", ".join(f"{n} {machine['packages'][n]}" for n in NAMED_PACKAGES if n in machine["packages"])
    return (f"{RECORDED} on {machine['date']} in {what}: {machine['cpu']}, {machine['cores']} cores, "
            f"{machine['os']}, Python {machine['python']}, {versions} (every version: docs/runs/constraints.txt).")


def default_summary_blocks() -> tuple[list[str], list[str]]:
    """The default run's verdict sentences and its per-mode table (Markdown lines), as the
    report prints them, from docs/runs/default/."""
    document = load(DEFAULT_RUN / "study.json")
    rows = read_metrics(DEFAULT_RUN / "metrics.csv")
    summary = summarize(rows, document["settings"]["zone"]["fraction"])
    blocks = report_blocks(document["settings"], rows, summary, None, [], None, "")
    table = next(b for b in blocks if isinstance(b, Table) and b.header[:2] == ["mode", "pairs"])
    bullets = next(b for b in blocks if isinstance(b, Bullets))  # the verdict, zonetraj.study.verdicts(summary)
    return bullets.items, markdown([table]).splitlines()


def power_of_ten(value: float, digits: int = 1) -> str:
    """3.4e-4 → "3.4·10⁻⁴" (the docs' notation)."""
    mantissa, exponent = f"{value:.{digits}e}".split("e")
    return f"{mantissa}·10{str(int(exponent)).translate(_SUPERSCRIPTS)}"


def _signed(value: float, digits: int) -> str:
    text = f"{abs(value):.{digits}f}"
    return text if float(text) == 0 else ("−" if value < 0 else "+") + text


def smoothed_table(record: dict[str, Any]) -> list[str]:
    """docs/laws.md's smoothed-path table: one row per mode, free's folded into inside's where
    they print the same numbers (the free optimum is, or is as good as, the inside plan)."""
    cells = {}
    for mode, row in record["modes"].items():
        distance = row["waypoint_distance"]
        difference = _signed(100 * (row["smoothed_s"] / row["every_waypoint_s"] - 1), 2)
        cells[mode] = [str(row["kept"]), "< 10⁻¹² (a straight line)" if distance < 1e-12 else power_of_ten(distance),
                       f"{row['smoothed_s']:.4f}", f"{row['every_waypoint_s']:.4f}", f"{difference} %"]
    folded = cells.get("free") is not None and cells["free"] == cells.get("inside")
    lines = ["| plan | kept | waypoint distance | smoothed path, s | every waypoint, s | difference |",
             "|---|---|---|---|---|---|"]
    for mode, row in cells.items():
        if not (folded and mode == "free"):
            label = "inside (and free)" if folded and mode == "inside" else mode
            lines.append("| " + " | ".join([label, *row]) + " |")
    return lines


def _point(q: list[float]) -> str:
    return "(" + ", ".join(f"{x:g}".replace("-", "−") for x in q) + ")"


def timing_table(record: dict[str, Any]) -> list[str]:
    """docs/laws.md's table of the NLP, TOPPRA and Ruckig durations on the minimum-time plans."""
    lines = ["| plan | NLP s | TOPPRA margin 0, s | TOPPRA margin 1 %, s | Ruckig s | Ruckig max deviation |",
             "|---|---|---|---|---|---|"]
    for mode, row in record["plans"].items():
        lines.append(f"| {mode} {_point(row['start'])} → {_point(row['goal'])} | {row['nlp_s']:.3f} | "
                     f"{row['toppra_margin_0_s']:.3f} | {row['toppra_margin_1_s']:.3f} | {row['ruckig_s']:.3f} | "
                     f"{power_of_ten(row['ruckig_max_deviation'])} |")
    return lines


def default_energy_model_table() -> list[str]:
    """The default run's table "The verdict under each energy model" (Markdown lines), as the
    report prints it, from docs/runs/default/."""
    document = load(DEFAULT_RUN / "study.json")
    rows = read_metrics(DEFAULT_RUN / "metrics.csv")
    summary = summarize(rows, document["settings"]["zone"]["fraction"])
    blocks = report_blocks(document["settings"], rows, summary, None, [], None, "")
    return markdown([next(b for b in blocks if isinstance(b, Table) and b.header[0] == "energy model")]).splitlines()


def default_controls_blocks() -> tuple[list[str], list[str]]:
    """The default run's controls verdict sentences and table (Markdown lines), as the report
    prints them, from docs/runs/default/."""
    document = load(DEFAULT_RUN / "study.json")
    rows = read_metrics(DEFAULT_RUN / "metrics.csv")
    table = next(b for b in controls_blocks(document["settings"], rows) if isinstance(b, Table))
    return control_verdicts(region_effects(rows, document["settings"])), markdown([table]).splitlines()


def bullet_lines(items: list[str]) -> list[str]:
    lines = []
    for item in items:
        lines += textwrap.wrap(item, WIDTH, initial_indent="- ", subsequent_indent="  ", break_long_words=False,
                               break_on_hyphens=False)
    return lines


def _block_end(lines: list[str], start: int) -> int:
    """The end of the list item, table or paragraph starting at ``start``."""
    first = lines[start]
    end = start + 1
    while end < len(lines) and lines[end].strip():
        line = lines[end]
        if first.startswith("|") and not line.startswith("|"):
            break
        if first.startswith("- ") and not line.startswith(("- ", "  ")):
            break
        end += 1
    return end


def _replace(lines: list[str], document: str, anchor: str, prefix: str, new: list[str], recorded: str) -> None:
    """Replace the first block of lines (a list, a table) starting with ``prefix`` at or after
    the line starting with ``anchor``, and the RECORDED paragraph nearest above it (which must
    be within its section)."""
    first = next((i for i, line in enumerate(lines) if line.startswith(anchor)), None)
    if first is None:
        raise SystemExit(f"{document} has no line starting with {anchor!r}")
    start = next(i for i in range(first, len(lines)) if lines[i].startswith(prefix))
    lines[start:_block_end(lines, start)] = new
    above = next((i for i in range(start - 1, -1, -1) if lines[i].startswith((RECORDED, "#"))), None)
    if above is None or not lines[above].startswith(RECORDED):
        raise SystemExit(f"{document}: no paragraph starting with {RECORDED!r} above {anchor!r} in its section")
    lines[above:_block_end(lines, above)] = textwrap.wrap(recorded, WIDTH, break_long_words=False,
                                                          break_on_hyphens=False)


def rewritten() -> dict[str, str]:
    """Each documented page's text with the numbers of docs/runs/ (keyed by path from the root)."""
    machine = load(MACHINE)
    items, table = default_summary_blocks()
    control_items, control_table = default_controls_blocks()
    texts = {}
    for document in VERDICT_DOCUMENTS:
        lines = (ROOT / document).read_text(encoding="utf-8").splitlines()
        recorded = recorded_line(machine, "docs/runs/default/")
        _replace(lines, document, VERDICTS, "- ", bullet_lines(items), recorded)
        _replace(lines, document, VERDICTS, MODE_TABLE, table, recorded)
        _replace(lines, document, CONTROLS, "- ", bullet_lines(control_items), recorded)
        _replace(lines, document, CONTROLS, CONTROLS_TABLE, control_table, recorded)
        if document == "docs/study.md":
            _replace(lines, document, ENERGY_MODELS, ENERGY_TABLE, default_energy_model_table(), recorded)
        texts[document] = "\n".join(lines) + "\n"
    lines = (ROOT / LAWS_DOCUMENT).read_text(encoding="utf-8").splitlines()
    _replace(lines, LAWS_DOCUMENT, SMOOTHED_TABLE, SMOOTHED_TABLE, smoothed_table(load(SMOOTHED)),
             recorded_line(machine, "docs/runs/laws/smoothed_paths.json"))
    _replace(lines, LAWS_DOCUMENT, TIMING_TABLE, TIMING_TABLE, timing_table(load(TIMING)),
             recorded_line(machine, "docs/runs/laws/timing.json"))
    texts[LAWS_DOCUMENT] = "\n".join(lines) + "\n"
    return texts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs-only", action="store_true", help="rewrite the docs from docs/runs/ without running")
    args = parser.parse_args()
    if not args.docs_only:
        record()
    for document, text in rewritten().items():
        write_atomically(ROOT / document, text)
        print(f"wrote {document}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
