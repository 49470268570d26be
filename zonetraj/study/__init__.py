"""The comparison study: start/goal pairs, each planned inside, free of and outside the zone, as
the naive straight line and as the straight line with energy-optimal timing, at one duration per
pair; each plan timed (its own equal-duration law, and time-optimal), each law replayed in
MuJoCo; the rows of metrics.csv, their summary and verdicts, and the report. The settings they
share: :class:`StudyOptions`. Writing the results with their figures (``write_study``, from
:mod:`zonetraj.study.outputs`) imports matplotlib, on first use only."""

from typing import TYPE_CHECKING

from zonetraj._core.lazy import lazy_exports

if TYPE_CHECKING:  # the names' types, for type checkers (lazy_exports' __getattr__ returns Any)
    from zonetraj.study.comparison import (
        Comparison,
        Failure,
        LawResult,
        ModeResult,
        compare_modes,
        free_plan,
        metrics_row,
        pair_duration,
        run_mode,
    )
    from zonetraj.study.controls import (
        ControlPairs,
        RegionEffect,
        control_verdicts,
        controls_blocks,
        draw_control_pairs,
        region_effects,
    )
    from zonetraj.study.document import Block, Bullets, Heading, Image, Paragraph, Table, html_document, markdown
    from zonetraj.study.metrics import metrics_csv, read_metrics, rows_csv
    from zonetraj.study.observer import LoggingObserver, StageTimes, StudyObserver, StudyStage, stage_label
    from zonetraj.study.options import DEFAULT_TIMINGS, DURATION_FACTOR, StudyOptions
    from zonetraj.study.outputs import write_law, write_plan, write_study
    from zonetraj.study.pairs import (
        DEFAULT_PAIRS,
        DEFAULT_SEED,
        LONG_ARM_JOINTS,
        LONG_ARM_PAIRS,
        MIN_PAIR_DISTANCE,
        Pair,
        default_endpoints,
        default_pair_count,
        draw_pairs,
        drawn_source,
        pair_names,
        pairs_csv,
        read_pairs,
    )
    from zonetraj.study.placement_outputs import write_placements
    from zonetraj.study.placements import MatchedMotion, PlacementStudy, draw_motions, run_placements
    from zonetraj.study.report import failure_table, report_blocks, spread_cell
    from zonetraj.study.study import COLUMNS, Study, run_study
    from zonetraj.study.summary import (
        Ratio,
        Spread,
        StudySummary,
        energy_sentence,
        representative_pair,
        summarize,
        verdicts,
    )

# Written out for linters, type checkers and ``import *`` (each is also imported above for them);
# tests/core/test_package.py checks that it names exactly the lazy exports below.
__all__ = ["COLUMNS", "DEFAULT_PAIRS", "DEFAULT_SEED", "DEFAULT_TIMINGS", "DURATION_FACTOR", "LONG_ARM_JOINTS",
           "LONG_ARM_PAIRS", "MIN_PAIR_DISTANCE", "Block", "Bullets", "Comparison", "ControlPairs", "Failure",
           "Heading", "Image", "LawResult", "LoggingObserver", "MatchedMotion", "ModeResult", "Pair", "Paragraph",
           "PlacementStudy", "Ratio", "RegionEffect", "Spread", "StageTimes", "Study", "StudyObserver", "StudyOptions",
           "StudyStage", "StudySummary", "Table", "compare_modes", "control_verdicts", "controls_blocks",
           "default_endpoints", "default_pair_count", "draw_control_pairs", "draw_motions", "draw_pairs",
           "drawn_source", "energy_sentence", "failure_table", "free_plan", "html_document", "markdown", "metrics_csv",
           "metrics_row", "pair_duration", "pair_names", "pairs_csv", "read_metrics", "read_pairs", "region_effects",
           "report_blocks", "representative_pair", "rows_csv", "run_mode", "run_placements", "run_study", "spread_cell",
           "stage_label", "summarize", "verdicts", "write_law", "write_placements", "write_plan", "write_study"]
# Imported on first use, so reading a pairs file does not wait for the planner, the laws and MuJoCo.
__getattr__, __dir__ = lazy_exports(__name__, {
    "zonetraj.study.comparison": ("Comparison", "Failure", "LawResult", "ModeResult", "compare_modes", "free_plan",
                                  "metrics_row", "pair_duration", "run_mode"),
    "zonetraj.study.controls": ("ControlPairs", "RegionEffect", "control_verdicts", "controls_blocks",
                                "draw_control_pairs",
                                "region_effects"),
    "zonetraj.study.document": ("Block", "Bullets", "Heading", "Image", "Paragraph", "Table", "html_document",
                                "markdown"),
    "zonetraj.study.observer": ("LoggingObserver", "StageTimes", "StudyObserver", "StudyStage", "stage_label"),
    "zonetraj.study.metrics": ("metrics_csv", "read_metrics", "rows_csv"),
    "zonetraj.study.options": ("DEFAULT_TIMINGS", "DURATION_FACTOR", "StudyOptions"),
    "zonetraj.study.outputs": ("write_law", "write_plan", "write_study"),
    "zonetraj.study.pairs": ("DEFAULT_PAIRS", "DEFAULT_SEED", "LONG_ARM_JOINTS", "LONG_ARM_PAIRS", "MIN_PAIR_DISTANCE",
                             "Pair", "default_endpoints", "default_pair_count", "draw_pairs", "drawn_source",
                             "pair_names", "pairs_csv", "read_pairs"),
    "zonetraj.study.placements": ("MatchedMotion", "PlacementStudy", "draw_motions", "run_placements"),
    "zonetraj.study.placement_outputs": ("write_placements",),
    "zonetraj.study.report": ("failure_table", "report_blocks", "spread_cell"),
    "zonetraj.study.study": ("COLUMNS", "Study", "run_study"),
    "zonetraj.study.summary": ("Ratio", "Spread", "StudySummary", "energy_sentence", "representative_pair",
                               "summarize", "verdicts"),
})[1:]
