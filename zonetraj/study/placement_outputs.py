"""The matched placements written: ``placements.csv`` (and read back), the figure of energy
against the inertia predictor, and the report's section. Imports matplotlib."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from zonetraj._core.files import png_bytes, write_atomically, write_bytes_atomically
from zonetraj.errors import InputError
from zonetraj.study.document import Block, Image
from zonetraj.study.metrics import rows_csv
from zonetraj.study.placement_summary import placement_blocks, summarize_placements
from zonetraj.study.placements import COLUMNS, DEFAULT_PER_REGION, REGIONS, PlacementStudy

FIGURE = "figures/placements.png"
# The zone's green and a grey far from it.
REGION_COLOURS = {"zone": "#2e8b3a", "complement": "#7a7a7a"}
_TEXT = ("motion", "region", "start", "goal", "solver_status", "failed_stage", "error")
_INTEGER = ("placement", "iterations")


def placements_csv(rows: list[dict[str, Any]]) -> str:
    """The CSV text of ``rows`` (:data:`~zonetraj.study.placements.COLUMNS`), cells as metrics.csv's."""
    return rows_csv(rows, COLUMNS)


def read_placements(path: str | Path) -> list[dict[str, Any]]:
    """The rows of a placements.csv, typed as :meth:`PlacementStudy.rows` gives them.

    Raises:
        InputError: the file lacks a column of COLUMNS or a cell is not of its column's type.
    """
    reader = csv.DictReader(io.StringIO(Path(path).read_text(encoding="utf-8")))
    missing = [name for name in COLUMNS if name not in (reader.fieldnames or [])]
    if missing:
        raise InputError(f"{path} is not a placements.csv: no column {', '.join(missing)}")

    def parsed(name: str, text: str) -> Any:
        if text == "" or name in _TEXT:
            return None if text == "" else text
        return int(text) if name in _INTEGER else float(text)

    try:
        return [{name: parsed(name, row[name]) for name in COLUMNS} for row in reader]
    except ValueError as exc:
        raise InputError(f"{path} line {reader.line_num}: {exc}") from None


def placements_figure(rows: list[dict[str, Any]]) -> Figure:
    """Energy against the inertia predictor (left) and the energy above the gravity bound (right),
    one point per placement with an energy, coloured by region."""
    figure = Figure(figsize=(10, 4.2), layout="constrained")
    axes = figure.subplots(1, 2)
    for ax, column, label in zip(axes, ("energy_J", "energy_above_gravity_J"),
                                 ("energy, J", "energy above the gravity bound, J")):
        for region in REGIONS:
            done = [r for r in rows if r["region"] == region and r[column] is not None]
            ax.scatter([r["inertia_predictor"] for r in done], [r[column] for r in done], s=18,
                       color=REGION_COLOURS[region], label=f"endpoints in the {region}")
        ax.set_xlabel("inertia predictor: mean ΔqᵀM(q)Δq along the straight segment")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend()
    return figure


def write_placements(study: PlacementStudy, out_dir: str | Path) -> tuple[list[Path], list[Block]]:
    """OUT/placements.csv and OUT/figures/placements.png; returns the paths written and the
    report's section (:func:`~zonetraj.study.placement_summary.placement_blocks`)."""
    out_dir = Path(out_dir)
    rows = study.rows()
    per_region = len(study.motions[0].placements) // len(REGIONS) if study.motions else DEFAULT_PER_REGION
    options = study.options
    duration = (f"T = {options.duration_s:g} s given" if options.duration_s is not None else
                f"{options.duration_factor:g} × the shortest T at which its straight line keeps the limits")
    image = Image(FIGURE, png_bytes(placements_figure(rows)),
                  "Matched placements: each plan's energy (left) and its energy above the gravity bound (right) "
                  "against the inertia predictor, by the region of its endpoints.")
    written = [write_atomically(out_dir / "placements.csv", placements_csv(rows)),
               write_bytes_atomically(out_dir / image.path, image.data)]
    blocks = placement_blocks(summarize_placements(rows, study.seed),
                              {"seed": study.seed, "per_region": per_region, "duration": duration}, image)
    return written, blocks
