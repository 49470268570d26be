"""A layout's files: ``layout.csv`` (one row per candidate), ``layout.json`` (the rows, the
predictors' correlations with the energy, the screening, the best and the given placement),
``best_cell.toml`` (the cell file with the best base pose), and unless figures are off
``figures/heatmaps.png`` and ``report.html``. The sentences come from the numbers
(:func:`sentences`), nothing typed in."""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj._core.files import png_bytes, save_png, write_atomically
from zonetraj.layout.predict import correlations, planned_rows, screening
from zonetraj.layout.spec import LayoutSpec

FORMAT = "zonetraj.layout/1"
MARKER = "layout.json"  # what marks a folder as a layout's output, which a new run may replace
COLUMNS = ("source", "on_grid", "x", "y", "yaw_deg", "z", "reachable", "reason", "zone_share", "zone_score", "inertia",
           "planned", "cycle_energy_J", "cycle_time_s")
BEST_CELL = "best_cell.toml"


def best_row(rows: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The planned row of the lowest cycle energy, None when none was planned."""
    planned = planned_rows(rows)
    return min(planned, key=lambda r: r["cycle_energy_J"]) if planned else None


def _csv(rows: list[dict[str, Any]]) -> str:
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=COLUMNS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    writer.writerows({k: ("" if row[k] is None else row[k]) for k in COLUMNS} for row in rows)
    return text.getvalue()


def best_cell_text(text: str, row: dict[str, Any], roll_pitch: tuple[float, float]) -> str:
    """The cell file ``text`` with its [arm] base_xyz and base_rpy set to ``row``'s pose (yaw in
    rad, the cell's roll and pitch kept); the rest of the file as it was."""
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.strip() == "[arm]")
    end = next((k for k in range(start + 1, len(lines)) if lines[k].lstrip().startswith("[")), len(lines))
    values = {"base_xyz": [row["x"], row["y"], row["z"]],
              "base_rpy": [roll_pitch[0], roll_pitch[1], float(np.radians(row["yaw_deg"]))]}
    for name, value in values.items():
        line = f"{name} = [{', '.join(repr(float(v)) for v in value)}]   # zonetraj layout's best placement"
        found = [k for k in range(start + 1, end) if re.match(rf"\s*{name}\s*=", lines[k])]
        if found:
            lines[found[0]] = line
        else:
            lines.insert(start + 1, line)
            end += 1
    return "\n".join(lines) + "\n"


def _compared(best: dict[str, Any] | None, given: dict[str, Any]) -> dict[str, Any]:
    keys = ("x", "y", "yaw_deg", "reachable", "reason", "zone_share", "zone_score", "inertia", "cycle_energy_J",
            "cycle_time_s")
    summary: dict[str, Any] = {"given": {k: given[k] for k in keys},
                               "best": None if best is None else {k: best[k] for k in keys}}
    if best is not None and given["cycle_energy_J"] is not None:
        summary["energy_saved_share"] = 1 - best["cycle_energy_J"] / given["cycle_energy_J"]
    return summary


def sentences(summary: dict[str, Any]) -> list[str]:
    """The findings as sentences, from ``summary``'s numbers."""
    rows = summary["rows"]
    said = [f"{len(rows)} candidates: {sum(r['reachable'] for r in rows)} reach every point, "
            f"{sum(r['cycle_energy_J'] is not None for r in rows)} planned (budget {summary['budget']})."]
    best, given = summary["placements"]["best"], summary["placements"]["given"]
    if given["cycle_energy_J"] is not None:
        said.append(f"Given placement (x {given['x']:.3f} m, y {given['y']:.3f} m, yaw {given['yaw_deg']:.1f}°): "
                    f"cycle energy {given['cycle_energy_J']:.4g} J, {given['cycle_time_s']:.3f} s at full speed, "
                    f"{100 * given['zone_share']:.1f} % in the zone.")
    else:
        said.append(f"Given placement not planned: {given['reason']}.")
    if best is not None:
        saved = summary["placements"].get("energy_saved_share")
        said.append(f"Best placement (x {best['x']:.3f} m, y {best['y']:.3f} m, yaw {best['yaw_deg']:.1f}°): "
                    f"cycle energy {best['cycle_energy_J']:.4g} J, {best['cycle_time_s']:.3f} s at full speed, "
                    f"{100 * best['zone_share']:.1f} % in the zone"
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
        "region": {"x": layout.ranges[0].tolist(), "y": layout.ranges[1].tolist(),
                   "yaw_deg": layout.ranges[2].tolist(), "z": layout.z, "grid": list(layout.grid)},
        "budget": layout.budget, "front_points": layout.front_points, "seed": layout.seed,
        "placements": _compared(best, given),
        "correlations": [c.to_dict() for c in correlations(rows, layout.seed)],
        "screening": screening(rows, layout.screen_top), "cpu_time_s": cpu_time_s or {},
        "rows": rows}
    write_atomically(out / "layout.csv", _csv(rows))
    if best is not None:
        roll, pitch, _ = layout.cell.mounting.base_rpy
        text = layout.cell.path.read_text(encoding="utf-8")
        write_atomically(out / BEST_CELL, best_cell_text(text, best, (roll, pitch)))
    if figures:
        _write_report(summary, best, given, out)
    write_atomically(out / MARKER, json.dumps(summary, indent=1) + "\n")
    return summary


def _write_report(summary: dict[str, Any], best: dict[str, Any] | None, given: dict[str, Any], out: Path) -> None:
    from zonetraj.layout.plots import heatmaps_figure
    from zonetraj.study.document import Block, Bullets, Heading, Image, Table, html_document

    figure = heatmaps_figure(summary["rows"], best, given)
    save_png(figure, out / "figures" / "heatmaps.png")
    shown = [("given", given)] + ([("best", best)] if best is not None else [])

    def cell(value: Any, form: str) -> str:
        return "—" if value is None else format(value, form)

    table = Table(["placement", "x, m", "y, m", "yaw, °", "cycle energy, J", "cycle time at full speed, s",
                   "share in zone", "mean zone score", "inertia predictor"],
                  [[name, cell(r["x"], ".3f"), cell(r["y"], ".3f"), cell(r["yaw_deg"], ".1f"),
                    cell(r["cycle_energy_J"], ".4g"), cell(r["cycle_time_s"], ".3f"), cell(r["zone_share"], ".3f"),
                    cell(r["zone_score"], ".4g"), cell(r["inertia"], ".4g")] for name, r in shown])
    blocks: list[Block] = [Heading(f"zonetraj layout: {summary['name']}", 1), Bullets(sentences(summary)), table,
                           Image("figures/heatmaps.png", png_bytes(figure),
                                 "Over the base's x, y (the grid; yaw folded): reachability, the zone predictor, "
                                 "the planned cycle energy; refinement dots, the given square, the best star.")]
    write_atomically(out / "report.html", html_document(blocks, f"zonetraj layout: {summary['name']}"))
