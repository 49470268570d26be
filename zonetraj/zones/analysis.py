"""Zone analysis: the elements' extrema and moduli, and the zone they mark (docs/zones.md).

``analyze(robot)`` lists the nonzero elements of M, S, K, finds the extrema of each and of its
modulus over the workspace box (:mod:`zonetraj.zones.extrema`), and builds the :class:`Zone`
from the moduli ranges (:mod:`zonetraj.zones.zone`); the result is a
:class:`~zonetraj.zones.results.ZoneAnalysis`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import casadi as ca
import numpy as np

from zonetraj.errors import InputError, ModelError
from zonetraj.model.robot import Robot
from zonetraj.zones._derivatives import ElementDerivatives
from zonetraj.zones.elements import Element, element_unit, list_elements
from zonetraj.zones.extrema import constant_extrema, element_extrema, sobol
from zonetraj.zones.results import ElementReport, ZoneAnalysis
from zonetraj.zones.zone import COMBINATIONS, Combination, Zone, ZoneGrid, ZoneSamples, ZoneTerm

DEFAULT_ALPHA = 0.1
DEFAULT_COMBINE: Combination = "union"
DEFAULT_GRID = 101
# A dense mask is kept while grid**d stays below this; beyond it, a Sobol sample of SAMPLES points.
MAX_GRID_POINTS = 4_000_000
SAMPLES_LOG2 = 15

Progress = Callable[[str], None]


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


def build_zone(robot: Robot, elements: list[Element], reports: list[ElementReport], alpha: float, combine: Combination,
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
    inside = zone.contains(q)
    if not inside.any():
        smallest = float(zone.score(q).min())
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


def analyze(robot: Robot, alpha: float = DEFAULT_ALPHA, combine: Combination = DEFAULT_COMBINE,
            grid: int = DEFAULT_GRID, weights: dict[str, float] | None = None,
            progress: Progress | None = None) -> ZoneAnalysis:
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


