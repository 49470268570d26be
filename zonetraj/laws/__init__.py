"""Motion laws: a path timed for a controller — time-optimal (TOPPRA) or jerk-limited (Ruckig),
or a plan's own time law — sampled at a fixed period as t, q, q̇, q̈, τ, checked, and written
as CSV + JSON. Figures: :mod:`zonetraj.laws.plots` (imports matplotlib)."""

from zonetraj.laws.checks import Finding, LawCheck, check_law
from zonetraj.laws.files import load_law
from zonetraj.laws.from_plans import TIMINGS, Timing, nlp_law, plan_law
from zonetraj.laws.interpolation import JointPath, interpolate_path
from zonetraj.laws.jerk_limited import DEFAULT_DEVIATION_TOLERANCE, ruckig_law
from zonetraj.laws.law import MotionLaw, csv_header
from zonetraj.laws.time_optimal import PathTiming, toppra_law, toppra_timing

__all__ = ["DEFAULT_DEVIATION_TOLERANCE", "Finding", "JointPath", "LawCheck", "MotionLaw", "PathTiming", "TIMINGS",
           "Timing", "check_law", "csv_header", "interpolate_path", "load_law", "nlp_law", "plan_law", "ruckig_law",
           "toppra_law", "toppra_timing"]
