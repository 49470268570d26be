"""Zone analysis: the elements' extrema and moduli, and the zone they mark (docs/zones.md).

``analyze(robot)`` lists the nonzero elements of M, S, K, finds the extrema of each and of its
modulus over the workspace box (:mod:`zonetraj.extrema`), and builds the :class:`Zone` from the
moduli ranges (:mod:`zonetraj.zone_model`). ``ZoneAnalysis.to_json`` writes all of it to
``zone.json``; ``load_zone_analysis`` / ``load_zone`` read it back.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from zonetraj.arms import write_atomically
from zonetraj.element_derivatives import ElementDerivatives
from zonetraj.elements import Element, element_unit, find_element, list_elements
from zonetraj.errors import InputError, ModelError
from zonetraj.extrema import ElementExtrema, StationaryPoint, constant_extrema, element_extrema, sobol
from zonetraj.robot import Robot
from zonetraj.zone_model import (COMBINATIONS, DEFAULT_SHARPNESS, DEFAULT_SMOOTHING, Zone, ZoneGrid, ZoneSamples,
                                 ZoneTerm)

__all__ = ["COMBINATIONS", "DEFAULT_ALPHA", "DEFAULT_COMBINE", "ElementReport", "Zone", "ZoneAnalysis", "ZoneGrid",
           "ZoneSamples", "ZoneTerm", "analyze", "load_zone", "load_zone_analysis"]

DEFAULT_ALPHA = 0.1
DEFAULT_COMBINE = "union"
DEFAULT_GRID = 101
FORMAT = "zonetraj.zone/1"
# A dense mask is kept while grid**d stays below this; beyond it, a Sobol sample of SAMPLES points.
MAX_GRID_POINTS = 4_000_000
SAMPLES_LOG2 = 15
_AT_BOUND = 1e-9  # a coordinate this close to a bound (relative to the range) is on it

Progress = Callable[[str], None]


@dataclass(kw_only=True)
class ElementReport(ElementExtrema):
    """One nonzero element and its extrema over the workspace box (see :class:`ElementExtrema`).

    ``index`` is 0-based (row, column) in ``matrix`` (the ``name`` is 1-based, as in the paper);
    values are in ``unit`` (kg, kg·m, kg·m², … by the joints involved,
    :func:`~zonetraj.elements.element_unit`).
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
    """The result of :func:`analyze`: the model, its elements with their extrema, and the zone."""

    robot_name: str
    model_path: str
    robot_hash: str
    joints: list[dict]
    grid: int
    elements: list[ElementReport]
    zone: Zone

    def element(self, name: str) -> ElementReport:
        """The report of element ``name`` (KeyError listing the names otherwise)."""
        return find_element(self.elements, name)

    @property
    def bounds(self) -> np.ndarray:
        """(n, 2) the workspace box, rad or m."""
        return np.array([j["range"] for j in self.joints], dtype=float)

    def to_dict(self) -> dict:
        """The JSON-ready form (docs/zones.md describes it)."""
        return {"format": FORMAT,
                "model": {"name": self.robot_name, "path": self.model_path, "sha256": self.robot_hash},
                "joints": self.joints, "grid": self.grid,
                "elements": [_element_to_dict(e, self.bounds, [j["name"] for j in self.joints], self.zone.joints)
                             for e in self.elements],
                "zone": _zone_to_dict(self.zone)}

    def to_json(self, path: str | Path) -> None:
        """Write zone.json atomically."""
        write_atomically(Path(path), json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n")

    @classmethod
    def from_dict(cls, data: dict) -> ZoneAnalysis:
        if data.get("format") != FORMAT:
            raise InputError(f"not a zone file of format {FORMAT!r} (found {data.get('format')!r}): "
                             "write it again with `zonetraj analyze`")
        n = len(data["joints"])
        return cls(robot_name=data["model"]["name"], model_path=data["model"]["path"],
                   robot_hash=data["model"]["sha256"], joints=data["joints"], grid=data["grid"],
                   elements=[_element_from_dict(e, n) for e in data["elements"]],
                   zone=_zone_from_dict(data["zone"], n))


# --- analysis ----------------------------------------------------------------------------------

def _validate(alpha: float, combine: str, grid: int, weights: dict[str, float] | None, names: list[str]) -> None:
    if not (isinstance(alpha, (int, float)) and math.isfinite(alpha) and 0 < alpha <= 1):
        raise InputError(f"alpha = {alpha} is outside (0, 1]: give a level such as {DEFAULT_ALPHA} "
                         "(the fraction of each element's modulus range counted as near its minimum)")
    if combine not in COMBINATIONS:
        raise InputError(f"unknown combination {combine!r}: use one of {', '.join(COMBINATIONS)}")
    if not isinstance(grid, (int, np.integer)) or grid < 3:
        raise InputError(f"grid = {grid} is too coarse: give an integer of at least 3 points per joint "
                         f"(default {DEFAULT_GRID})")
    if weights is None:
        return
    if combine != "score":
        raise InputError(f"weights apply to the 'score' combination only, not {combine!r}: drop them or use score")
    unknown = sorted(set(weights) - set(names))
    if unknown:
        raise InputError(f"weights name unknown elements {', '.join(unknown)}: the varying elements are "
                         f"{', '.join(names)}")
    values = np.array(list(weights.values()), dtype=float)
    if not np.all(np.isfinite(values)) or (values < 0).any() or values.sum() == 0:
        raise InputError("weights must be finite, non-negative and not all zero")


def _zone_points(robot: Robot, joints: list[int], grid: int) -> tuple[np.ndarray, ZoneGrid | None, np.ndarray]:
    """(full configurations (N, n), the grid or None, the zone-joint coordinates (N, d))."""
    bounds = robot.bounds[joints]
    if grid ** len(joints) <= MAX_GRID_POINTS:
        zone_grid = ZoneGrid([np.linspace(lo, hi, grid) for lo, hi in bounds], np.zeros((grid,) * len(joints), bool))
        local = zone_grid.points()
    else:
        zone_grid = None
        local = bounds[:, 0] + sobol(len(joints), SAMPLES_LOG2) * (bounds[:, 1] - bounds[:, 0])
    q = np.tile(robot.bounds.mean(axis=1), (len(local), 1))
    q[:, joints] = local
    return q, zone_grid, local


def build_zone(robot: Robot, elements: list[Element], reports: list[ElementReport], alpha: float, combine: str,
               grid: int, weights: dict[str, float] | None = None) -> Zone:
    """The zone of the varying elements (nonempty, with their reports), measured on a grid or a sample.

    Raises InputError when no grid point or sample lies inside, suggesting a larger α.
    """
    joints = sorted({s for e in elements for s in e.depends_on})
    terms = [ZoneTerm(r.name, r.abs_min, r.abs_max, (weights or {}).get(r.name, 1.0 if weights is None else 0.0))
             for r in reports]
    function = ca.Function("zt_zone_elements", [robot.dynamics.q], [ca.vertcat(*[e.expr for e in elements])])
    zone = Zone(alpha=alpha, combine=combine, joints=joints, fraction=0.0, terms=terms, n=robot.n,
                elements_function=function)
    q, zone_grid, local = _zone_points(robot, joints, grid)
    score = zone.score(q)
    inside = score <= alpha
    if not inside.any():
        smallest = float(score.min())
        other = "" if combine == "union" else ", or --combine union"
        raise InputError(f"the zone is empty: with combine={combine!r} the smallest combined normalized modulus "
                         f"is {smallest:.3g} > alpha = {alpha:g}; use --alpha {math.ceil(smallest * 100) / 100:g} "
                         f"or larger{other}")
    if zone_grid is not None:
        zone_grid.mask = inside.reshape(zone_grid.mask.shape)
        zone.grid = zone_grid
    else:
        zone.samples = ZoneSamples(local, inside)
    zone.fraction = float(inside.mean())
    return zone


def analyze(robot: Robot, alpha: float = DEFAULT_ALPHA, combine: str = DEFAULT_COMBINE, grid: int = DEFAULT_GRID,
            weights: dict[str, float] | None = None, progress: Progress | None = None) -> ZoneAnalysis:
    """Extrema of the nonzero elements of M, S, K over the workspace box and the zone they mark.

    Args:
        robot: the arm; its joint ranges are the workspace box.
        alpha: the zone's level in (0, 1] (docs/zones.md).
        combine: ``"union"`` (default, the paper's Fig. 13), ``"intersection"`` or ``"score"``.
        grid: points per zone joint of the mask (≥ 3); long arms get a sample set instead.
        weights: per-element weights for ``"score"`` (default: all 1; elements left out weigh 0).
        progress: called with a short line per step (the CLI prints them on stderr).

    Raises:
        InputError: bad alpha / combine / grid / weights, or an empty zone.
        ModelError: no element varies with q (a single joint about the vertical, say).
    """
    say = progress or (lambda _message: None)
    dynamics = robot.dynamics
    elements = list_elements(dynamics)
    varying = [e for e in elements if not e.constant]
    _validate(alpha, combine, grid, weights, [e.name for e in varying])
    if not varying:
        raise ModelError(f"no element of {robot.name}'s M, S, K varies with q: the zone is undefined "
                         "(every configuration is dynamically the same)")
    say(f"compiling the derivatives of {len(varying)} elements")
    derivatives = ElementDerivatives(dynamics, varying)
    reports: list[ElementReport] = []
    for element in elements:
        unit = element_unit(element, dynamics)
        if element.constant:
            reports.append(ElementReport.of(element, unit, constant_extrema(float(ca.evalf(element.expr)), robot.n)))
            continue
        i = varying.index(element)
        say(f"extrema of {element.name} ({i + 1}/{len(varying)}, joints "
            f"{', '.join(robot.joint_names[s] for s in element.depends_on)})")
        found = element_extrema(lambda q, i=i: derivatives.evaluate(i, q), robot.bounds, element.depends_on)
        reports.append(ElementReport.of(element, unit, found))
    say(f"zone: {combine} at alpha = {alpha:g}")
    zone = build_zone(robot, varying, [r for r in reports if not r.constant], alpha, combine, grid, weights)
    joints = [{"name": j.name, "type": j.type, "range": list(j.range)} for j in robot.joints]
    return ZoneAnalysis(robot.name, str(Path(robot.path).resolve()), robot.model_hash, joints, grid, reports, zone)


# --- JSON ----------------------------------------------------------------------------------------

def _list(points: np.ndarray) -> list:
    """Array → nested lists with NaN as None (JSON null: any value)."""
    return np.where(np.isnan(points), None, points).tolist() if np.size(points) else np.asarray(points).tolist()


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
    points = {k: _array(d[k], n) for k in ("argmin_points", "argmax_points", "abs_argmin_points", "abs_argmax_points")}
    stationary = [StationaryPoint(_array(p["q"]), p["value"], p["kind"], _array(p["hessian_eigenvalues"]))
                  for p in d["stationary_points"]]
    scalars = {k: d[k] for k in ("name", "matrix", "unit", "constant", "min", "max", "abs_min", "abs_max",
                                 "abs_min_on_zero_set", "failed_starts")}
    return ElementReport(**scalars, **points, index=tuple(d["index"]), depends_on=tuple(d["depends_on"]),
                         stationary_points=stationary)


def _zone_to_dict(zone: Zone) -> dict:
    out = {"alpha": zone.alpha, "combine": zone.combine, "joints": zone.joints, "fraction": zone.fraction,
           "sharpness": zone.sharpness, "smoothing": zone.smoothing, "band": zone.band,
           "terms": [{"name": t.name, "abs_min": t.abs_min, "abs_max": t.abs_max, "weight": t.weight}
                     for t in zone.terms]}
    if zone.grid is not None:
        out["representation"] = "grid"
        out["axes"] = [a.tolist() for a in zone.grid.axes]
        out["mask"] = zone.grid.mask.astype(int).tolist()
    else:
        out["representation"] = "samples"
        out["samples"] = {"points": zone.samples.points.tolist(), "inside": zone.samples.inside.astype(int).tolist()}
    out["elements_function"] = zone.elements_function.serialize()
    return out


def _zone_from_dict(d: dict, n: int) -> Zone:
    grid = samples = None
    if d["representation"] == "grid":
        grid = ZoneGrid([np.array(a, dtype=float) for a in d["axes"]], np.array(d["mask"], dtype=bool))
    else:
        samples = ZoneSamples(np.array(d["samples"]["points"], dtype=float), np.array(d["samples"]["inside"], bool))
    return Zone(alpha=d["alpha"], combine=d["combine"], joints=d["joints"], fraction=d["fraction"],
                terms=[ZoneTerm(**t) for t in d["terms"]], n=n,
                elements_function=ca.Function.deserialize(d["elements_function"]), grid=grid, samples=samples,
                sharpness=d.get("sharpness", DEFAULT_SHARPNESS), smoothing=d.get("smoothing", DEFAULT_SMOOTHING))


def load_zone_analysis(path: str | Path) -> ZoneAnalysis:
    """Read a zone.json written by :meth:`ZoneAnalysis.to_json` (InputError if unreadable)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"cannot read zone file {path}: {exc}; run `zonetraj analyze MODEL --out DIR` first") from exc
    return ZoneAnalysis.from_dict(data)


def load_zone(path: str | Path) -> Zone:
    """The :class:`Zone` of a zone.json (see :func:`load_zone_analysis` for the whole analysis)."""
    return load_zone_analysis(path).zone
