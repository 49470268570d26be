"""What the matched placements show, computed from the rows of placements.csv alone: paired wins
of the zone's placements over the complement's, the median energy ratio with a percentile
bootstrap interval, the rank correlations of energy with the zone score and with the inertia
predictor, and the zone score's partial rank correlation given the predictor — for the energy
and for the energy above the gravity bound — and the report's section, its sentences computed.

Failed rows (no energy) are left out, and counted. A motion is compared when each region has at
least one placement with an energy; its figure per region is the mean over those placements.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from zonetraj.study.document import Block, Heading, Image, Paragraph, Table
from zonetraj.study.summary import TIE_RTOL

BOOTSTRAP_RESAMPLES = 2000
CONFIDENCE = 0.90
# A partial rank correlation this small says the zone score adds nothing the predictor does not.
NEGLIGIBLE_RHO = 0.1
# The energies compared: the plan's, and the plan's above the gravity bound (placements.gravity_bound_J).
ENERGIES = {"energy_J": "energy", "energy_above_gravity_J": "energy above the gravity bound"}
# The zone scores correlated: along the straight segment (known before planning, like the
# predictor) and along the planned path.
SCORES = {"line_zone_score": "zone score, straight segment", "zone_score": "zone score, planned path"}
PREDICTOR = "inertia_predictor"


@dataclass(frozen=True)
class PairedRatio:
    """zone over complement per compared motion: ``wins`` where the zone's mean is lower, ``ties``
    (within TIE_RTOL), ``losses``; the ``median`` ratio and its percentile bootstrap interval
    (``low``, ``high``; None with fewer than two motions)."""

    motions: int
    wins: int
    ties: int
    losses: int
    median: float | None
    low: float | None
    high: float | None


@dataclass(frozen=True)
class Correlations:
    """Spearman ρ of an energy with each zone score and with the predictor over ``count``
    placements, and each zone score's partial ρ given the predictor (None with fewer than three
    placements or a constant column)."""

    energy: str
    count: int
    score: dict[str, float | None]
    predictor: float | None
    partial: dict[str, float | None]


@dataclass(frozen=True)
class PlacementSummary:
    motions: int
    placements: int
    failed: int
    ratios: dict[str, PairedRatio]
    correlations: dict[str, Correlations]
    motion_table: list[dict[str, Any]]


def spearman(x: Sequence[float], y: Sequence[float]) -> float | None:
    """Spearman's ρ of two equal-length sequences (scipy.stats.spearmanr); None when it is
    undefined (fewer than three values, or a constant one)."""
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    return float(stats.spearmanr(x, y).statistic)


def partial_spearman(x: Sequence[float], y: Sequence[float], given: Sequence[float]) -> float | None:
    """The partial rank correlation of x and y given ``given``: the partial correlation formula
    (ρ_xy − ρ_xz ρ_yz)/√((1 − ρ_xz²)(1 − ρ_yz²)) on Spearman's ρs — Pearson's partial
    correlation of the ranks, the correlation of x's and y's ranks after a linear fit on
    ``given``'s ranks is taken out of each. None when undefined."""
    xy, xz, yz = spearman(x, y), spearman(x, given), spearman(y, given)
    if xy is None or xz is None or yz is None:
        return None
    denominator = np.sqrt((1 - xz**2) * (1 - yz**2))
    return None if denominator == 0 else float((xy - xz * yz) / denominator)


def median_interval(values: Sequence[float], seed: int, *, confidence: float = CONFIDENCE,
                    resamples: int = BOOTSTRAP_RESAMPLES) -> tuple[float | None, float | None, float | None]:
    """(median, low, high): the median of ``values`` and its percentile bootstrap interval at
    ``confidence`` (scipy.stats.bootstrap, ``resamples`` resamples from ``seed``); the interval
    None with fewer than two values, all None without values."""
    data = np.asarray(values, dtype=float)
    if data.size == 0:
        return None, None, None
    median = float(np.median(data))
    if data.size < 2:
        return median, None, None
    if np.ptp(data) == 0:  # every resample's median is the value (scipy warns on degenerate data)
        return median, median, median
    result = stats.bootstrap((data,), np.median, n_resamples=resamples, confidence_level=confidence,
                             method="percentile", rng=np.random.default_rng(seed))
    return median, float(result.confidence_interval.low), float(result.confidence_interval.high)


