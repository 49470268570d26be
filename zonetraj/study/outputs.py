"""The study written with its figures: every plan, law and replay under ``DIR/pairs/`` (plans
and laws by :mod:`zonetraj.planning.outputs` and :mod:`zonetraj.laws.outputs`), ``metrics.csv``,
``pairs.csv``, ``study.json``, the figures, an optional video, ``report.md`` and ``report.html``.
Every file is written atomically. Imports matplotlib.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco

from zonetraj._core.clock import StageClock
from zonetraj._core.files import png_bytes, write_atomically, write_bytes_atomically
from zonetraj.laws.outputs import write_law
from zonetraj.model.energy import EnergyModel
from zonetraj.planning.options import Mode
from zonetraj.planning.outputs import write_plan
from zonetraj.replay.results import InverseReplay, TrackReplay
from zonetraj.study.comparison import Comparison
from zonetraj.study.controls import control_verdicts, region_effects
from zonetraj.study.document import Block, Image, html_document, markdown
from zonetraj.study.metrics import metrics_csv
from zonetraj.study.pairs import pairs_csv
from zonetraj.study.plots import MODE_COLOURS, distributions_figure, motion_figure, paths_figure, ratios_figure
from zonetraj.study.render import Overlay, marked_lowest, render_laws
from zonetraj.study.report import report_blocks
from zonetraj.study.study import Study, law_path
from zonetraj.study.summary import EQUAL_DURATION, REFERENCE, representative_pair, summarize, verdicts
from zonetraj.zones.controls import ZONE

FORMAT = "zonetraj.study/1"
VIDEO = "figures/inside_outside.gif"
VIDEO_MODES: tuple[Mode, ...] = (REFERENCE, "outside")


def _write_replays(inverse: InverseReplay, track: TrackReplay, out_dir: Path) -> Path:
    """OUT/replay.json: the inverse and the track replay's summaries, each with its failures at
    replay's default tolerances."""
    summary = {"inverse": {**inverse.to_dict(), "failures": inverse.failures()},
               "track": {**track.to_dict(), "failures": track.failures()}}
    return write_atomically(out_dir / "replay.json", json.dumps(summary, indent=1, allow_nan=False) + "\n")


def write_pair(comparison: Comparison, pair: str, out_dir: str | Path, figures: bool = False) -> list[Path]:
    """Every plan and law of one pair under OUT/pairs/<pair>/<mode>/ (laws in <timing>/ with
    replay.json), what each mode produced before any failure; PNGs with ``figures``."""
    out_dir = Path(out_dir)
    written: list[Path] = []
    for result in comparison.results:
        if result.plan is None:
            continue
        written += write_plan(result.plan, comparison.robot, comparison.zone, out_dir / "pairs" / pair / result.mode,
                              figures)
        for law in result.laws:
            if law.law is None:
                continue
            folder = (out_dir / law_path(pair, result.mode, law.timing)).parent
            written += write_law(law.law, comparison.robot, folder, figures)
            if law.inverse is not None and law.track is not None:  # (the track replay runs second)
                written.append(_write_replays(law.inverse, law.track, folder))
    return written


