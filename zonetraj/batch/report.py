"""The report across variants: per variant the single study's summary of its rows
(:func:`~zonetraj.study.summary.summarize`) — energy at T and time-optimal duration per mode
(median, IQR), inside over outside and over naive — and its verdict, computed from those
numbers; the study's settings and its failures. Every number comes from study.csv's rows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from zonetraj.batch.spec import StudySpec
from zonetraj.study import (
    Block,
    Bullets,
    Heading,
    Image,
    Paragraph,
    Ratio,
    StudySummary,
    Table,
    energy_sentence,
    failure_table,
    spread_cell,
    summarize,
)

# The ratios the across-variant table and figures show: inside's energy over these modes'.
AGAINST = ("outside", "naive")


@dataclass(frozen=True)
class VariantSummary:
    """One variant: its ``name``, the varied ``params`` (name → value), the single study's
    ``summary`` of its rows, and its ``verdict`` sentences."""

    name: str
    params: dict[str, Any]
    summary: StudySummary
    verdict: list[str]

    def ratio(self, against: str) -> Ratio | None:
        """inside's energy over ``against``'s, None when the study did not run that mode."""
        return next((r for r in self.summary.energy_ratios if r.against == against), None)


def summarize_variants(study: StudySpec, rows: list[dict[str, Any]], zone_fractions: dict[str, float]
                       ) -> list[VariantSummary]:
    """Per variant with rows (in the study's order), its summary and verdict: inside against
    each other mode by energy at equal duration, and its failed motions."""
    summaries = []
    for variant in study.variants:
        mine = [r for r in rows if r["variant"] == variant.name]
        if not mine:
            continue
        summary = summarize(mine, zone_fractions[variant.name])
        verdict = [energy_sentence(r) for r in summary.energy_ratios]
        if summary.failed_pairs:
            verdict.append(f"{summary.failed_pairs} of {summary.pairs} pairs had a failed step.")
        summaries.append(VariantSummary(variant.name, {k: variant.value(k) for k in study.varied}, summary, verdict))
    return summaries


def _variant_table(study: StudySpec, variants: list[VariantSummary]) -> Table:
    fast = next((v.summary.fast_timing for v in variants if v.summary.fast_timing), None)
    header = ["variant", *study.varied, "pairs", *(f"{m}: energy at T, J" for m in study.modes)]
    if fast:
        header += [f"{m}: {fast} duration, s" for m in study.modes]
    header += [f"energy inside/{m}" for m in AGAINST if m in study.modes and "inside" in study.modes]
    header.append("failed rows")
    body = []
    for v in variants:
        modes = {m.mode: m for m in v.summary.modes}
        row = [v.name, *(f"{v.params[k]:g}" if isinstance(v.params[k], float) else str(v.params[k])
                         for k in study.varied), str(v.summary.pairs)]
        row += [spread_cell(modes[m].energy_J) if m in modes else "—" for m in study.modes]
        if fast:
            row += [spread_cell(modes[m].fast_duration_s) if m in modes else "—" for m in study.modes]
        row += [spread_cell(r.ratio) if (r := v.ratio(m)) is not None else "—"
                for m in AGAINST if m in study.modes and "inside" in study.modes]
        body.append(row + [str(sum(m.failed_rows for m in v.summary.modes))])
    return Table(header, body)


def report_blocks(study: StudySpec, variants: list[VariantSummary], rows: list[dict[str, Any]],
                  variant_failures: dict[str, str], figures: list[Image]) -> list[Block]:
    """The report's blocks: the study, one table across variants (median and IQR), each
    variant's verdict, the ``figures`` (energy ratios against each varied parameter), the failed
    rows and the variants that could not be prepared."""
    arm = study.model if "/" not in study.model else study.model.rsplit("/", 1)[1]
    transcription = study.options.transcription
    blocks: list[Block] = [
        Heading(f"zonetraj study: {study.name} ({arm}, {len(study.variants)} variants)", 1),
        Paragraph("Each variant's motions were planned in every mode at one common duration per motion, timed and "
                  "replayed in MuJoCo; energies compare laws of equal duration, durations the time-optimal laws. "
                  "Every number is computed from `study.csv`."),
        Bullets([f"Arm: `{arm}`; varied: {', '.join(f'`{k}`' for k in study.varied)}"
                 + (f"; every variant: {', '.join(f'{k} = {v}' for k, v in study.base)}" if study.base else "") + ".",
                 f"Motions: {study.motions.kind}"
                 + (f", {study.motions.count} drawn in each variant's zone from seed {study.motions.seed}"
                    if study.motions.kind == "random" else "") + ".",
                 f"Modes: {', '.join(study.modes)}; timings: {', '.join(study.options.timings)}.",
                 f"Planner: IPOPT on a `{transcription.representation}` motion"
                 + (f" of {transcription.intervals} intervals" if transcription.intervals else " (default intervals)")
                 + "."]),
        Heading("Across variants"),
        Paragraph("Per variant, medians over its motions with the interquartile range in brackets; the ratios are "
                  "per motion, inside's energy over the other mode's (below 1: inside used less)."),
        _variant_table(study, variants),
        Heading("Verdict per variant"),
    ]
    for v in variants:
        blocks += [Heading(f"{v.name}: " + ", ".join(f"{k} = {val}" for k, val in v.params.items()), 3),
                   Bullets(v.verdict or ["No comparison: the study has no inside mode, or no other mode."])]
    if figures:
        blocks.append(Heading("Against the varied parameters"))
        blocks += figures
    blocks.append(Heading("Failures"))
    failures = failure_table(rows, lead=("variant", "pair"))
    blocks.append(failures if failures is not None else Paragraph("None: every plan, law and replay succeeded."))
    if variant_failures:
        blocks.append(Table(["variant", "could not be prepared"], [[k, v] for k, v in variant_failures.items()]))
    return blocks
