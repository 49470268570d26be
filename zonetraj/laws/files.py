"""Reading motion-law files back: ``load_law`` with line-by-line checks of the CSV and its
JSON sidecar (written by :meth:`zonetraj.laws.law.MotionLaw.to_csv`; version 1's files, with
columns ``q1..qn`` and no robot or joint names, too)."""

from __future__ import annotations

import csv
import json
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj.errors import InputError
from zonetraj.laws.law import FORMAT_VERSION, MotionLaw, check_joint_names, csv_header
from zonetraj.model.arguments import check_path
from zonetraj.model.limits import Limits


def load_law(path: str | Path, sidecar: str | Path | None = None) -> MotionLaw:
    """Read a law written by :meth:`MotionLaw.to_csv` (sidecar default: same name, ``.json``).

    The CSV is UTF-8 (a byte-order mark and CRLF line ends are fine), parsed by numpy's C reader
    straight into one float array, so memory stays close to the array's size (N·(1+4n)·8 bytes).

    Raises:
        InputError: a file is missing or malformed, naming the file; CSV problems (missing
            columns, a value that is not a finite number, t not increasing, bytes that are not
            UTF-8) name the line.
    """
    path = check_path(path)
    if not path.is_file():
        raise InputError(f"law file {path} not found")
    sidecar = check_path(sidecar, "sidecar") if sidecar is not None else path.with_suffix(".json")
    meta = _read_sidecar(sidecar)
    n = meta["joints"]
    table = _read_table(path, csv_header(n, meta.get("joint_names")))
    if table.shape[0] != meta["samples"]:
        raise InputError(f"{path} has {table.shape[0]} samples but {sidecar} says {meta['samples']}: "
                         "the two files are not from the same law; write them again together")
    blocks = [table[:, 1 + i * n: 1 + (i + 1) * n] for i in range(4)]
    return MotionLaw(t=table[:, 0], q=blocks[0], qd=blocks[1], qdd=blocks[2], tau=blocks[3], method=meta["method"],
                     model_hash=meta["model_hash"], limits=meta["limits"], zone=meta.get("zone"),
                     info=meta.get("info", {}), joint_names=meta.get("joint_names"), robot_name=meta.get("robot"))


# The sidecar's required fields: their type and, for counts, the least value.
_SIDECAR_FIELDS: dict[str, tuple[type[Any], int | None]] = {"method": (str, None), "model_hash": (str, None),
                                                            "joints": (int, 1), "samples": (int, 0)}


def _read_sidecar(sidecar: Path) -> dict[str, Any]:
    """The sidecar's fields, checked for type; ``limits`` as :class:`Limits` or None."""
    if not sidecar.is_file():
        raise InputError(f"sidecar {sidecar} not found: a law.csv needs its law.json beside it (give --meta PATH "
                         "if it lives elsewhere)")
    again = "write it with MotionLaw.to_csv or `zonetraj plan`"
    try:
        meta = json.loads(sidecar.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"{sidecar} is not UTF-8 text (byte {exc.start}): {again}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{sidecar} is not valid JSON (line {exc.lineno}): {exc.msg}") from None
    if not isinstance(meta, dict):
        raise InputError(f"{sidecar} holds a JSON {type(meta).__name__}, not a motion-law sidecar object: {again}")
    missing = [k for k in _SIDECAR_FIELDS if k not in meta]
    if meta.get("format") != "zonetraj-motion-law" or missing:
        raise InputError(f"{sidecar} is not a zonetraj motion-law sidecar (missing {missing or ['format']}): {again}")
    for key, (kind, least) in _SIDECAR_FIELDS.items():
        value = meta[key]
        if not isinstance(value, kind) or isinstance(value, bool) or (least is not None and value < least):
            need = "a string" if least is None else f"an integer ≥ {least}"
            raise InputError(f"{sidecar}: {key} is {value!r}, not {need}: {again}")
    version = meta.get("version", 1)
    if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version <= FORMAT_VERSION:
        raise InputError(f"{sidecar}: version {version!r} is not one this zonetraj reads (1 to {FORMAT_VERSION}): "
                         "write it with this version's MotionLaw.to_csv, or update zonetraj")
    names, robot = meta.get("joint_names"), meta.get("robot")
    if names is not None:
        try:
            if not isinstance(names, list):
                raise InputError(f"joint_names {names!r} is not a list")
            meta["joint_names"] = check_joint_names(names, meta["joints"])
        except InputError as exc:
            raise InputError(f"{sidecar}: {exc}: {again}") from None
    if robot is not None and not isinstance(robot, str):
        raise InputError(f"{sidecar}: robot is {robot!r}, not a string: {again}")
    limits = meta.get("limits")
    if limits:
        try:
            meta["limits"] = Limits.from_dict(limits)
        except (KeyError, TypeError, ValueError, AttributeError, InputError) as exc:
            what = f"no {exc.args[0]!r}" if isinstance(exc, KeyError) else " ".join(str(exc).split())[:120]
            raise InputError(f"{sidecar}: limits are malformed ({what}): {again}") from None
        if any(np.shape(getattr(meta["limits"], kind)) != (meta["joints"],) for kind in ("velocity", "effort")):
            raise InputError(f"{sidecar}: limits are not one per joint ({meta['joints']}): {again}")
    else:
        meta["limits"] = None
    return meta