def write_study(study: Study, out_dir: str | Path, *, all_figures: bool = False, render: bool = False,
                progress: Callable[[str], None] | None = None, clock: StageClock | None = None,
                energy: EnergyModel = "mechanical", sections: Sequence[Block] = ()) -> list[Path]:
    """Write the study to OUT (docs/study.md, "Files") and return every path written.

    Plans and laws of every pair (their PNGs only with ``all_figures``: about 1 s a mode), then
    pairs.csv, metrics.csv, study.json, the report's figures in OUT/figures/, with ``render`` a
    GIF of the representative pair's inside and outside laws (none, and the reason in the
    report, without an OpenGL backend), and report.md, report.html.
    ``clock`` gets the stages "report" and "render". The verdict and the tables are by the
    energy model ``energy`` (every model's energy is in metrics.csv). ``sections``: further report
    sections (e.g. :func:`zonetraj.study.placement_outputs.write_placements`), before its failures.
    """
    out_dir = Path(out_dir)
    say = progress or (lambda message: None)
    clock = clock or StageClock()
    rows = study.rows()
    zone_rows = [r for r in rows if r["region"] == ZONE]
    summary = summarize(rows, study.zone.fraction, energy)
    representative = representative_pair(zone_rows)
    written: list[Path] = []
    with clock.stage("report"):
        for region, folder in [(study, out_dir), *((c, out_dir / "regions" / c.region_name) for c in study.controls)]:
            say(f"writing {len(region.pairs)} pairs' plans, laws and replays under {folder / 'pairs'}/")
            for pair, comparison in zip(region.pairs, region.comparisons):
                written += write_pair(comparison, pair.name, folder, all_figures)
            written.append(write_atomically(folder / "pairs.csv", pairs_csv(region.pairs)))
        written.append(write_atomically(out_dir / "metrics.csv", metrics_csv(rows)))
        effects = region_effects(rows, study.settings(), energy) if study.controls else []
        document = {"format": FORMAT, "settings": study.settings(), "representative_pair": representative,
                    "summary": dataclasses.asdict(summary), "verdicts": verdicts(summary),
                    "controls": {"effects": [dataclasses.asdict(e) for e in effects],
                                 "verdicts": control_verdicts(effects) if effects else []}}
        written.append(write_atomically(out_dir / "study.json", json.dumps(document, indent=1, allow_nan=False) + "\n"))
        say("report figures")
        images = _figures(study, zone_rows, summary.fast_timing, representative)
        written += [write_bytes_atomically(out_dir / image.path, image.data) for image in images]
    video_note = None
    if render:
        with clock.stage("render"):
            video, video_note = _video(study, representative, out_dir, say)
        if video is not None:
            images.append(video)
            written.append(out_dir / video.path)
    with clock.stage("report"):
        blocks = report_blocks(study.settings(), rows, summary, representative, images, video_note,
                               mujoco.__version__, sections)
        written.append(write_atomically(out_dir / "report.md", markdown(blocks)))
        title = f"zonetraj study: {study.robot.name}, {summary.pairs} pairs"
        written.append(write_atomically(out_dir / "report.html", html_document(blocks, title)))
    return written


def _figures(study: Study, rows: list[dict], fast_timing: str | None, representative: str | None) -> list[Image]:
    images = []
    if representative is not None:
        comparison = study.comparisons[[p.name for p in study.pairs].index(representative)]
        images += [Image("figures/paths.png", png_bytes(paths_figure(comparison, f"pair {representative}: paths over "
                                                                                  "the zone (green)")),
                         f"Pair {representative}: every mode's path on the zone map (left; the map's title says "
                         "whether it is the whole zone or a slice of it) and its distance to the zone's boundary "
                         "over time (right; below 0: in the zone, for any number of zone joints)."),
                   Image("figures/motion.png", png_bytes(motion_figure(comparison, EQUAL_DURATION)),
                         f"Pair {representative}: q(t) and the applied τ(t) of every mode's equal-duration law in "
                         "MuJoCo.")]
    images += [Image("figures/distributions.png", png_bytes(distributions_figure(rows, fast_timing)),
                     "Energy at T and time-optimal durations per mode, over the pairs (box: quartiles)."),
               Image("figures/ratios.png", png_bytes(ratios_figure(rows)),
                     "inside's energy over each other mode's, per pair (below 1: inside used less).")]
    return images


def _video(study: Study, representative: str | None, out_dir: Path,
           say: Callable[[str], None]) -> tuple[Image | None, str | None]:
    """The GIF of the representative pair's inside and outside equal-duration laws, or why not."""
    if representative is None:
        return None, "No video: no pair to show."
    comparison = study.comparisons[[p.name for p in study.pairs].index(representative)]
    done = {mode: r for mode in VIDEO_MODES if (r := comparison.result(mode).law(EQUAL_DURATION)) is not None
            and r.law is not None}
    if not done:
        return None, f"No video: pair {representative} has no inside or outside law."
    # Labelled by the modes' names (render_laws takes any labels).
    laws: list[tuple[str, Path]] = [(mode, out_dir / law_path(representative, mode, EQUAL_DURATION))
                                    for mode in done]
    overlays: dict[str, Overlay] = {mode: Overlay.of(r.track, study.zone, MODE_COLOURS[mode])
                                    for mode, r in done.items() if r.track is not None}
    say(f"rendering {', '.join(label for label, _ in laws)} of pair {representative}")
    result = render_laws(study.robot, laws, out_dir / VIDEO, marked_lowest(overlays) if overlays else None)
    if result.path is None:
        say(f"--render: no video: {result.reason}")
        return None, f"No video: {result.reason}."
    caption = (f"Pair {representative}: the arm following the {' and the '.join(label for label, _ in laws)} law "
               f"side by side, at the pair's T (MuJoCo's renderer, MUJOCO_GL={result.backend}); each panel shows "
               "the time, the energy spent so far (MuJoCo's applied τ·q̇; \"lowest\": the cheaper motion) and "
               "whether the arm is in the zone.")
    return Image(VIDEO, result.path.read_bytes(), caption), None
