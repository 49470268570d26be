"""Reading motion-law files back: ``load_law`` with line-by-line checks of the CSV and its
JSON sidecar (written by :meth:`zonetraj.laws.law.MotionLaw.to_csv`)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj.errors import InputError
from zonetraj.laws.law import MotionLaw, csv_header
from zonetraj.model.limits import Limits


def load_law(path: str | Path, sidecar: str | Path | None = None) -> MotionLaw:
    """Read a law written by :meth:`MotionLaw.to_csv` (sidecar default: same name, ``.json``).

    Raises:
        InputError: a file is missing or malformed; CSV problems (missing columns, a value that
            is not a finite number, t not increasing) name the line.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"law file {path} not found")
    sidecar = Path(sidecar) if sidecar is not None else path.with_suffix(".json")
    meta = _read_sidecar(sidecar)
    table = _read_table(path, int(meta["joints"]))
    n = int(meta["joints"])
    if table.shape[0] != int(meta["samples"]):
        raise InputError(f"{path} has {table.shape[0]} samples but {sidecar} says {meta['samples']}: "
                         "the two files are not from the same law; write them again together")
    blocks = [table[:, 1 + i * n: 1 + (i + 1) * n] for i in range(4)]
    limits = Limits.from_dict(meta["limits"]) if meta.get("limits") else None
    return MotionLaw(t=table[:, 0], q=blocks[0], qd=blocks[1], qdd=blocks[2], tau=blocks[3], method=meta["method"],
                     model_hash=meta["model_hash"], limits=limits, zone=meta.get("zone"), info=meta.get("info", {}))


def _read_sidecar(sidecar: Path) -> dict[str, Any]:
    if not sidecar.is_file():
        raise InputError(f"sidecar {sidecar} not found: a law.csv needs its law.json beside it (give --meta PATH "
                         "if it lives elsewhere)")
    try:
        meta = json.loads(sidecar.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"{sidecar} is not valid JSON (line {exc.lineno}): {exc.msg}") from None
    missing = [k for k in ("method", "model_hash", "joints", "samples") if k not in meta]
    if meta.get("format") != "zonetraj-motion-law" or missing:
        raise InputError(f"{sidecar} is not a zonetraj motion-law sidecar (missing {missing or ['format']}): "
                         "write it with MotionLaw.to_csv or `zonetraj plan`")
    return meta


def _read_table(path: Path, n: int) -> np.ndarray:
    """The CSV's numbers as (N, 1 + 4n), checked line by line."""
    expected = csv_header(n)
    rows: list[list[float]] = []
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None:
            raise InputError(f"{path} is empty: expected the header {','.join(expected)}")
        header = [h.strip() for h in header]
        if header != expected:
            missing = [h for h in expected if h not in header]
            what = f"missing columns {missing}" if missing else f"columns {header}"
            raise InputError(f"{path} line 1: {what}; expected the header {','.join(expected)}")
        previous_t = -math.inf
        for row in reader:
            line = reader.line_num
            if not row:
                continue
            if len(row) != len(expected):
                raise InputError(f"{path} line {line}: {len(row)} values, expected {len(expected)} (one per column)")
            try:
                values = [float(v) for v in row]
            except ValueError:
                raise InputError(f"{path} line {line}: {next(v for v in row if not _is_float(v))!r} is not a number") from None
            if not all(math.isfinite(v) for v in values):
                column = expected[next(i for i, v in enumerate(values) if not math.isfinite(v))]
                raise InputError(f"{path} line {line}: column {column} is {row[expected.index(column)]}, "
                                 "not a finite number")
            if values[0] <= previous_t:
                raise InputError(f"{path} line {line}: t = {values[0]} does not increase (previous t = {previous_t}); "
                                 "samples must be in time order without repeats")
            previous_t = values[0]
            rows.append(values)
    if len(rows) < 2:
        raise InputError(f"{path} has {len(rows)} samples: a law needs at least 2")
    return np.array(rows)


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
