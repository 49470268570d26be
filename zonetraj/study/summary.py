"""What the study's rows say: per-mode spreads, inside against every other mode, the zone's
predictive power, and verdict sentences computed from those numbers whichever way they fall.

Everything here is computed from the rows of ``metrics.csv`` (:meth:`Study.rows`, or
:func:`~zonetraj.study.metrics.read_metrics` of the file), so the report's numbers are the
file's. Energies are compared only between laws of equal duration — the ``nlp`` timing, each
plan's own motion at its pair's common T — and the time-optimal timing (``toppra`` or
``ruckig``) only by duration. A pair enters a comparison when both of its modes have the number.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from zonetraj.laws.options import Timing
from zonetraj.model.energy import ENERGY_MODELS, EnergyModel
from zonetraj.planning.options import Mode
from zonetraj.replay.results import DEFAULT_TORQUE_TOLERANCE
from zonetraj.study.comparison import FREE_IS_INSIDE, energy_column
from zonetraj.zones.controls import ZONE

REFERENCE: Mode = "inside"
EQUAL_DURATION: Timing = "nlp"
# Two numbers within this relative difference are a tie: the free plan can be the inside plan or
# all but it, and MuJoCo's tracked energy differs from a law's own by a median 0.05 % (up to
# 0.6 %; docs/study.md), so a 0.01 % difference says nothing about which motion is cheaper.
TIE_RTOL = 1e-4
# How the sentences name the modes.
DESCRIPTIONS = {"outside": "outside", "free": "the free optimum", "naive": "the naive straight line",
                "line": "the straight line with energy-optimal timing (line)"}
# The modes the table of the verdict under each energy model sets inside against.
MODEL_AGAINST = ("outside", "naive", "line")


@dataclass(frozen=True)
class Spread:
    """The median and interquartile range (linear-interpolated quartiles) of ``count`` values;
    None without values."""

    count: int
    median: float | None
    q1: float | None
    q3: float | None

    @classmethod
    def of(cls, values: Iterable[float]) -> Spread:
        data = np.asarray([v for v in values if v is not None], dtype=float)
        if data.size == 0:
            return cls(0, None, None, None)
        q1, median, q3 = np.percentile(data, [25, 50, 75])
        return cls(int(data.size), float(median), float(q1), float(q3))

    def quartiles(self) -> tuple[float, float, float]:
        """(median, q1, q3) of a spread with values (``count`` > 0)."""
        if self.median is None or self.q1 is None or self.q3 is None:
            raise ValueError("a spread of no values has no quartiles: check its count first")
        return self.median, self.q1, self.q3


@dataclass(frozen=True)
class ModeSummary:
    """One mode over the pairs. ``energy_J`` and ``zone_time`` are of its equal-duration laws;
    ``fast_duration_s`` and ``fast_energy_J`` of its time-optimal laws (None without that
    timing); ``lowest_energy`` and ``shortest`` count the pairs where it had the lowest energy at
    T or the shortest time-optimal law (ties count for each mode in them); ``failed_rows`` its
    rows with an error."""

    mode: str
    energy_J: Spread
    zone_time: Spread
    lowest_energy: int
    fast_duration_s: Spread | None
    fast_energy_J: Spread | None
    shortest: int | None
    failed_rows: int


@dataclass(frozen=True)
class Ratio:
    """inside's number over another mode's, per pair where both have it: ``wins`` where inside's
    is lower, ``ties``, ``losses``; ``ratio`` their spread."""

    against: str
    wins: int
    ties: int
    losses: int
    ratio: Spread

    @property
    def pairs(self) -> int:
        return self.wins + self.ties + self.losses


@dataclass(frozen=True)
class ModelVerdict:
    """inside against each of MODEL_AGAINST (those in the rows) under one energy model, by its
    column ``energy_<model>_J``; no pairs where the rows lack that model (no motor data)."""

    model: str
    ratios: list[Ratio]


@dataclass(frozen=True)
class StudySummary:
    """The summary of a study's rows (module docstring).

    Attributes:
        pairs: the pairs in the rows; failed_pairs: those with any failed step.
        fast_timing: the time-optimal timing in the rows, or None.
        energy_ratios, duration_ratios: inside over every other mode (duration: time-optimal laws).
        timing_share: per pair (E_naive − E_line) / (E_naive − E_inside) where inside saved
            energy over naive: the share of that saving that optimized timing alone recovers
            (None without the line and naive modes).
        free_zone_time, naive_zone_time: time in the zone of the free optimum and of the naive
            line (equal-duration laws); free_is_inside: free optima that are the inside plan.
        zone_fraction: the zone's share of the joint box.
        model_torque_error: the largest |τ_MuJoCo − τ_law| / effort limit over every law;
            model_agreeing: laws within DEFAULT_TORQUE_TOLERANCE of it (replay's tolerance);
        tracking_error: the largest tracking error; saturated, off_goal: laws whose track
            replay saturated or did not end at the goal at rest; replayed: laws replayed.
        energy_model: the energy model of every energy above (``energy_J`` is ``mechanical``);
            energy_models: the verdict under each energy model (:class:`ModelVerdict`).
    """

    pairs: int
    failed_pairs: int
    fast_timing: str | None
    modes: list[ModeSummary]
    energy_ratios: list[Ratio]
    duration_ratios: list[Ratio]
    timing_share: Spread | None
    free_zone_time: Spread
    free_is_inside: int
    naive_zone_time: Spread
    zone_fraction: float
    model_torque_error: float | None
    model_agreeing: int
    tracking_error: float | None
    saturated: int
    off_goal: int
    replayed: int
    energy_model: EnergyModel = "mechanical"
    energy_models: list[ModelVerdict] = field(default_factory=list)

    def mode(self, name: str) -> ModeSummary:
        return next(m for m in self.modes if m.mode == name)


def _by_pair(rows: list[dict], mode: str, timing: str, column: str) -> dict[str, float]:
    return {r["pair"]: r[column] for r in rows if r["mode"] == mode and r["timing"] == timing and r[column] is not None}


def _ratio(rows: list[dict], against: str, timing: str, column: str) -> Ratio:
    """inside against ``against`` by ``column``, per pair where both have it. Where the other
    mode's number is ≤ 0 (the bus's energy of a motion that only descends draws nothing from it)
    there is no ratio: the pair counts by the difference, a tie within TIE_RTOL of the larger."""
    ours, theirs = _by_pair(rows, REFERENCE, timing, column), _by_pair(rows, against, timing, column)
    both = [p for p in ours if p in theirs]
    ratios = [ours[p] / theirs[p] for p in both if theirs[p] > 0]
    signs = [0 if abs(ours[p] - theirs[p]) <= TIE_RTOL * max(abs(ours[p]), abs(theirs[p]))
             else int(np.sign(ours[p] - theirs[p])) for p in both if theirs[p] <= 0]
    ties = sum(abs(r - 1) <= TIE_RTOL for r in ratios) + signs.count(0)
    wins = sum(r < 1 - TIE_RTOL for r in ratios) + signs.count(-1)
    return Ratio(against, wins, ties, len(both) - wins - ties, Spread.of(ratios))


def _lowest_counts(rows: list[dict], modes: list[str], timing: str, column: str) -> dict[str, int]:
    """Per mode, the pairs where its value was the lowest of the modes that have one (ties count for each)."""
    counts = dict.fromkeys(modes, 0)
    for pair in dict.fromkeys(r["pair"] for r in rows):
        values = {m: v for m in modes if (v := _by_pair(rows, m, timing, column).get(pair)) is not None}
        if values:
            low = min(values.values())
            for m, v in values.items():
                counts[m] += v <= low * (1 + TIE_RTOL)
    return counts


def _timing_share(rows: list[dict], column: str) -> Spread | None:
    energy = {m: _by_pair(rows, m, EQUAL_DURATION, column) for m in ("naive", "line", REFERENCE)}
    if not energy["line"] or not energy["naive"]:
        return None
    shares = [(energy["naive"][p] - energy["line"][p]) / (energy["naive"][p] - energy[REFERENCE][p])
              for p in energy[REFERENCE] if p in energy["naive"] and p in energy["line"]
              and energy["naive"][p] > energy[REFERENCE][p]]
    return Spread.of(shares)


def _largest(rows: list[dict], column: str) -> float | None:
    values = [r[column] for r in rows if r[column] is not None]
    return max(values) if values else None


def model_column(model: EnergyModel) -> str:
    """The column of metrics.csv with ``model``'s energy: ``energy_J`` for ``mechanical`` (the
    same numbers as its ``energy_mechanical_J``, and in files older than the models), else
    ``energy_<model>_J``."""
    return "energy_J" if model == "mechanical" else energy_column(model)


def model_verdicts(rows: list[dict[str, Any]]) -> list[ModelVerdict]:
    """inside against each of MODEL_AGAINST the rows have, under every energy model (equal duration)."""
    against = [m for m in MODEL_AGAINST if any(r["mode"] == m for r in rows)]
    return [ModelVerdict(model, [_ratio(rows, m, EQUAL_DURATION, model_column(model)) for m in against])
            for model in ENERGY_MODELS]


def summarize(rows: list[dict[str, Any]], zone_fraction: float, energy: EnergyModel = "mechanical",
              region: str = ZONE) -> StudySummary:
    """The summary of the ``region``'s ``rows`` (the columns of metrics.csv; rows without a region
    are the zone's) for a region covering ``zone_fraction`` of the joint box, every energy by the
    energy model ``energy`` (:func:`model_column`)."""
    rows = [r for r in rows if (r.get("region") or ZONE) == region]
    column = model_column(energy)
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    timings = list(dict.fromkeys(r["timing"] for r in rows))
    fast = next((t for t in timings if t != EQUAL_DURATION), None)
    others = [m for m in modes if m != REFERENCE]
    lowest = _lowest_counts(rows, modes, EQUAL_DURATION, column)
    shortest = _lowest_counts(rows, modes, fast, "duration_s") if fast else {}
    mode_summaries = []
    for mode in modes:
        def spread(timing: str, column: str, mode: str = mode) -> Spread:
            return Spread.of(_by_pair(rows, mode, timing, column).values())

        mode_summaries.append(ModeSummary(
            mode=mode, energy_J=spread(EQUAL_DURATION, column),
            zone_time=spread(EQUAL_DURATION, "zone_time_fraction"),
            lowest_energy=lowest[mode], fast_duration_s=spread(fast, "duration_s") if fast else None,
            fast_energy_J=spread(fast, column) if fast else None, shortest=shortest.get(mode),
            failed_rows=sum(1 for r in rows if r["mode"] == mode and r["error"] is not None)))
    free_rows = [r for r in rows if r["mode"] == "free" and r["timing"] == EQUAL_DURATION]
    replayed = [r for r in rows if r["energy_J"] is not None]
    return StudySummary(
        pairs=len(dict.fromkeys(r["pair"] for r in rows)),
        failed_pairs=len({r["pair"] for r in rows if r["error"] is not None}),
        fast_timing=fast, modes=mode_summaries,
        energy_ratios=[_ratio(rows, m, EQUAL_DURATION, column) for m in others],
        duration_ratios=[_ratio(rows, m, fast, "duration_s") for m in others] if fast else [],
        timing_share=_timing_share(rows, column),
        free_zone_time=Spread.of(r["zone_time_fraction"] for r in free_rows),
        free_is_inside=sum(1 for r in free_rows if FREE_IS_INSIDE in (r["notes"] or "")),
        naive_zone_time=Spread.of(_by_pair(rows, "naive", EQUAL_DURATION, "zone_time_fraction").values()),
        zone_fraction=zone_fraction, model_torque_error=_largest(rows, "model_torque_error"),
        model_agreeing=sum(1 for r in replayed if r["model_torque_error"] <= DEFAULT_TORQUE_TOLERANCE),
        tracking_error=_largest(rows, "max_tracking_error"),
        saturated=sum(1 for r in replayed if r["saturation_fraction"]),
        off_goal=sum(1 for r in replayed if r["at_goal"] is False), replayed=len(replayed),
        energy_model=energy, energy_models=model_verdicts(rows))


def percent_change(ratio: float) -> str:
    """A ratio as a signed change in percent, one decimal: 0.72 → "−28.0 %"."""
    change = 100 * (ratio - 1)
    return f"{'−' if change < 0 else '+'}{abs(change):.1f} %"


def percent(fraction: float) -> str:
    """A fraction in percent, one decimal: 0.4 → "40.0 %"."""
    return f"{100 * fraction:.1f} %"


def _pairs(count: int) -> str:
    return f"{count} pair" if count == 1 else f"{count} pairs"


def _describe(mode: str) -> str:
    return DESCRIPTIONS.get(mode, mode)


def energy_sentence(ratio: Ratio, energy: str = "mechanical") -> str:
    """inside against ``ratio.against`` in a sentence; the energy named when it is not the
    ``mechanical`` model's."""
    who = _describe(ratio.against)
    what = "energy" if energy == "mechanical" else f"{energy} energy"
    if not ratio.pairs:
        return f"No pair has the {what} of both inside and {who}."
    tied = f", as much in {ratio.ties}" if ratio.ties else ""
    spread = ratio.ratio
    rated = f" over the {spread.count} with a ratio ({who} drew no energy in the others)" \
        if spread.count < ratio.pairs else ""
    if not spread.count:
        return f"At equal duration inside used less {what} than {who} in {ratio.wins} of {_pairs(ratio.pairs)}{tied}."
    median, q1, q3 = spread.quartiles()
    return (f"At equal duration inside used less {what} than {who} in {ratio.wins} of {_pairs(ratio.pairs)}{tied}, "
            f"median {percent_change(median)} (IQR {percent_change(q1)} to {percent_change(q3)}){rated}.")


