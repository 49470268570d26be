"""The comparison study: start/goal pairs, each planned inside, free of and outside the zone, as
the naive straight line and as the straight line with energy-optimal timing, at one duration per
pair; each plan timed (its own equal-duration law, and time-optimal), each law replayed in
MuJoCo; the rows of metrics.csv, their summary and verdicts, and the report. Writing the
results with their figures: :mod:`zonetraj.study.outputs` (imports matplotlib)."""

from zonetraj.study.comparison import (DEFAULT_TIMINGS, DURATION_FACTOR, Comparison, Failure, LawResult, ModeResult,
                                       compare_modes, metrics_row)
from zonetraj.study.metrics import metrics_csv, read_metrics
from zonetraj.study.pairs import Pair, default_endpoints, draw_pairs, pairs_csv, read_pairs
from zonetraj.study.study import COLUMNS, Study, run_study
from zonetraj.study.summary import StudySummary, representative_pair, summarize, verdicts

__all__ = ["COLUMNS", "DEFAULT_TIMINGS", "DURATION_FACTOR", "Comparison", "Failure", "LawResult", "ModeResult", "Pair",
           "Study", "StudySummary", "compare_modes", "default_endpoints", "draw_pairs", "metrics_csv", "metrics_row",
           "pairs_csv", "read_metrics", "read_pairs", "representative_pair", "run_study", "summarize", "verdicts"]
