"""``metrics.csv``: the study's rows as text and back.

Numbers are written in shortest round-trip form (reading gives the same floats), a missing value
as an empty cell, ``at_goal`` as true/false; text cells are quoted where they need it.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

from zonetraj.errors import InputError
from zonetraj.study.comparison import ENERGY_COLUMNS
from zonetraj.study.study import COLUMNS

_TEXT = ("region", "pair", "mode", "timing", "law", "solver_status", "notes", "failed_stage", "error")


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def rows_csv(rows: list[dict[str, Any]], columns: tuple[str, ...]) -> str:
    """The CSV text of ``rows`` (dicts with every one of ``columns``), cells as metrics.csv's."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows([_cell(row[name]) for name in columns] for row in rows)
    return out.getvalue()


def metrics_csv(rows: list[dict[str, Any]]) -> str:
    """The CSV text of ``rows`` (dicts with the :data:`~zonetraj.study.study.COLUMNS`)."""
    return rows_csv(rows, COLUMNS)


def _parsed(name: str, text: str) -> Any:
    if text == "":
        return None
    if name in _TEXT:
        return text
    if name == "at_goal":
        return text == "true"
    if name == "iterations":
        return int(text)
    return float(text)


def read_metrics(path: str | Path) -> list[dict[str, Any]]:
    """The rows of a metrics.csv, typed as :meth:`Study.rows` gives them; a file written before
    the energy models' columns (``energy_<model>_J``) has them None.

    Raises:
        InputError: the file lacks another column of COLUMNS or a cell is not of its column's type.
    """
    reader = csv.DictReader(io.StringIO(Path(path).read_text(encoding="utf-8")))
    missing = [name for name in COLUMNS if name not in (reader.fieldnames or []) and name not in ENERGY_COLUMNS]
    if missing:
        raise InputError(f"{path} is not a study's metrics.csv: no column {', '.join(missing)}")
    try:
        return [{name: _parsed(name, row.get(name, "")) for name in COLUMNS} for row in reader]
    except ValueError as exc:
        raise InputError(f"{path} line {reader.line_num}: {exc}") from None