def _read_table(path: Path, expected: list[str]) -> np.ndarray:
    """The CSV's numbers as (N, len(expected)) under the header ``expected``: parsed in one pass
    by numpy; when anything is wrong, scanned line by line to say where (:func:`_first_problem`)."""
    expected = [h.strip() for h in expected]
    try:
        with path.open(encoding="utf-8-sig", newline=None) as handle:
            header = [h.strip() for h in next(csv.reader([handle.readline()]), [])]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # "input contained no data": reported below
                table = np.loadtxt(handle, delimiter=",", dtype=float, ndmin=2)
    except (ValueError, csv.Error):  # UnicodeDecodeError included
        table = None
    if (table is None or header != expected or table.shape[0] < 2 or table.shape[1] != len(expected)
            or not np.all(np.isfinite(table)) or np.any(np.diff(table[:, 0]) <= 0)):
        _first_problem(path, expected)
        # numpy refused a file the line checks accept (a form of number only Python reads)
        raise InputError(f"{path} is not a motion-law CSV of plain numbers with the header {','.join(expected)}")
    return table


def _first_problem(path: Path, expected: list[str]) -> None:
    """Raise an InputError for the first line of ``path`` that is not a law's (if any)."""
    line = 0
    try:
        with path.open(encoding="utf-8-sig", newline=None) as handle:
            reader = csv.reader(handle)
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path} is empty: expected the header {','.join(expected)}")
            header = [h.strip() for h in header]
            if header != expected:
                missing = [h for h in expected if h not in header]
                what = f"missing columns {missing}" if missing else f"columns {header}"
                raise InputError(f"{path} line 1: {what}; expected the header {','.join(expected)}")
            previous_t, samples = -math.inf, 0
            for row in reader:
                line = reader.line_num
                if row:
                    previous_t = _check_row(path, line, row, expected, previous_t)
                    samples += 1
    except UnicodeDecodeError as exc:
        raise InputError(f"{path} after line {line}: byte {exc.object[exc.start:exc.start + 1]!r} is not UTF-8 "
                         "text; save the CSV as UTF-8") from None
    except csv.Error as exc:
        raise InputError(f"{path} line {line + 1}: {exc} (not a text CSV)") from None
    if samples < 2:
        raise InputError(f"{path} has {samples} samples: a law needs at least 2")


def _check_row(path: Path, line: int, row: list[str], expected: list[str], previous_t: float) -> float:
    """The row's t after checking its values (InputError naming ``line`` otherwise)."""
    if len(row) != len(expected):
        raise InputError(f"{path} line {line}: {len(row)} values, expected {len(expected)} (one per column)")
    try:
        values = [float(v) for v in row]
    except ValueError:
        raise InputError(f"{path} line {line}: {next(v for v in row if not _is_float(v))!r} is not a number") from None
    if not all(math.isfinite(v) for v in values):
        column = next(i for i, v in enumerate(values) if not math.isfinite(v))
        raise InputError(f"{path} line {line}: column {expected[column]} is {row[column]}, not a finite number")
    if values[0] <= previous_t:
        raise InputError(f"{path} line {line}: t = {values[0]} does not increase (previous t = {previous_t}); "
                         "samples must be in time order without repeats")
    return values[0]


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
