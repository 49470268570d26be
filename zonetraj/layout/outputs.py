"""A layout's files: ``layout.csv`` (one row per candidate), ``layout.json`` (the rows, the
predictors' correlations with the energy, the screening, the best and the given placement),
``best_cell.toml`` (the cell file with the best base pose and the task points' shift),
``best_cell/`` (the best candidate's full cell run, as ``zonetraj cell`` writes it), and unless
figures are off ``figures/heatmaps.png`` and ``report.html`` (with the best cell's GIF). The
sentences come from the numbers (:func:`sentences`), nothing typed in."""

from __future__ import annotations

import csv
import io
import json
import re
import shutil
import tomllib
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from zonetraj._core.files import png_bytes, save_png, write_atomically
from zonetraj.cells.spec import CellSpec
from zonetraj.errors import InputError
from zonetraj.layout.candidates import given_pose, placed_cell, row_pose
from zonetraj.layout.predict import correlations, planned_rows, screening
from zonetraj.layout.spec import POSE_COLUMNS, LayoutSpec

if TYPE_CHECKING:
    from zonetraj.study.document import Block

FORMAT = "zonetraj.layout/2"
MARKER = "layout.json"  # what marks a folder as a layout's output, which a new run may replace
COLUMNS = ("source", "on_grid", *POSE_COLUMNS, "z", "reachable", "reason", "zone_share", "zone_score", "inertia",
           "planned", "cycle_energy_J", "cycle_time_s", "confirmed_energy_J", "confirm_reason")
BEST_CELL = "best_cell.toml"
BEST_RUN = "best_cell"  # the best candidate's full cell run (zonetraj cell's files, cycle.gif among them)


