"""How a planning mode turns the zone into bounds on g(q(t)) along the motion.

The zone's g (:meth:`zonetraj.zones.Zone.g`) is ≤ 0 inside. At each time fraction f = t/T the
constraint is lower(f) ≤ g(q(t)) ≤ upper(f):

- ``inside``: upper = −margin, lower = −∞ — the whole motion stays in the zone. Its endpoints
  are placed by :func:`inside_endpoints`: every endpoint the zone contains is accepted; one in
  the boundary layer (contained, but g > −margin, so no motion from it can be certified inside)
  is moved to the nearest point with g ≤ −2·margin (by at most 5 % of each joint's range) and
  the move is noted.
- ``outside``: the motion is pushed through the complement of the zone. Start and goal may lie
  in the zone, so the complement cannot be required at the ends; instead g must rise out of
  the zone no slower than a linear ramp. With m = margin + the zone's band (g exceeds the exact
  score − α by up to ``band``, so only g ≥ band + margin guarantees being outside),
  φ = ``exit_fraction`` (0 < φ ≤ ½), gₛ = min(g(start), m), g_g = min(g(goal), m),
  rₛ(f) = max(0, 1 − f/φ) and r_g(f) = max(0, 1 − (1 − f)/φ):

      lower(f) = m + (gₛ − m)·rₛ(f) + (g_g − m)·r_g(f),   upper = +∞

  so for φT ≤ t ≤ (1 − φ)T the arm is to be outside the zone by at least ``margin``, and in the
  first and last φT only as deep in the zone as the ramp from its endpoint allows. A zone can
  separate start from goal (rpr3's zone holds the whole line q3 = 0, so every motion that
  changes the sign of q3 crosses it), so this bound is soft: the objective gains
  ρ·∫ max(0, lower(t) − g(q(t))) dt with ρ = ``outside_penalty`` (objective units per unit of g per s,
  default 1000). It is an exact penalty: wherever the bound can be met at a finite cost
  the optimum meets it, and the motion crosses the zone only where it must, as briefly and
  as shallowly as possible. ``Plan.zone_time_fraction`` reports how long it stayed inside.
- ``free`` and ``naive``: no zone constraint.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from zonetraj.errors import InputError, SolverError
from zonetraj.model.robot import Robot
from zonetraj.planning.options import ZONE_MODES, Mode, ZoneModeOptions
from zonetraj.zones.placement import project_into_zone
from zonetraj.zones.zone import Zone

EndpointPlace = Literal["inside", "boundary", "outside"]
# How far a boundary-layer endpoint may move, per joint, as a fraction of its range: the layer
# is thin (score within band + margin of α), so the certified point is near.
BOUNDARY_REACH = 0.05


def endpoint_place(zone: Zone, q: np.ndarray, margin: float) -> EndpointPlace:
    """Where an ``inside`` endpoint q (n,) lies: ``"inside"`` when g(q) ≤ −margin (usable as it
    is; g ≤ 0 implies ``zone.contains``), ``"boundary"`` when the zone contains q but
    g(q) > −margin (its score is within band + margin of α), ``"outside"`` when it does not."""
    if not zone.contains(q):
        return "outside"
    return "inside" if float(zone.g(q)) <= -margin else "boundary"


def inside_endpoints(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, options: ZoneModeOptions,
                     notes: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """The (start, goal) of an ``inside`` motion, each (n,), placed by :func:`endpoint_place`.

    ``"inside"`` endpoints are kept; ``"boundary"`` ones are moved to the nearest point with
    g ≤ −2·margin within BOUNDARY_REACH of each joint's range, and ``"outside"`` ones when
    ``options.project_endpoints`` to the nearest such point in the box
    (:func:`zonetraj.zones.project_into_zone`); each move is appended to ``notes``.

    Raises:
        InputError: an endpoint outside the zone (without ``project_endpoints``), a boundary
            endpoint with no such point near it, or endpoints in different connected parts.
    """
    margin = options.margin
    endpoints = {"start": np.asarray(start, dtype=float), "goal": np.asarray(goal, dtype=float)}
    places = {name: endpoint_place(zone, q, margin) for name, q in endpoints.items()}
    outside = {name: q for name, q in endpoints.items() if places[name] == "outside"}
    if outside and not options.project_endpoints:
        described = "; ".join(f"{name} {np.round(q, 6).tolist()}: g = {float(zone.g(q)):.4g}, "
                              f"{float(zone.distance_outside(q)):.4g} outside it" for name, q in outside.items())
        raise InputError(f"not inside the zone (score above alpha): {described}; move the endpoint(s) into the "
                         "zone, or pass PlanOptions(zone_options=ZoneModeOptions(project_endpoints=True)) "
                         "(--project-endpoints) to use the nearest zone point")
    for name, q in endpoints.items():
        if places[name] == "inside":
            continue
        reach = BOUNDARY_REACH if places[name] == "boundary" else None
        try:
            moved = project_into_zone(robot, zone, q, margin, reach)
        except SolverError as exc:
            if places[name] == "outside":
                raise
            raise InputError(f"{name} {np.round(q, 6).tolist()} lies on the zone's edge (g = {float(zone.g(q)):.4g} "
                             f"> -{margin:g}) and no point with g <= {-2 * margin:g} is within {BOUNDARY_REACH:g} of "
                             f"each joint's range of it ({exc.status}): move it deeper into the zone or lower the "
                             "margin") from exc
        step = float(np.linalg.norm((moved - q) / (robot.bounds[:, 1] - robot.bounds[:, 0])))
        source = ("outside it" if places[name] == "outside" else
                  f"its boundary layer (g = {float(zone.g(q)):.4g} > -{margin:g})")
        notes.append(f"{name} projected into the zone from {source} by {step:.3g} (range-normalized): "
                     f"{np.round(q, 6).tolist()} -> {np.round(moved, 6).tolist()}")
        endpoints[name] = moved
    start, goal = endpoints["start"], endpoints["goal"]
    if zone.part(start) != zone.part(goal):
        raise InputError(f"start {np.round(start, 6).tolist()} and goal {np.round(goal, 6).tolist()} lie in "
                         "different connected parts of the zone, so no motion can stay inside it: choose "
                         "endpoints in one part (see the zone figure), raise alpha, or use mode 'free'")
    return start, goal


@dataclass(frozen=True)
class ZoneConstraint:
    """The bounds on g of this module's docstring for one planning problem: ``zone``, ``mode``
    (``inside`` or ``outside``), its ``options`` (margin, exit fraction, penalty; the margin and
    g are in the zone's units of g), and g at the endpoints, ``g_start`` and ``g_goal``."""

    zone: Zone
    mode: Mode
    options: ZoneModeOptions
    g_start: float
    g_goal: float

    def __post_init__(self) -> None:
        if self.mode not in ZONE_MODES:
            raise InputError(f"zone constraint mode {self.mode!r} must be one of {ZONE_MODES}")

    @classmethod
    def of(cls, zone: Zone, mode: Mode, options: ZoneModeOptions, start: np.ndarray,
           goal: np.ndarray) -> ZoneConstraint:
        """The constraint of a motion from ``start`` to ``goal`` (each (n,))."""
        return cls(zone=zone, mode=mode, options=options, g_start=float(zone.g(start)), g_goal=float(zone.g(goal)))

    @property
    def margin(self) -> float:
        return self.options.margin

    @property
    def penalty(self) -> float:
        return self.options.outside_penalty

    @property
    def hard(self) -> bool:
        """True when the bound must hold (``inside``); ``outside``'s is an exact penalty."""
        return self.mode == "inside"

    @property
    def outside_level(self) -> float:
        """The g that ``outside`` asks for: margin + the zone's band. g is smooth and lies up to
        ``band`` above score − α, so g ≥ margin alone would let the motion stay in the zone;
        g ≥ margin + band guarantees score − α ≥ margin, i.e. truly outside."""
        return self.margin + self.zone.band

    def bounds(self, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) bounds on g at time fractions t/T, each shaped like ``fractions``."""
        f = np.asarray(fractions, dtype=float)
        if self.mode == "inside":
            return np.full(f.shape, -np.inf), np.full(f.shape, -self.margin)
        exit_fraction = self.options.exit_fraction
        ramp_start = np.maximum(0.0, 1 - f / exit_fraction)
        ramp_goal = np.maximum(0.0, 1 - (1 - f) / exit_fraction)
        m = self.outside_level
        lower = m + (min(self.g_start, m) - m) * ramp_start + (min(self.g_goal, m) - m) * ramp_goal
        return lower, np.full(f.shape, np.inf)

    def violation(self, fractions: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(K,) how far g(q) lies beyond its bounds at each sample (0 where it holds); q (K, n)."""
        lower, upper = self.bounds(fractions)
        g = np.asarray(self.zone.g(q), dtype=float)
        return np.maximum.reduce([lower - g, g - upper, np.zeros_like(g)])
