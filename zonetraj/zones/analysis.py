"""Zone analysis: the elements' extrema and moduli, and the zone they mark (docs/zones.md).

``analyze(robot)`` lists the nonzero elements of M, S, K, finds the extrema of each and of its
modulus over the workspace box (:mod:`zonetraj.zones.extrema`), and builds the :class:`Zone`
from the moduli ranges (:mod:`zonetraj.zones.zone`) — or, with ``measures``, from classical inertia
measures (:mod:`zonetraj.zones.measures`); the result is a
:class:`~zonetraj.zones.results.ZoneAnalysis`.

Which elements make the default zone: the paper's union of every varying element at α = 0.1
where it is selective (rpr3: 40 % of the box); where it covers more than ``SELECTIVE_SHARE`` of the
box — on long arms the union of 100–200 elements' near-minimum regions covers 96–100 % — the mean
normalized modulus (``score``) of M's varying diagonal elements, at the level that leaves
``AUTO_SHARE`` of the box inside. Measured on UR5 and the Panda (docs/zones.md, "Long arms"): of
the candidates, that score ranked equal-length straight motions by their energy best.
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal, get_args

import casadi as ca
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, ModelError
from zonetraj.model.kinematics import point_function
from zonetraj.model.robot import Robot
from zonetraj.zones._derivatives import ElementDerivatives
from zonetraj.zones.elements import Element, element_unit, list_elements
from zonetraj.zones.extrema import constant_extrema, element_extrema, sobol
from zonetraj.zones.measures import InertiaMeasures, check_zone_measures, inertia_measures, measure_badness
from zonetraj.zones.results import ElementReport, ZoneAnalysis
from zonetraj.zones.zone import COMBINATIONS, Combination, Zone, ZoneGrid, ZoneSamples, ZoneTerm

DEFAULT_ALPHA = 0.1
DEFAULT_COMBINE: Combination = "union"
DEFAULT_GRID = 101
# A dense mask is kept while grid**d stays below this; beyond it, a Sobol sample of SAMPLES points.
MAX_GRID_POINTS = 4_000_000
SAMPLES_LOG2 = 15
Selection = Literal["auto", "all", "diagonal"]
SELECTIONS: tuple[Selection, ...] = get_args(Selection)
SELECTIVE_SHARE = 0.6  # a zone covering more of the box hardly constrains a path: warned about
AUTO_SHARE = 0.3  # the share of the box the automatic choice leaves inside on long arms

Progress = Callable[[str], None]
_log = logging.getLogger(__name__)


def _check_level(alpha: float | None, share: float | None) -> None:
    if alpha is not None and share is not None:
        raise InputError("give the zone's level (alpha) or its share of the workspace (share), not both")
    if alpha is not None and not (isinstance(alpha, (int, float)) and math.isfinite(alpha) and 0 < alpha <= 1):
        raise InputError(f"alpha = {alpha} is outside (0, 1]: give a level such as {DEFAULT_ALPHA} "
                         "(the fraction of each element's modulus range counted as near its minimum)")
    if share is not None and not (isinstance(share, (int, float)) and math.isfinite(share) and 0 < share < 1):
        raise InputError(f"share = {share} is outside (0, 1): give the fraction of the workspace the zone "
                         f"should cover, such as {AUTO_SHARE}")


@dataclass(frozen=True)
class ZoneOptions:
    """What :func:`analyze` builds the zone on; checked on construction (InputError).

    Attributes:
        alpha: the zone's level in (0, 1] (docs/zones.md); default 0.1, or from ``share``.
        share: the zone's share of the workspace in (0, 1), instead of ``alpha``.
        combine: ``"union"`` (default, the paper's Fig. 13), ``"intersection"`` or ``"score"``.
        elements: which elements make the zone: ``"all"`` varying ones (the paper), M's varying
            ``"diagonal"``, or ``"auto"`` (default): the paper's zone where it covers at most
            ``SELECTIVE_SHARE`` of the box, else the score of M's diagonal for an ``AUTO_SHARE`` share
            (the module docstring says why). ``auto`` with alpha, share, combine or weights given
            is ``all``.
        measures: build the zone on these inertia measures (:data:`~zonetraj.zones.measures.ZONE_MEASURES`)
            instead of the elements; implies ``report_measures``.
        weights: per-term weights for ``"score"`` (default: all 1; terms left out weigh 0).
        grid: points per zone joint of the mask (≥ 3); long arms get a sample set instead.
        report_measures: also report the inertia measures over the workspace (``measures`` of the result).
        tool: the site or body the tool measures use (default: the site ``tool``, else the last link).
    """

    alpha: float | None = None
    share: float | None = None
    combine: Combination | None = None
    elements: Selection = "auto"
    measures: Sequence[str] = ()
    weights: Mapping[str, float] | None = None
    grid: int = DEFAULT_GRID
    report_measures: bool = False
    tool: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "measures", tuple(self.measures))
        if self.elements not in SELECTIONS:
            raise InputError(f"unknown element selection {self.elements!r}: use one of {', '.join(SELECTIONS)}")
        check_zone_measures(list(self.measures))
        if self.measures and self.elements != "auto":
            raise InputError(f"the zone is built on the measures {', '.join(self.measures)} or on elements, not "
                             f"both: drop elements={self.elements!r} (--elements {self.elements})")
        _check_level(self.alpha, self.share)
        if self.combination not in COMBINATIONS:
            raise InputError(f"unknown combination {self.combine!r}: use one of {', '.join(COMBINATIONS)}")
        if not isinstance(self.grid, (int, np.integer)) or self.grid < 3:
            raise InputError(f"grid = {self.grid} is too coarse: give an integer of at least 3 points per joint "
                             f"(default {DEFAULT_GRID})")
        if self.weights is None:
            return
        if self.combination != "score":
            raise InputError(f"weights apply to the 'score' combination only, not {self.combination!r}: drop them "
                             "or use score")
        values = np.array(list(self.weights.values()), dtype=float)
        if not np.all(np.isfinite(values)) or (values < 0).any() or values.sum() == 0:
            raise InputError("weights must be finite, non-negative and not all zero")

    @property
    def combination(self) -> Combination:
        """``combine``, or the default union."""
        return self.combine or DEFAULT_COMBINE

    @property
    def level(self) -> float | None:
        """``alpha``; the default level when neither it nor ``share`` is given."""
        return DEFAULT_ALPHA if self.alpha is None and self.share is None else self.alpha

    @property
    def automatic(self) -> bool:
        """Whether the automatic choice applies: ``auto`` elements and no level, share, combination or weights."""
        given = (self.alpha, self.share, self.combine, self.weights)
        return self.elements == "auto" and all(value is None for value in given)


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


def zone_on(robot: Robot, function: ca.Function, terms: list[ZoneTerm], alpha: float | None, combine: Combination,
            grid: int, share: float | None = None) -> Zone:
    """The zone of the terms that ``function`` (q (n, 1) → (m, 1)) evaluates, measured on a grid or a
    sample over the joints it depends on; at level ``alpha``, or at the level that leaves ``share``
    of the grid or sample inside (the share's quantile of the combined score).

    Raises InputError when no grid point or sample lies inside, suggesting a larger α, or when
    neither or both of ``alpha`` and ``share`` are given.
    """
    if (alpha is None) == (share is None):
        raise InputError(f"give the zone's level (alpha) or its share, one of them, not {alpha=} and {share=}")
    joints = sorted(set(function.jac_sparsity(0, 0).get_col()))  # structural: the elements are folded
    zone = Zone(alpha=1.0 if alpha is None else alpha, combine=combine, joints=joints, terms=terms,
                elements_function=function)
    q, zone_grid, local = _zone_points(robot, joints, grid)
    score = np.asarray(zone.score(q))
    if share is not None:
        # The smallest level with at least ``share`` of the points at or below it (> 0: a level of 0
        # would hold only the exact minima).
        zone.alpha = max(float(np.quantile(score, share, method="inverted_cdf")), np.finfo(float).tiny)
    inside = score <= zone.alpha
    if not inside.any():
        smallest = float(score.min())
        other = "" if combine == "union" else ", or --combine union"
        raise InputError(f"the zone is empty: with combine={combine!r} the smallest combined normalized modulus "
                         f"is {smallest:.3g} > alpha = {zone.alpha:g}; use --alpha {math.ceil(smallest * 100) / 100:g} "
                         f"or larger{other}")
    if zone_grid is not None:
        zone_grid.mask = inside.reshape(zone_grid.mask.shape)
        zone.measured = zone_grid
    else:
        zone.measured = ZoneSamples(local, inside)
    return zone


def _weight(weights: Mapping[str, float] | None, name: str) -> float:
    """A term's weight in the score: 1 without weights, else as given (0 when left out)."""
    return 1.0 if weights is None else weights.get(name, 0.0)


def build_zone(robot: Robot, elements: list[Element], reports: list[ElementReport], alpha: float | None,
               combine: Combination, grid: int, weights: Mapping[str, float] | None = None,
               share: float | None = None) -> Zone:
    """The zone of the varying elements (nonempty, with their reports) at level ``alpha`` or for a
    ``share`` of the workspace (:func:`zone_on`)."""
    terms = [ZoneTerm(r.name, r.abs_min, r.abs_max, _weight(weights, r.name)) for r in reports]
    function = ca.Function("zt_zone_elements", [robot.dynamics.q], [ca.vertcat(*[e.expr for e in elements])])
    return zone_on(robot, function, terms, alpha, combine, grid, share)


def _diagonal(elements: list[Element]) -> list[Element]:
    return [e for e in elements if e.matrix == "M" and e.index[0] == e.index[1]]


def _element_zone(robot: Robot, options: ZoneOptions, elements: list[Element], reports: dict[str, ElementReport],
                  say: Progress) -> tuple[Zone, str]:
    """The zone of ``elements`` and the sentence saying what it is built on (or why it was replaced):
    with ``options.automatic``, the score of M's diagonal for an AUTO_SHARE share instead when the
    elements' zone covers more than SELECTIVE_SHARE of the box (the module docstring says why)."""
    label = "M's varying diagonal elements" if options.elements == "diagonal" else "every varying element"
    say(f"zone: {options.combination} of {len(elements)} elements")
    zone = build_zone(robot, elements, [reports[e.name] for e in elements], options.level, options.combination,
                      options.grid, options.weights, options.share)
    diagonal = _diagonal(elements)
    if not (options.automatic and zone.fraction > SELECTIVE_SHARE and diagonal):
        return zone, label
    say(f"the paper's zone covers {100 * zone.fraction:.1f}% of the workspace: the score of M's diagonal instead")
    selection = (f"automatic: the paper's union of every varying element at alpha = {DEFAULT_ALPHA:g} covers "
                 f"{100 * zone.fraction:.1f}% (> {100 * SELECTIVE_SHARE:.0f}%), so M's {len(diagonal)} varying "
                 f"diagonal elements' mean score at the level for a {100 * AUTO_SHARE:.0f}% share")
    return build_zone(robot, diagonal, [reports[e.name] for e in diagonal], None, "score", options.grid,
                      share=AUTO_SHARE), selection


def _check(robot: Robot, options: ZoneOptions) -> tuple[list[Element], list[Element], list[Element]]:
    """The checks of ``options`` against ``robot``; (every element, the varying ones, those the zone is on)."""
    checks.instance(robot, Robot, "robot", "load one with zonetraj.load_robot(path_or_name)")
    checks.instance(options, ZoneOptions, "options", "make them with zonetraj.ZoneOptions(…)")
    listed = list_elements(robot.dynamics)
    varying = [e for e in listed if not e.constant]
    chosen = _diagonal(varying) if options.elements == "diagonal" else varying
    if options.elements == "diagonal" and not chosen and varying:
        raise InputError(f"no diagonal element of {robot.name}'s M varies with q: use --elements all")
    if options.tool is not None:
        point_function(robot, options.tool)  # an unknown name fails here, listing the sites and bodies
    names = list(options.measures) or [e.name for e in chosen]
    unknown = sorted(set(options.weights or ()) - set(names))
    if unknown:
        raise InputError(f"weights name unknown terms {', '.join(unknown)}: the zone's terms are "
                         f"{', '.join(names)}")
    if not varying:
        raise ModelError(f"no element of {robot.name}'s M, S, K varies with q: the zone is undefined "
                         "(every configuration is dynamically the same)")
    return listed, varying, chosen


def _element_reports(robot: Robot, listed: list[Element], varying: list[Element], say: Progress) -> list[ElementReport]:
    """Each listed element's extrema and those of its modulus over the workspace box, in order."""
    dynamics = robot.dynamics
    say(f"compiling the derivatives of {len(varying)} elements")
    derivatives = ElementDerivatives(dynamics, varying)
    reports: list[ElementReport] = []
    for element in listed:
        unit = element_unit(element, dynamics)
        if element.constant:
            reports.append(ElementReport.of(element, unit, constant_extrema(float(ca.evalf(element.expr)), robot.n)))
            continue
        i = varying.index(element)
        say(f"extrema of {element.name} ({i + 1}/{len(varying)}, joints "
            f"{', '.join(robot.joint_names[s] for s in element.depends_on)})")
        found = element_extrema(functools.partial(derivatives.evaluate, i), robot.bounds, element.depends_on)
        reports.append(ElementReport.of(element, unit, found))
    return reports


def _solve(robot: Robot, options: ZoneOptions, chosen: list[Element], reports: list[ElementReport],
           say: Progress) -> tuple[Zone, str, InertiaMeasures | None]:
    """The zone on the measures or the ``chosen`` elements, what it is built on, and the measures if asked."""

    def measured() -> InertiaMeasures:
        say("inertia measures over the workspace")
        return inertia_measures(robot, options.tool)

    if not options.measures:
        reported = measured() if options.report_measures else None
        zone, selection = _element_zone(robot, options, chosen, {r.name: r for r in reports}, say)
        return zone, selection, reported
    inertia = measured()
    measures, combination = list(options.measures), options.combination
    function, ranges = measure_badness(robot, inertia, measures)
    terms = [ZoneTerm(name, low, high, _weight(options.weights, name)) for name, low, high in ranges]
    say(f"zone on the measures {', '.join(measures)}: {combination}")
    zone = zone_on(robot, function, terms, options.level, combination, options.grid, options.share)
    return zone, f"the inertia measures {', '.join(measures)} ({combination})", inertia


def analyze(robot: Robot, options: ZoneOptions | None = None, *, progress: Progress | None = None,
            **settings: Any) -> ZoneAnalysis:
    """Extrema of the nonzero elements of M, S, K over the workspace box and the zone they mark.

    Args:
        robot: the arm; its joint ranges are the workspace box.
        options: what the zone is built on (:class:`ZoneOptions`; default: its defaults).
        progress: called with a short line per step (the CLI prints them on stderr).
        settings: :class:`ZoneOptions` fields replacing those of ``options``, a shortcut such as
            ``analyze(robot, grid=41)``.

    Raises:
        InputError: bad alpha / share / combine / grid / weights / elements / measures / tool, or an
            empty zone.
        ModelError: no element varies with q (a single joint about the vertical, say).
    """
    options = replace(options or ZoneOptions(), **settings) if settings else options or ZoneOptions()
    say = progress or (lambda _message: None)
    listed, varying, chosen = _check(robot, options)
    reports = _element_reports(robot, listed, varying, say)
    zone, selection, inertia = _solve(robot, options, chosen, reports, say)
    if zone.fraction > SELECTIVE_SHARE:
        _log.warning("the zone covers %.1f%% of the workspace (more than %.0f%%), so it will hardly constrain a path; "
                     "make it smaller with --share (e.g. --share %g), --alpha, --elements diagonal or "
                     "--combine score", 100 * zone.fraction, 100 * SELECTIVE_SHARE, AUTO_SHARE)
    joints = [{"name": j.name, "type": j.type, "range": list(j.range)} for j in robot.joints]
    return ZoneAnalysis(robot.name, str(Path(robot.path).resolve()), robot.model_hash, joints, options.grid, reports,
                        zone, selection=selection, measures=inertia)
