"""Motion laws: a path timed for a controller — time-optimal (TOPPRA) or jerk-limited (Ruckig),
or a plan's own time law — sampled at a fixed period as t, q, q̇, q̈, τ, checked, written
as CSV + JSON, evaluated at any time, and exported as ROS's JointTrajectory (the files:
:mod:`zonetraj.laws.outputs`). Figures: :mod:`zonetraj.laws.plots` (imports matplotlib)."""

from zonetraj._core.lazy import lazy_exports

# Each name is imported from its module on first use: toppra (and with it matplotlib.pyplot)
# loads only when a law is timed, not when a law file is read or a command checks its input.
__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "zonetraj.laws.checks": ("Finding", "LawCheck", "check_law"),
    "zonetraj.laws.export": ("joint_trajectory",),
    "zonetraj.laws.files": ("load_law",),
    "zonetraj.laws.from_plans": ("nlp_law", "plan_law"),
    "zonetraj.laws.interpolation": ("JointPath", "interpolate_path"),
    "zonetraj.laws.jerk_limited": ("ruckig_law",),
    "zonetraj.laws.law": ("LawState", "MotionLaw", "csv_header"),
    "zonetraj.laws.options": ("DEFAULT_DEVIATION_TOLERANCE", "TIMINGS", "Timing"),
    "zonetraj.laws.outputs": ("write_joint_trajectory",),
    "zonetraj.laws.time_optimal": ("PathTiming", "toppra_law", "toppra_timing"),
})