def best_row(rows: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The row of the lowest full-run energy among the confirmed ones, else (none confirmed) of
    the lowest ranking energy; None when none was planned."""
    confirmed = [r for r in rows if r["confirmed_energy_J"] is not None]
    if confirmed:
        return min(confirmed, key=lambda r: r["confirmed_energy_J"])
    planned = planned_rows(rows)
    return min(planned, key=lambda r: r["cycle_energy_J"]) if planned else None


def _csv(rows: list[dict[str, Any]]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: ("" if row[k] is None else row[k]) for k in COLUMNS} for row in rows)
    return text.getvalue()


def _set_key(lines: list[str], header: str, name: str, value: str) -> None:
    """Set ``name = value`` in the table ``[header]`` of the TOML ``lines`` (in place): its line
    replaced, or inserted after the header (appended with the header when there is none)."""
    start = next((k for k, line in enumerate(lines) if re.fullmatch(rf"\[\s*{re.escape(header)}\s*\]\s*(#.*)?",
                                                                    line.strip())), None)
    line = f"{name} = {value}   # zonetraj layout's best placement"
    if start is None:
        lines += ["", f"[{header}]", line]
        return
    end = next((k for k in range(start + 1, len(lines)) if lines[k].lstrip().startswith("[")), len(lines))
    found = [k for k in range(start + 1, end) if re.match(rf"\s*{name}\s*=", lines[k])]
    if found:
        lines[found[0]] = line
    else:
        lines.insert(start + 1, line)


def best_cell_text(text: str, cell: CellSpec) -> str:
    """The cell file ``text`` with [arm] base_xyz and base_rpy set to ``cell``'s mounting (the
    placed cell, :func:`zonetraj.layout.candidates.placed_cell`), ``model`` made absolute when it
    is a file (the text is written elsewhere) and every tool position's ``xyz`` set to ``cell``'s
    (shifted); the rest of the file as it was.

    Raises:
        InputError: a value could not be set in the text (checked by reading it back), e.g. a
            point not written as a ``[points.NAME]`` table with its ``xyz`` on one line.
    """
    def numbers(values: tuple[float, ...]) -> str:
        return f"[{', '.join(repr(float(v)) for v in values)}]"

    lines = text.splitlines()
    _set_key(lines, "arm", "base_xyz", numbers(cell.mounting.base_xyz))
    _set_key(lines, "arm", "base_rpy", numbers(cell.mounting.base_rpy))
    if Path(cell.model).is_file():
        _set_key(lines, "arm", "model", json.dumps(cell.model))
    for name, point in cell.points.items():
        if point.xyz is not None:
            _set_key(lines, f"points.{name}", "xyz", numbers(point.xyz))
    written = "\n".join(lines) + "\n"
    try:
        data = tomllib.loads(written)
        ok = (tuple(data["arm"]["base_xyz"]) == cell.mounting.base_xyz
              and tuple(data["arm"]["base_rpy"]) == cell.mounting.base_rpy
              and all(tuple(data["points"][name]["xyz"]) == point.xyz
                      for name, point in cell.points.items() if point.xyz is not None))
    except (tomllib.TOMLDecodeError, KeyError, TypeError):
        ok = False
    if not ok:
        raise InputError(f"{cell.path}: best_cell.toml cannot be written from this file's text: write [arm] and "
                         "each point as tables ([points.NAME]) with base_xyz, base_rpy and xyz on one line each")
    return written


def check_best_cell(layout: LayoutSpec) -> None:
    """Fail before any work when best_cell.toml could not be written from the cell file's text
    (:func:`best_cell_text`'s InputError), tried with every pose coordinate and shift moved."""
    trial = given_pose(layout.cell) + np.array([0.1, 0.1, 1.0, 0.1, 0.1, 0.1])
    best_cell_text(layout.cell.path.read_text(encoding="utf-8"), placed_cell(layout, trial))


def _compared(best: dict[str, Any] | None, given: dict[str, Any]) -> dict[str, Any]:
    keys = (*POSE_COLUMNS, "reachable", "reason", "zone_share", "zone_score", "inertia", "cycle_energy_J",
            "cycle_time_s", "confirmed_energy_J", "confirm_reason")
    summary: dict[str, Any] = {"given": {k: given[k] for k in keys},
                               "best": None if best is None else {k: best[k] for k in keys}}
    if best is not None:
        basis = "confirmed_energy_J" if best["confirmed_energy_J"] is not None else "cycle_energy_J"
        if given[basis] is not None:
            summary["energy_saved_share"] = 1 - best[basis] / given[basis]
            summary["energy_basis"] = basis
    return summary


def _placement(row: dict[str, Any], shifted: bool) -> str:
    """``x …, y …, yaw …`` (and the points' shift when the region has one) of ``row``."""
    said = f"x {row['x']:.3f} m, y {row['y']:.3f} m, yaw {row['yaw_deg']:.1f}°"
    if shifted:
        said += f", points shifted by ({row['shift_x']:.3f}, {row['shift_y']:.3f}, {row['shift_z']:.3f}) m"
    return said


def _energies(row: dict[str, Any]) -> str:
    """The row's cycle energy: the full run's when there is one, and the ranking's."""
    ranked = f"{row['cycle_energy_J']:.4g} J ranking (one speed factor)"
    if row["confirmed_energy_J"] is None:
        return f"cycle energy {ranked}" + (f", full run failed: {row['confirm_reason']}" if row["confirm_reason"]
                                           else "")
    return f"cycle energy {row['confirmed_energy_J']:.4g} J by the full cell run ({ranked})"


def sentences(summary: dict[str, Any]) -> list[str]:
    """The findings as sentences, from ``summary``'s numbers."""
    rows = summary["rows"]
    shifted = summary["region"]["shifted"]
    said = [f"{len(rows)} candidates: {sum(r['reachable'] for r in rows)} reach every point, "
            f"{sum(r['cycle_energy_J'] is not None for r in rows)} ranked (budget {summary['budget']}), "
            f"{sum(r['confirmed_energy_J'] is not None for r in rows)} by the full cell run too."]
    best, given = summary["placements"]["best"], summary["placements"]["given"]
    if given["cycle_energy_J"] is not None:
        said.append(f"Given placement ({_placement(given, shifted)}): {_energies(given)}, "
                    f"{given['cycle_time_s']:.3f} s at full speed, {100 * given['zone_share']:.1f} % in the zone.")
    else:
        said.append(f"Given placement not planned: {given['reason']}.")
    if best is not None:
        saved = summary["placements"].get("energy_saved_share")
        said.append(f"Best placement ({_placement(best, shifted)}): {_energies(best)}, "
                    f"{best['cycle_time_s']:.3f} s at full speed, {100 * best['zone_share']:.1f} % in the zone"
                    + (f"; {100 * saved:.1f} % less energy than the given one." if saved is not None else "."))
    for c in summary["correlations"]:
        if c["rho"] is None:
            said.append(f"Spearman ρ of {c['predictor']} with the energy: undefined ({c['count']} planned, "
                        "or constant).")
        else:
            said.append(f"Spearman ρ of {c['predictor']} with the energy: {c['rho']:+.2f} "
                        f"({100 * c['level']:.0f} % bootstrap interval [{c['lo']:+.2f}, {c['hi']:+.2f}], "
                        f"{c['count']} planned).")
    screen = summary["screening"]
    if screen is not None:
        said.append(f"Screening: planning only the zone predictor's top {screen['top']} of {screen['of']} grid "
                    f"candidates saves {100 * screen['saved_share']:.0f} % of the plans; its best is "
                    f"{100 * screen['gap_share']:.1f} % above the grid's best ({screen['screened_best_J']:.4g} J "
                    f"against {screen['full_best_J']:.4g} J).")
    return said


def write_layout(layout: LayoutSpec, rows: list[dict[str, Any]], out: str | Path, *, figures: bool = True,
                 cpu_time_s: dict[str, float] | None = None) -> dict[str, Any]:
    """Write the layout's files (module docstring) into ``out``; the summary written as layout.json."""
    out = Path(out)
    best, given = best_row(rows), next(r for r in rows if r["source"] == "given")
    summary: dict[str, Any] = {
        "format": FORMAT, "cell": str(layout.cell.path), "name": layout.cell.name,
        "region": {**{name: layout.ranges[k].tolist() for k, name in enumerate(POSE_COLUMNS)}, "z": layout.z,
                   "grid": list(layout.grid), "shifted": layout.shifted},
        "budget": layout.budget, "front_points": layout.front_points, "recheck": layout.recheck,
        "confirm": layout.confirm, "seed": layout.seed,
        "placements": _compared(best, given),
        "correlations": [c.to_dict() for c in correlations(rows, layout.seed)],
        "screening": screening(rows, layout.screen_top), "cpu_time_s": cpu_time_s or {},
        "rows": rows}
    write_atomically(out / "layout.csv", _csv(rows))
    if best is not None:
        text = layout.cell.path.read_text(encoding="utf-8")
        write_atomically(out / BEST_CELL, best_cell_text(text, placed_cell(layout, row_pose(best))))
        if best["cell_folder"] is not None and Path(best["cell_folder"]).is_dir():
            shutil.copytree(best["cell_folder"], out / BEST_RUN)
    if figures:
        _write_report(summary, best, given, out)
    write_atomically(out / MARKER, json.dumps(summary, indent=1) + "\n")
    return summary


def _gif_block(best: dict[str, Any] | None, out: Path) -> Block:
    """The best cell's GIF (its full run's ``cycle.gif``), or a paragraph saying why there is none."""
    from zonetraj.study.document import Image, Paragraph

    gif = None if best is None else best["gif"]
    if gif is not None and gif["written"] and (out / BEST_RUN / "cycle.gif").is_file():
        return Image(f"{BEST_RUN}/cycle.gif", (out / BEST_RUN / "cycle.gif").read_bytes(),
                     f"The best placement's energy-optimal cycle, rendered by {gif['how']} (its full cell run: "
                     f"{BEST_RUN}/report.html).")
    if best is None:
        why = "no candidate was planned"
    elif gif is not None:
        why = gif["why_not"]
    elif best["confirm_reason"]:
        why = f"the best placement's full cell run failed: {best['confirm_reason']}"
    else:
        why = "the best placement had no full cell run (confirm = 0)"
    return Paragraph(f"No GIF of the best cell: {why}.")


def _write_report(summary: dict[str, Any], best: dict[str, Any] | None, given: dict[str, Any], out: Path) -> None:
    from zonetraj.layout.plots import heatmaps_figure, plane_axes
    from zonetraj.study.document import Bullets, Heading, Image, Table, html_document

    axes = plane_axes(summary["rows"])
    figure = heatmaps_figure(summary["rows"], best, given, axes)
    save_png(figure, out / "figures" / "heatmaps.png")
    shown = [("given", given)] + ([("best", best)] if best is not None else [])

    def cell(value: Any, form: str) -> str:
        return "—" if value is None else format(value, form)

    shifts = ["shift_x", "shift_y", "shift_z"] if summary["region"]["shifted"] else []
    table = Table(["placement", "x, m", "y, m", "yaw, °", *(f"points' {name}, m" for name in shifts),
                   "full-run cycle energy, J", "ranking cycle energy, J", "cycle time at full speed, s",
                   "share in zone", "mean zone score", "inertia predictor"],
                  [[name, cell(r["x"], ".3f"), cell(r["y"], ".3f"), cell(r["yaw_deg"], ".1f"),
                    *(cell(r[k], ".3f") for k in shifts), cell(r["confirmed_energy_J"], ".4g"),
                    cell(r["cycle_energy_J"], ".4g"), cell(r["cycle_time_s"], ".3f"), cell(r["zone_share"], ".3f"),
                    cell(r["zone_score"], ".4g"), cell(r["inertia"], ".4g")] for name, r in shown])
    blocks: list[Block] = [Heading(f"zonetraj layout: {summary['name']}", 1), Bullets(sentences(summary)), table,
                           Image("figures/heatmaps.png", png_bytes(figure),
                                 f"Over the grid's {axes[0]}, {axes[1]} (the other axes folded): reachability, the "
                                 "zone predictor, the ranking cycle energy, the cycle time at full speed; refinement "
                                 "dots, the given square, the best star."),
                           Heading("The best cell"), _gif_block(best, out)]
    write_atomically(out / "report.html", html_document(blocks, f"zonetraj layout: {summary['name']}"))
