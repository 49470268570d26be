"""The comparison study: start/goal pairs, each planned inside, free of and outside the zone, as
the naive straight line and as the straight line with energy-optimal timing, at one duration per
pair; each plan timed (its own equal-duration law, and time-optimal), each law replayed in
MuJoCo; the rows of metrics.csv, their summary and verdicts, and the report. Writing the
results with their figures: :mod:`zonetraj.study.outputs` (imports matplotlib)."""

from zonetraj._core.lazy import lazy_exports

# Imported on first use, so reading a pairs file does not wait for the planner, the laws and MuJoCo.
__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "zonetraj.study.comparison": ("DEFAULT_TIMINGS", "DURATION_FACTOR", "Comparison", "Failure", "LawResult",
                                  "ModeResult", "compare_modes", "free_plan", "metrics_row", "pair_duration",
                                  "run_mode"),
    "zonetraj.study.observer": ("LoggingObserver", "StageTimes", "StudyObserver", "StudyStage"),
    "zonetraj.study.metrics": ("metrics_csv", "read_metrics", "rows_csv"),
    "zonetraj.study.pairs": ("Pair", "default_endpoints", "draw_pairs", "pairs_csv", "read_pairs"),
    "zonetraj.study.study": ("COLUMNS", "Study", "run_study"),
    "zonetraj.study.summary": ("StudySummary", "representative_pair", "summarize", "verdicts"),
})