def _duration_sentence(summary: StudySummary) -> str | None:
    parts = [f"than {r.against}'s in {r.wins} of {_pairs(r.pairs)} ("
             + (f"as long in {r.ties}; " if r.ties else "") + f"median {percent_change(r.ratio.quartiles()[0])})"
             for r in summary.duration_ratios if r.pairs]
    if not parts:
        return None
    return f"With time-optimal timing ({summary.fast_timing}) inside's law was shorter " + ", ".join(parts) + "."


def verdicts(summary: StudySummary) -> list[str]:
    """The study's findings as sentences, every number computed from the summary."""
    sentences = [energy_sentence(r, summary.energy_model) for r in summary.energy_ratios]
    share = summary.timing_share
    if share is not None and share.count:
        median, q1, q3 = share.quartiles()
        sentences.append(
            f"Energy-optimal timing on the straight path (line) recovers a median {percent(median)} "
            f"(IQR {percent(q1)} to {percent(q3)}, {_pairs(share.count)}) of what inside saves over the "
            "naive straight line; the path through the zone accounts for the rest.")
    if (duration := _duration_sentence(summary)) is not None:
        sentences.append(duration)
    free = summary.free_zone_time
    if free.count:
        naive = summary.naive_zone_time
        between = ("; the naive straight line between the same endpoints spent a median "
                   f"{percent(naive.quartiles()[0])}" if naive.count else "")
        median, q1, q3 = free.quartiles()
        sentences.append(
            f"The free energy optimum spent a median {percent(median)} of its time in the zone (IQR "
            f"{percent(q1)} to {percent(q3)}; in {summary.free_is_inside} of {_pairs(free.count)} it is the "
            f"inside plan itself, the free solves ending costlier), against the zone's "
            f"{percent(summary.zone_fraction)} share of the joint space{between}.")
    if summary.replayed:
        sentences.append(
            f"In MuJoCo the effort of {summary.model_agreeing} of {summary.replayed} laws agreed with zonetraj's "
            f"model within {DEFAULT_TORQUE_TOLERANCE:g} of the effort limit (the largest difference "
            f"{summary.model_torque_error:.1e}); the tracking simulations followed within "
            f"{summary.tracking_error:.1e} rad or m, {summary.saturated} of {summary.replayed} laws saturated an "
            f"actuator and {summary.off_goal} did not end at the goal at rest.")
    sentences.append(f"{summary.failed_pairs} of {_pairs(summary.pairs)} had a failed step (listed under Failures)."
                     if summary.failed_pairs else f"No step failed in the {_pairs(summary.pairs)}.")
    return sentences


def representative_pair(rows: list[dict[str, Any]]) -> str | None:
    """The pair whose inside/outside energy ratio (equal duration) is nearest the median of those
    ratios (the first such pair on a tie); without any, the first pair with an inside plan's law,
    else the first pair; None without rows."""
    pairs = list(dict.fromkeys(r["pair"] for r in rows))
    ours, theirs = (_by_pair(rows, m, EQUAL_DURATION, "energy_J") for m in (REFERENCE, "outside"))
    ratios = {p: ours[p] / theirs[p] for p in pairs if p in ours and theirs.get(p)}
    if ratios:
        middle = float(np.median(list(ratios.values())))
        return min(ratios, key=lambda p: (abs(ratios[p] - middle), pairs.index(p)))
    return next((p for p in pairs if p in ours), pairs[0] if pairs else None)
