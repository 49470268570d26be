"""The results of a zone analysis and their file, ``zone.json`` (docs/zones.md describes it):
every nonzero element with its extrema (:class:`ElementReport`), and the zone
(:class:`ZoneAnalysis`). ``load_zone_analysis`` / ``load_zone`` read the file back."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.errors import InputError
from zonetraj.model.arguments import check_path
from zonetraj.zones.elements import Element, find_element
from zonetraj.zones.extrema import ElementExtrema, StationaryPoint
from zonetraj.zones.measures import InertiaMeasures, MeasureExtremes
from zonetraj.zones.zone import (
    COMBINATIONS,
    DEFAULT_SHARPNESS,
    DEFAULT_SMOOTHING,
    Smoothing,
    Zone,
    ZoneGrid,
    ZoneSamples,
    ZoneTerm,
)

FORMAT = "zonetraj.zone/1"
_AT_BOUND = 1e-9  # a coordinate this close to a bound (relative to the range) is on it


@dataclass(kw_only=True)
class ElementReport(ElementExtrema):
    """One nonzero element and its extrema over the workspace box (see :class:`ElementExtrema`).

    ``index`` is 0-based (row, column) in ``matrix`` (the ``name`` is 1-based, as in the paper);
    values are in ``unit`` (kg, kg·m, kg·m², … by the joints involved,
    :func:`~zonetraj.zones.elements.element_unit`).
    """

    name: str
    matrix: str
    index: tuple[int, int]
    unit: str
    depends_on: tuple[int, ...]
    constant: bool

    def at_bounds(self, point: np.ndarray, bounds: np.ndarray) -> dict[int, str]:
        """Which joints of ``point`` (n,) sit at a bound of ``bounds`` (n, 2): {joint: "lower" |
        "upper"} — none for an interior point, one for a face, … all of the element's joints for
        a corner of its box."""
        width = bounds[:, 1] - bounds[:, 0]
        out = {}
        for s in self.depends_on:
            if abs(point[s] - bounds[s, 0]) <= _AT_BOUND * width[s]:
                out[s] = "lower"
            elif abs(point[s] - bounds[s, 1]) <= _AT_BOUND * width[s]:
                out[s] = "upper"
        return out

    def extremal_set(self, which: str, zone_joints: list[int]) -> dict:
        """What the set where ``which`` ("min", "max", "abs_min", "abs_max") is attained looks like
        in the zone's joint space: its ``dimension`` and ``kind`` (point, points, line, curve,
        plane, surface, …) and how many sample ``points`` are listed. Free joints (the zone's
        joints this element does not depend on) add straight dimensions; a zero level set adds
        len(depends_on) − 1 curved ones."""
        points = getattr(self, {"min": "argmin_points", "max": "argmax_points", "abs_min": "abs_argmin_points",
                                "abs_max": "abs_argmax_points"}[which])
        free = len(set(zone_joints) - set(self.depends_on))
        curved = len(self.depends_on) - 1 if which == "abs_min" and self.abs_min_on_zero_set else 0
        dimension = free + curved
        if dimension == 0:
            kind = "point" if len(points) == 1 else "points"
        elif dimension <= 2:
            kind = ("line", "plane")[dimension - 1] if curved == 0 else ("curve", "surface")[dimension - 1]
        else:
            kind = f"{dimension}-dimensional set"
        return {"dimension": dimension, "kind": kind, "points": len(points)}

    @classmethod
    def of(cls, element: Element, unit: str, extrema: ElementExtrema) -> ElementReport:
        return cls(**vars(extrema), name=element.name, matrix=element.matrix, index=element.index, unit=unit,
                   depends_on=element.depends_on, constant=element.constant)


@dataclass
class ZoneAnalysis:
    """The result of :func:`~zonetraj.zones.analysis.analyze`: the model, its elements with their
    extrema, the zone and what it was built on (``selection``, a sentence), and the inertia
    measures when they were asked for (else None)."""

    robot_name: str
    model_path: str
    robot_hash: str
    joints: list[dict]
    grid: int
    elements: list[ElementReport]
    zone: Zone
    selection: str = ""
    measures: InertiaMeasures | None = None

    def element(self, name: str) -> ElementReport:
        """The report of element ``name`` (InputError listing the names otherwise)."""
        return find_element(self.elements, name)

    @property
    def bounds(self) -> np.ndarray:
        """(n, 2) the workspace box, rad or m."""
        return np.array([j["range"] for j in self.joints], dtype=float)

    def summary(self) -> str:
        """The extrema table and the zone's fraction of the workspace, as text."""
        lines = [f"{'element':<8}{'unit':<7}{'min':>11}{'max':>11}{'min|e|':>11}{'max|e|':>11}  depends on"]
        for e in self.elements:
            joints = ", ".join(self.joints[s]["name"] for s in e.depends_on) or "(constant)"
            values = "".join(f"{v:>11.5g}" for v in (e.min, e.max, e.abs_min, e.abs_max))
            lines.append(f"{e.name:<8}{e.unit:<7}{values}  {joints}")
        if self.measures is not None:
            lines.append(self.measures.summary())
        zone = self.zone
        lines.append(f"zone: {zone.combine}, alpha = {zone.alpha:.4g}: {100 * zone.fraction:.2f}% of the workspace "
                     f"(joints {', '.join(self.joints[s]['name'] for s in zone.joints)})")
        if self.selection:
            lines.append(f"zone terms: {self.selection}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """The JSON-ready form (docs/zones.md describes it)."""
        return {"format": FORMAT,
                "model": {"name": self.robot_name, "path": self.model_path, "sha256": self.robot_hash},
                "joints": self.joints, "grid": self.grid,
                "elements": [_element_to_dict(e, self.bounds, [j["name"] for j in self.joints], self.zone.joints)
                             for e in self.elements],
                "zone": _zone_to_dict(self.zone), "selection": self.selection,
                "measures": None if self.measures is None else _measures_to_dict(self.measures)}

    def to_json(self, path: str | Path) -> None:
        """Write zone.json atomically."""
        write_atomically(Path(path), json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n")

    @classmethod
    def from_dict(cls, data: dict) -> ZoneAnalysis:
        """Inverse of :meth:`to_dict`; InputError saying what is missing or malformed."""
        if not isinstance(data, dict):
            raise InputError(f"holds a JSON {type(data).__name__}, not the object of a zone file")
        if data.get("format") != FORMAT:
            raise InputError(f"is not a zone file of format {FORMAT!r} (found {data.get('format')!r})")
        try:
            n = len(data["joints"])
            return cls(robot_name=data["model"]["name"], model_path=data["model"]["path"],
                       robot_hash=data["model"]["sha256"], joints=data["joints"], grid=data["grid"],
                       elements=[_element_from_dict(e, n) for e in data["elements"]],
                       zone=_zone_from_dict(data["zone"], n), selection=data.get("selection", ""),
                       measures=_measures_from_dict(data["measures"]) if data.get("measures") else None)
        except KeyError as exc:
            raise InputError(f"has no key {exc.args[0]!r}") from None
        except (TypeError, ValueError, IndexError, AttributeError) as exc:
            raise InputError(f"has a malformed value ({' '.join(str(exc).split())[:120]})") from None


# --- JSON ----------------------------------------------------------------------------------------

def _list(points: np.ndarray) -> list:
    """Array → nested lists with NaN as None (JSON null: any value)."""
    if not np.size(points):
        return np.asarray(points).tolist()
    return np.where(np.isnan(points), np.array(None), points).tolist()


def _array(data: list, n: int | None = None) -> np.ndarray:
    out = np.array(data if data else np.empty((0, n or 0)), dtype=float)  # None → nan
    return out


def _element_to_dict(e: ElementReport, bounds: np.ndarray, names: list[str], zone_joints: list[int]) -> dict:
    def where(point: np.ndarray) -> dict[str, str]:
        return {names[s]: side for s, side in e.at_bounds(point, bounds).items()}
    sets = {} if e.constant else {w: e.extremal_set(w, zone_joints) for w in ("min", "max", "abs_min", "abs_max")}
    return {"name": e.name, "matrix": e.matrix, "index": list(e.index), "unit": e.unit,
            "depends_on": list(e.depends_on),
            "constant": e.constant, "min": e.min, "max": e.max, "abs_min": e.abs_min, "abs_max": e.abs_max,
            "argmin": _list(e.argmin), "argmax": _list(e.argmax),
            "argmin_at_bounds": where(e.argmin), "argmax_at_bounds": where(e.argmax),
            "argmin_points": _list(e.argmin_points), "argmax_points": _list(e.argmax_points),
            "abs_argmin_points": _list(e.abs_argmin_points), "abs_argmax_points": _list(e.abs_argmax_points),
            "abs_min_on_zero_set": e.abs_min_on_zero_set, "extremal_sets": sets,
            "stationary_points": [{"q": _list(p.q), "value": p.value, "kind": p.kind,
                                   "hessian_eigenvalues": p.hessian_eigenvalues.tolist()}
                                  for p in e.stationary_points],
            "failed_starts": e.failed_starts}


def _element_from_dict(d: dict, n: int) -> ElementReport:
    stationary = [StationaryPoint(_array(p["q"]), p["value"], p["kind"], _array(p["hessian_eigenvalues"]))
                  for p in d["stationary_points"]]
    scalars = {k: d[k] for k in ("name", "matrix", "unit", "constant", "min", "max", "abs_min", "abs_max",
                                 "abs_min_on_zero_set", "failed_starts")}
    return ElementReport(**scalars, argmin_points=_array(d["argmin_points"], n),
                         argmax_points=_array(d["argmax_points"], n),
                         abs_argmin_points=_array(d["abs_argmin_points"], n),
                         abs_argmax_points=_array(d["abs_argmax_points"], n), index=tuple(d["index"]),
                         depends_on=tuple(d["depends_on"]), stationary_points=stationary)


def _measures_to_dict(inertia: InertiaMeasures) -> dict:
    return {"tool": inertia.tool, "rank": inertia.rank,
            "measures": [{"name": m.name, "unit": m.unit, "better": m.better, "min": m.min, "max": m.max,
                          "argmin": m.argmin.tolist(), "argmax": m.argmax.tolist(),
                          "percentiles": m.percentiles.tolist()} for m in inertia.measures]}


def _measures_from_dict(d: dict) -> InertiaMeasures:
    return InertiaMeasures(d["tool"], d["rank"], [
        MeasureExtremes(m["name"], m["unit"], m["better"], m["min"], m["max"], _array(m["argmin"]),
                        _array(m["argmax"]), _array(m["percentiles"])) for m in d["measures"]])


def _zone_to_dict(zone: Zone) -> dict:
    out: dict[str, Any] = {"alpha": zone.alpha, "combine": zone.combine, "complement": zone.complement,
                           "joints": zone.joints, "fraction": zone.fraction, "sharpness": zone.smooth.sharpness,
                           "smoothing": zone.smooth.modulus, "band": zone.band,
                           "terms": [dataclasses.asdict(t) for t in zone.terms]}
    held = zone.measured_on
    if isinstance(held, ZoneGrid):
        out["representation"] = "grid"
        out["axes"] = [a.tolist() for a in held.axes]
        out["mask"] = held.mask.astype(int).tolist()
    else:
        out["representation"] = "samples"
        out["samples"] = {"points": held.points.tolist(), "inside": held.inside.astype(int).tolist()}
    out["elements_function"] = zone.elements_function.serialize()
    return out


def _zone_from_dict(d: dict, n: int) -> Zone:
    joints = d["joints"]
    if not (isinstance(joints, list) and all(isinstance(j, int) and 0 <= j < n for j in joints)):
        raise InputError(f"has zone joints {joints!r} that are not joint indices of an arm of {n} joints")
    if d["combine"] not in COMBINATIONS or not 0 < float(d["alpha"]) <= 1:
        raise InputError(f"has a zone combine {d['combine']!r} or alpha {d['alpha']!r} that no zone has "
                         f"({', '.join(COMBINATIONS)}; alpha in (0, 1])")
    measured: ZoneGrid | ZoneSamples
    if d["representation"] == "grid":
        measured = grid = ZoneGrid([np.array(a, dtype=float) for a in d["axes"]], np.array(d["mask"], dtype=bool))
        shape = tuple(len(a) for a in grid.axes)
        if len(grid.axes) != len(joints) or grid.mask.shape != shape:
            raise InputError(f"has a zone mask of shape {grid.mask.shape} where its {len(grid.axes)} axes (of "
                             f"{len(joints)} zone joints) give {shape}")
    elif d["representation"] == "samples":
        measured = samples = ZoneSamples(np.array(d["samples"]["points"], dtype=float),
                                         np.array(d["samples"]["inside"], bool))
        if samples.points.shape != (len(samples.inside), len(joints)) or samples.inside.ndim != 1:
            raise InputError(f"has zone samples with points of shape {samples.points.shape} and inside of shape "
                             f"{samples.inside.shape}: expected (N, {len(joints)}) and (N,)")
    else:
        raise InputError(f"has a zone representation {d['representation']!r}, neither 'grid' nor 'samples'")
    terms = [ZoneTerm(**t) for t in d["terms"]]
    try:
        function = ca.Function.deserialize(d["elements_function"])
    except RuntimeError:
        raise InputError("has a zone elements_function that is not a serialized CasADi Function") from None
    if function.n_in() != 1 or function.size_in(0) != (n, 1) or function.numel_out(0) != len(terms):
        raise InputError(f"has a zone elements_function that does not map {n} joint values to the {len(terms)} terms")
    smooth = Smoothing(d.get("sharpness", DEFAULT_SHARPNESS), d.get("smoothing", DEFAULT_SMOOTHING))
    return Zone(alpha=float(d["alpha"]), combine=d["combine"], joints=joints, terms=terms, elements_function=function,
                measured=measured, smooth=smooth, complement=bool(d.get("complement", False)))


def load_zone_analysis(path: str | Path) -> ZoneAnalysis:
    """Read a zone.json written by :meth:`ZoneAnalysis.to_json`.

    Raises:
        InputError: the file cannot be read, is not UTF-8 JSON, or is not a whole zone file
            (the message names the file and what is wrong).
    """
    path = check_path(path)
    again = "write it again with `zonetraj analyze MODEL --out DIR`"
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except OSError as exc:
        raise InputError(f"cannot read zone file {path}: {exc.strerror}; run `zonetraj analyze MODEL --out DIR` "
                         "first") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"zone file {path} is not UTF-8 text (byte {exc.start}): {again}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"zone file {path} is not valid JSON (line {exc.lineno}: {exc.msg}): {again}") from None
    try:
        return ZoneAnalysis.from_dict(data)
    except InputError as exc:
        raise InputError(f"zone file {path} {exc}: {again}") from None


def load_zone(path: str | Path) -> Zone:
    """The :class:`Zone` of a zone.json (see :func:`load_zone_analysis` for the whole analysis)."""
    return load_zone_analysis(path).zone