def _done(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [r for r in rows if r["energy_J"] is not None]


def _region_means(rows: list[dict[str, Any]], column: str) -> dict[str, dict[str, float]]:
    """motion → region → the mean of ``column`` over its placements with an energy."""
    means: dict[str, dict[str, list[float]]] = {}
    for r in _done(rows):
        means.setdefault(r["motion"], {}).setdefault(r["region"], []).append(r[column])
    return {motion: {region: float(np.mean(v)) for region, v in by.items()} for motion, by in means.items()}


def paired_ratio(rows: list[dict[str, Any]], column: str, seed: int) -> PairedRatio:
    """The zone's placements against the complement's by ``column`` (an energy), per motion."""
    pairs = [(by["zone"], by["complement"]) for by in _region_means(rows, column).values()
             if "zone" in by and "complement" in by]
    ratios = [z / c for z, c in pairs if c > 0]
    ties = sum(abs(r - 1) <= TIE_RTOL for r in ratios)  # as the study's ratios (zonetraj.study.summary)
    wins = sum(r < 1 - TIE_RTOL for r in ratios)
    median, low, high = median_interval(ratios, seed)
    return PairedRatio(len(ratios), wins, ties, len(ratios) - wins - ties, median, low, high)


def correlations(rows: list[dict[str, Any]], energy: str) -> Correlations:
    done = _done(rows)
    y, predictor = [r[energy] for r in done], [r[PREDICTOR] for r in done]
    return Correlations(energy, len(done), {s: spearman([r[s] for r in done], y) for s in SCORES},
                        spearman(predictor, y), {s: partial_spearman([r[s] for r in done], y, predictor)
                                                 for s in SCORES})


def summarize_placements(rows: list[dict[str, Any]], seed: int) -> PlacementSummary:
    """Everything the report says of the placements, from ``rows`` (placements.csv); the bootstrap
    resamples from ``seed``."""
    means = {column: _region_means(rows, column) for column in ("energy_J", "zone_share", "duration_s")}
    table = [{"motion": motion, "duration_s": next(iter(means["duration_s"][motion].values())),
              **{f"{column}_{region}": means[column][motion].get(region) for column in ("energy_J", "zone_share")
                 for region in ("zone", "complement")}}
             for motion in means["energy_J"]]
    return PlacementSummary(motions=len({r["motion"] for r in rows}), placements=len(rows),
                            failed=len(rows) - len(_done(rows)),
                            ratios={column: paired_ratio(rows, column, seed) for column in ENERGIES},
                            correlations={column: correlations(rows, column) for column in ENERGIES},
                            motion_table=table)


def _rho(value: float | None) -> str:
    return "—" if value is None else f"{value:+.2f}".replace("-", "−")


def _ratio_sentence(ratio: PairedRatio, what: str) -> str:
    if not ratio.motions:
        return f"By {what}, no motion has a placement with an energy in both regions."
    interval = ("" if ratio.low is None else
                f", {CONFIDENCE:.0%} bootstrap interval {ratio.low:.2f}–{ratio.high:.2f}")
    if ratio.low is None or ratio.high is None:
        verdict = "too few motions for an interval"
    elif ratio.high < 1:
        verdict = "the zone is cheaper (the interval lies below 1)"
    elif ratio.low > 1:
        verdict = "the zone is dearer (the interval lies above 1)"
    else:
        verdict = "the interval holds 1: no difference shown"
    return (f"By {what}, the same motion placed in the zone cost less than placed in the complement in {ratio.wins} "
            f"of {ratio.motions} motions ({ratio.ties} ties, {ratio.losses} dearer); median ratio zone/complement "
            f"{'—' if ratio.median is None else f'{ratio.median:.2f}'}{interval}: {verdict}.")


def _zone_adds(partial: float | None) -> str:
    if partial is None:
        return "undefined"
    if abs(partial) < NEGLIGIBLE_RHO:
        return f"below {NEGLIGIBLE_RHO:g} in size: the zone adds nothing the predictor does not say"
    if partial > 0:
        return "in the paper's direction: at equal predictor, a lower zone score goes with a lower energy"
    return "against the paper's direction: at equal predictor, a lower zone score goes with a higher energy"


def _correlation_sentence(c: Correlations, what: str) -> str:
    score, line_rho = "line_zone_score", c.score["line_zone_score"]
    better = ("—" if c.predictor is None or line_rho is None else
              "the predictor ranks them better than the zone score" if abs(c.predictor) > abs(line_rho)
              else "the zone score ranks them at least as well as the predictor")
    return (f"Over {c.count} placements, the inertia predictor (mean ΔqᵀMΔq along the straight segment) ranks "
            f"{what} with Spearman ρ = {_rho(c.predictor)} and the zone score along the segment with ρ = "
            f"{_rho(c.score[score])} ({better}); given the predictor, the zone score's partial ρ is "
            f"{_rho(c.partial[score])}, {_zone_adds(c.partial[score])}.")


def placement_sentences(summary: PlacementSummary) -> list[str]:
    """The section's findings, each computed from ``summary`` whichever way it falls."""
    failed = ([f"{summary.failed} of {summary.placements} placements failed and are left out of every number."]
              if summary.failed else [])
    return [*(_ratio_sentence(summary.ratios[c], what) for c, what in ENERGIES.items()),
            *(_correlation_sentence(summary.correlations[c], f"the {what}") for c, what in ENERGIES.items()), *failed]


def _number(value: float | None, digits: int = 3) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def placement_blocks(summary: PlacementSummary, settings: dict[str, Any], figure: Image | None) -> list[Block]:
    """The report's section "Matched placements": what was done (``settings``: per_region,
    duration rule, seed), the computed sentences, the paired and correlation tables, the
    per-motion table and the figure."""
    ratio_rows = [[what, str(r.motions), str(r.wins), str(r.ties), str(r.losses), _number(r.median, 2),
                   "—" if r.low is None else f"{r.low:.2f}–{r.high:.2f}"]
                  for what, r in ((ENERGIES[c], summary.ratios[c]) for c in ENERGIES)]
    rho_rows = [[name, *(_rho(summary.correlations[c].score[s]) for c in ENERGIES)] for s, name in SCORES.items()]
    rho_rows.append(["inertia predictor", *(_rho(summary.correlations[c].predictor) for c in ENERGIES)])
    rho_rows += [[f"{name}, given the predictor (partial)", *(_rho(summary.correlations[c].partial[s])
                                                              for c in ENERGIES)] for s, name in SCORES.items()]
    motion_rows = [[m["motion"], _number(m["duration_s"]), _number(m["energy_J_zone"]),
                    _number(m["energy_J_complement"]),
                    _number(None if m["energy_J_zone"] is None or not m["energy_J_complement"]
                            else m["energy_J_zone"] / m["energy_J_complement"]),
                    _number(m["zone_share_zone"], 2), _number(m["zone_share_complement"], 2)]
                   for m in summary.motion_table]
    blocks: list[Block] = [
        Heading("Matched placements"),
        Paragraph(f"{summary.motions} motion{'s' * (summary.motions != 1)} Δq drawn from seed {settings['seed']}, "
                  f"each placed {settings['per_region']} times with both endpoints in the zone and "
                  f"{settings['per_region']} times with both in its complement (exact membership), every "
                  "placement planned `free` (the zone ignored) for minimum energy at one T per motion: the "
                  f"largest of its placements' own T ({settings['duration']}), so every placement's straight "
                  "line keeps the limits at it. Energy: ∫Σ|τᵢq̇ᵢ|dt by zonetraj's model on each plan's dense "
                  "samples. The gravity bound: a rest-to-rest motion's ∫Σ|τᵢq̇ᵢ|dt is at least |∫Στᵢq̇ᵢdt|, "
                  "and ∫Στᵢq̇ᵢdt is the potential's rise V_goal − V_start plus the damping and friction losses; "
                  "so the bound is |V_goal − V_start| on an arm without such losses, max(0, V_goal − V_start) "
                  "with them. Partial ρ: the partial-correlation formula on Spearman's ρs. Every number is "
                  "computed from `placements.csv`."),
        *(Paragraph(s) for s in placement_sentences(summary)),
        Table(["energy", "motions", "zone cheaper", "ties", "zone dearer", "median ratio zone/complement",
               f"{CONFIDENCE:.0%} bootstrap interval"], ratio_rows),
        Table(["Spearman ρ with", *ENERGIES.values()], rho_rows),
        Table(["motion", "T, s", "zone: mean energy, J", "complement: mean energy, J", "ratio",
               "zone placements: share of path in zone", "complement placements: share in zone"], motion_rows),
    ]
    return blocks + ([figure] if figure is not None else [])
