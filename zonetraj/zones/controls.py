"""Control regions: regions built the same way as the zone, to tell the zone's effect from that
of any region that holds a motion's endpoints (docs/study.md, "Controls").

- ``complement``: the box without the zone, score > α (its share is 1 − the zone's: it is what
  it is, the zone's own opposite).
- ``anti``: the same terms measured from their moduli's maxima down
  (n_e = (b_e − |e|) / (b_e − a_e)), the same combination, at the level that leaves the zone's
  share of the grid or samples inside: the region near the maxima, the paper's rule reversed.
- ``random<k>``: the zone's construction on its elements translated in joint space by a seeded
  offset δ_k (each zone joint by a uniform fraction in [−½, ½] of its range, from
  ``numpy.random.default_rng`` of the study seed and the region's name): the terms evaluated at
  q + δ_k — the elements are the same analytic functions beyond the box — each normalized by its
  modulus's range over the zone's grid or samples (so the score lies in [0, 1] there, as the
  zone's does), combined as the zone's, at the level that leaves the zone's share inside: the
  zone's kind of shape and size, placed elsewhere.

The anti and random regions keep the zone's smooth constraint relative to their own level
(:func:`_of_share`): with the zone's absolute band, a region whose level is half the zone's would
have almost no point deep enough inside to carry the planner's certificate, and no pairs.

Each control is a :class:`~zonetraj.zones.zone.Zone` (``near_max`` terms, a shifted elements
function, or the ``complement`` flag), so the planner's constraint g ≤ 0, exact membership, the
distance outside, the grid or samples, pair drawing, the plots and zone.json work on it unchanged.
"""

from __future__ import annotations

import dataclasses
import zlib
from dataclasses import dataclass

import casadi as ca
import numpy as np

from zonetraj.errors import InputError
from zonetraj.model.robot import Robot
from zonetraj.zones.analysis import zone_on
from zonetraj.zones.zone import Smoothing, Zone, ZoneGrid, ZoneSamples, ZoneTerm

ZONE = "zone"  # the region name of the zone itself
CONTROLS = ("complement", "anti", "random")
DEFAULT_CONTROLS = "complement,random"


@dataclass(frozen=True)
class ControlRegion:
    """A control ``name`` (``complement``, ``anti``, ``random1``, …), its ``zone`` and how it was
    ``built`` (a sentence for the report)."""

    name: str
    zone: Zone
    built: str


def parse_controls(text: str) -> tuple[str, ...]:
    """The control names of a comma-separated list: ``complement``, ``anti``, ``random`` (one
    random region, random1) or ``random<N>`` (random1 … randomN); ``none``: no controls.

    Raises:
        InputError: an unknown or repeated name, naming the allowed ones.
    """
    items = [item.strip() for item in text.split(",") if item.strip()]
    if items == ["none"]:
        return ()
    names: list[str] = []
    for item in items:
        count = item[len("random"):] if item.startswith("random") else None
        if count is not None and (count == "" or (count.isdigit() and int(count) >= 1)):
            names += [f"random{k}" for k in range(1, int(count or 1) + 1)]
        elif item in CONTROLS:
            names.append(item)
        else:
            raise InputError(f"unknown control {item!r}: give a comma-separated list of {', '.join(CONTROLS)} "
                             "(random<N> for N random regions), or none")
    if not names or len(set(names)) != len(names):
        raise InputError(f"controls {text!r} name no region or one twice: give each of {', '.join(CONTROLS)} at "
                         "most once, or none")
    return tuple(names)


def region_code(name: str) -> int:
    """A region's name as a number, to derive its seeds from the study's: CRC-32 of its UTF-8."""
    return zlib.crc32(name.encode())


def _inside(held: ZoneGrid | ZoneSamples) -> np.ndarray:
    return held.mask.ravel() if isinstance(held, ZoneGrid) else held.inside


def complement_of(zone: Zone) -> Zone:
    """The box without ``zone``: the same terms and α with the complement flag, measured on the
    same grid or samples with the membership inverted."""
    held = zone.measured_on
    measured = (ZoneGrid(held.axes, ~held.mask) if isinstance(held, ZoneGrid)
                else ZoneSamples(held.points, ~held.inside))
    return Zone(alpha=zone.alpha, combine=zone.combine, joints=zone.joints, terms=zone.terms,
                elements_function=zone.elements_function, measured=measured, smooth=zone.smooth,
                complement=not zone.complement)


