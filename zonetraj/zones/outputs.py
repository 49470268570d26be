"""The zone stage's files: ``zone.json`` and the analysis's figures (``figures/*.png``), written
atomically; what ``zonetraj analyze`` and ``zonetraj run`` write. Figures import matplotlib,
only when drawn."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from zonetraj._core.files import save_png
from zonetraj.zones.results import ZoneAnalysis

ZONE_FILE = "zone.json"
FIGURES = "figures"


def write_figures(analysis: ZoneAnalysis, directory: str | Path) -> list[Path]:
    """The analysis's figures (:func:`zonetraj.zones.plots.analysis_figures`) as PNGs in ``directory``."""
    from zonetraj.zones.plots import analysis_figures  # matplotlib only when drawing

    return [save_png(figure, Path(directory) / name) for name, figure in analysis_figures(analysis).items()]


def write_analysis(analysis: ZoneAnalysis, out_dir: str | Path, figures: bool = True,
                   progress: Callable[[str], None] | None = None) -> list[Path]:
    """OUT/zone.json and, with ``figures``, OUT/figures/*.png; the paths written. ``progress`` is
    told before the figures are drawn (the slow part)."""
    out = Path(out_dir)
    analysis.to_json(out / ZONE_FILE)
    if not figures:
        return [out / ZONE_FILE]
    if progress is not None:
        progress("zone figures")
    return [out / ZONE_FILE, *write_figures(analysis, out / FIGURES)]
