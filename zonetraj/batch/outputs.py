"""A batch study's files beside its task store: ``study.csv`` (every task's rows, in study
order), ``summary.json`` (per variant: its parameters, summary and verdict), the figures
against each varied parameter and ``report.html`` (one self-contained page). Every file is
written atomically. Imports matplotlib.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from zonetraj._core.files import png_bytes, write_atomically, write_bytes_atomically
from zonetraj.batch.plots import parameter_figure
from zonetraj.batch.report import VariantSummary, report_blocks, summarize_variants
from zonetraj.batch.runner import BatchRun
from zonetraj.batch.spec import StudySpec
from zonetraj.batch.tasks import study_columns
from zonetraj.study import Image, html_document, rows_csv

FORMAT = "zonetraj.batch/1"


def _figures(study: StudySpec, variants: list[VariantSummary]) -> list[Image]:
    return [Image(f"figures/{parameter}.png", png_bytes(parameter_figure(variants, parameter, study.modes)),
                  f"inside's energy ratios and each mode's energy at T against {parameter}, one point per variant "
                  "(median over its motions, IQR as the bar).")
            for parameter in study.varied if len({v.params[parameter] for v in variants}) > 1]


def write_outputs(study: StudySpec, run: BatchRun, out: str | Path) -> list[VariantSummary]:
    """Write study.csv, summary.json, figures/ and report.html under ``out`` from the stored
    rows of ``run``'s tasks; returns the per-variant summaries."""
    out = Path(out)
    rows: list[dict[str, Any]] = run.rows(out)
    write_atomically(out / "study.csv", rows_csv(rows, study_columns(study.varied)))
    variants = summarize_variants(study, rows, {name: p.zone_fraction for name, p in run.prepared.items()})
    document = {"format": FORMAT, "study": study.name, "variants": [
        {"variant": v.name, "params": v.params, "summary": dataclasses.asdict(v.summary), "verdict": v.verdict}
        for v in variants], "variant_failures": run.variant_failures}
    write_atomically(out / "summary.json", json.dumps(document, indent=1) + "\n")
    images = _figures(study, variants)
    for image in images:
        write_bytes_atomically(out / image.path, image.data)
    blocks = report_blocks(study, variants, rows, run.variant_failures, images)
    write_atomically(out / "report.html", html_document(blocks, f"zonetraj study: {study.name}"))
    return variants
