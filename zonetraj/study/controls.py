"""The study's controls: the same comparison in regions built like the zone
(:mod:`zonetraj.zones.controls`), each with its own pairs, and the zone's effect beside theirs.

Each control region gets pairs drawn in it the way the zone's are (:func:`draw_pairs`: the same
count, uniform in the box and kept deep enough inside, one connected part, apart) from a seed
derived from the study's and the region's name, and every pair is compared at the same T rule
with the same options. The summary compares, per region, inside against the modes of
:data:`AGAINST` (the zone's pairs against the zone's modes, a control's against its own), and the
verdict says whether the zone's median change is below every control's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from zonetraj.model.energy import EnergyModel
from zonetraj.model.robot import Robot
from zonetraj.study.document import Block, Bullets, Heading, Paragraph, Table
from zonetraj.study.pairs import Pair, draw_pairs, drawn_source
from zonetraj.study.summary import EQUAL_DURATION, Ratio, percent, percent_change, summarize
from zonetraj.zones.controls import ZONE, ControlRegion, region_code

# Inside against these modes, per region: the detour out of the region, and the straight line
# with energy-optimal timing (what the region's path adds over timing alone).
AGAINST = ("outside", "line")


@dataclass(frozen=True)
class ControlPairs:
    """A control ``region`` with its ``pairs`` and how they were chosen (``source``)."""

    region: ControlRegion
    pairs: list[Pair]
    source: str


def region_seed(seed: int, name: str) -> int:
    """The seed of a region's pairs: the first word of numpy's SeedSequence of the study's
    ``seed`` and the region's name (CRC-32), so each region's pairs are its own and adding a
    control leaves the others'."""
    return int(np.random.SeedSequence([seed, region_code(name)]).generate_state(1)[0])


def draw_control_pairs(robot: Robot, regions: list[ControlRegion], count: int, seed: int) -> list[ControlPairs]:
    """``count`` pairs drawn in each region (:func:`draw_pairs`) from :func:`region_seed`."""
    drawn = []
    for region in regions:
        derived = region_seed(seed, region.name)
        drawn.append(ControlPairs(region, draw_pairs(robot, region.zone, count, derived),
                                  drawn_source(derived).replace("the zone", f"the region {region.name}")))
    return drawn


@dataclass(frozen=True)
class RegionEffect:
    """One region's comparison: its ``share`` of the box, the share of it in the zone
    (``in_zone``), and inside against each mode of :data:`AGAINST` (``ratios``, energy at equal
    duration)."""

    region: str
    share: float
    in_zone: float
    ratios: dict[str, Ratio]


def region_effects(rows: list[dict[str, Any]], settings: dict[str, Any],
                   energy: EnergyModel = "mechanical") -> list[RegionEffect]:
    """The zone's and each control's effect from metrics.csv's ``rows`` and study.json's
    ``settings`` (the regions' shares), the zone first, every energy by the model ``energy``."""
    shares = {ZONE: (settings["zone"]["fraction"], 1.0),
              **{c["region"]: (c["fraction"], c["in_zone"]) for c in settings.get("controls", [])}}
    effects = []
    for region, (share, in_zone) in shares.items():
        summary = summarize(rows, share, energy, region=region)
        ratios = {r.against: r for r in summary.energy_ratios if r.against in AGAINST}
        effects.append(RegionEffect(region, share, in_zone, ratios))
    return effects


def control_verdicts(effects: list[RegionEffect]) -> list[str]:
    """Per mode of :data:`AGAINST`, whether the zone's median energy change inside against it is
    below every control's (a larger saving), with the numbers; nothing without controls."""
    zone, controls = effects[0], effects[1:]
    sentences = []
    for against in AGAINST:
        ours = zone.ratios.get(against)
        theirs = [(c.region, c.ratios[against].ratio.quartiles()[0]) for c in controls
                  if against in c.ratios and c.ratios[against].ratio.count]
        if ours is None or not ours.ratio.count or not theirs:
            continue
        our_median = ours.ratio.quartiles()[0]
        larger = all(our_median < median for _, median in theirs)
        listed = ", ".join(f"{name} {percent_change(median)}" for name, median in theirs)
        sentences.append(
            f"Inside against {against}: the zone's median energy change, {percent_change(our_median)}, is "
            f"{'below' if larger else 'not below'} every control's ({listed}): the zone's effect "
            f"{'exceeds' if larger else 'does not exceed'} its controls'.")
    return sentences


def _ratio_cells(ratio: Ratio | None) -> list[str]:
    if ratio is None or not ratio.pairs:
        return ["—", "—"]
    spread = ratio.ratio
    return [f"{ratio.wins} of {ratio.pairs}" + (f" ({ratio.ties} as much)" if ratio.ties else ""),
            f"{spread.median:.3f} ({spread.q1:.3f}–{spread.q3:.3f})"]


def controls_blocks(settings: dict[str, Any], rows: list[dict[str, Any]],
                    energy: EnergyModel = "mechanical") -> list[Block]:
    """The report's controls section by the energy model ``energy`` (nothing for a study without
    controls)."""
    if not settings.get("controls"):
        return []
    effects = region_effects(rows, settings, energy)
    built = {ZONE: "the zone", **{c["region"]: c["built"] for c in settings["controls"]}}
    pairs = {ZONE: settings["pairs"], **{c["region"]: c["pairs"] for c in settings["controls"]}}
    header = ["region", "built", "share of the box", "share in the zone", "pairs"]
    for against in AGAINST:
        header += [f"inside used less than {against}", f"energy ratio inside/{against}: median (IQR)"]
    table = Table(header, [[e.region, built[e.region], percent(e.share), percent(e.in_zone), str(pairs[e.region]),
                            *(cell for against in AGAINST for cell in _ratio_cells(e.ratios.get(against)))]
                           for e in effects])
    sentences = control_verdicts(effects)
    return [Heading("Controls: the zone against regions built the same way"),
            Paragraph("The same comparison with the start/goal pairs drawn in other regions the same way: in each, "
                      "inside keeps to that region and outside leaves it. If the zone marks where motions are cheap, "
                      "its saving should exceed theirs; if any region's does as well, inside against outside measures "
                      f"the cost of a forced detour out of the region. Energies of the `{EQUAL_DURATION}` laws at "
                      "each pair's T (docs/study.md, \"Controls\")."),
            table, *([Bullets(sentences)] if sentences else [])]
