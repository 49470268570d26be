"""How a planning mode turns the zone into bounds on g(q(t)) along the motion.

The zone's g (:meth:`zonetraj.zones.Zone.g`) is ≤ 0 inside. At each time fraction f = t/T the
constraint is lower(f) ≤ g(q(t)) ≤ upper(f):

- ``inside``: upper = −margin, lower = −∞ — the whole motion stays in the zone.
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

import numpy as np

from zonetraj.errors import InputError
from zonetraj.planning.options import ZONE_MODES, Mode, ZoneModeOptions
from zonetraj.zones.zone import Zone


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