def _of_share(robot: Robot, zone: Zone, function: ca.Function, terms: list[ZoneTerm], grid: int) -> Zone:
    """The region of ``terms`` (evaluated by ``function``) combined as the zone's, at the level α_c
    for the zone's share, with the zone's smooth constraint scaled to that level (β α/α_c,
    ε α_c/α: its band is the same share of α_c as the zone's of α, so as much of it carries the
    planner's certificate)."""
    region = zone_on(robot, function, terms, None, zone.combine, grid, zone.fraction)
    scale = region.alpha / zone.alpha
    region.smooth = Smoothing(zone.smooth.sharpness / scale, zone.smooth.modulus * scale)
    return region


def _anti(robot: Robot, zone: Zone, grid: int) -> tuple[Zone, str]:
    terms = [dataclasses.replace(t, near_max=not t.near_max) for t in zone.terms]
    built = (f"the zone's {len(terms)} terms measured from their moduli's maxima, {zone.combine}, at the level for "
             "the zone's share")
    return _of_share(robot, zone, zone.elements_function, terms, grid), built


def _random_offset(robot: Robot, zone: Zone, name: str, seed: int) -> np.ndarray:
    """The offset δ (n,) of the random region ``name``: each zone joint by a uniform fraction in
    [−½, ½] of its range, from ``default_rng([seed, region_code(name)])``; 0 elsewhere."""
    rng = np.random.default_rng([seed, region_code(name)])
    offset = np.zeros(robot.n)
    offset[zone.joints] = (rng.random(len(zone.joints)) - 0.5) * np.diff(robot.bounds[zone.joints], axis=1).ravel()
    return offset


def _random(robot: Robot, zone: Zone, grid: int, name: str, seed: int) -> tuple[Zone, str]:
    offset = _random_offset(robot, zone, name, seed)
    q = ca.SX.sym("q", robot.n)
    shifted = ca.Function(f"zt_{name}_elements", [q], [zone.elements_function(q + ca.DM(offset))])
    held = zone.measured_on
    points = np.tile(robot.bounds.mean(axis=1), (len(_inside(held)), 1))
    points[:, zone.joints] = held.points() if isinstance(held, ZoneGrid) else held.points
    moduli = np.abs(Zone(alpha=1.0, combine=zone.combine, joints=zone.joints, terms=zone.terms,
                         elements_function=shifted).element_values(points))
    terms = [dataclasses.replace(t, abs_min=float(low), abs_max=float(high))
             for t, low, high in zip(zone.terms, moduli.min(axis=0), moduli.max(axis=0))]
    moved = ", ".join(f"{robot.joint_names[j]} {offset[j]:+.3g}" for j in zone.joints)
    built = f"the zone's terms translated by ({moved}), renormalized over the box, at the level for the zone's share"
    return _of_share(robot, zone, shifted, terms, grid), built


def control_regions(robot: Robot, zone: Zone, names: tuple[str, ...], grid: int, seed: int) -> list[ControlRegion]:
    """The control regions ``names`` (:func:`parse_controls`) of ``zone`` (built by
    :func:`~zonetraj.zones.analysis.zone_on` on ``grid`` points per joint), the random ones
    from ``seed`` (module docstring)."""
    regions = []
    for name in names:
        if name == "complement":
            region, built = complement_of(zone), "the box without the zone (score > α)"
        elif name == "anti":
            region, built = _anti(robot, zone, grid)
        else:
            region, built = _random(robot, zone, grid, name, seed)
        regions.append(ControlRegion(name, region, built))
    return regions


def share_in(region: Zone, zone: Zone) -> float:
    """The fraction of ``region``'s grid points or samples that lie in ``zone`` (both measured on
    the same points: the same joints, grid and sample set)."""
    ours, theirs = _inside(region.measured_on), _inside(zone.measured_on)
    if ours.shape != theirs.shape:
        raise InputError("the region and the zone are measured on different points: build both on one grid")
    return float((ours & theirs).sum() / max(ours.sum(), 1))
