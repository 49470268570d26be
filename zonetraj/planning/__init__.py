"""Path planning: a CasADi NLP solved by IPOPT for a rest-to-rest motion inside, free of or
outside the zone, optimal for energy, effort or time under the arm's limits; its result, the
:class:`Plan`. Figures: :mod:`zonetraj.planning.plots` (imports matplotlib)."""

from zonetraj.planning.bspline import BSplineMotion
from zonetraj.planning.hermite_simpson import Knots
from zonetraj.planning.objectives import Objective
from zonetraj.planning.options import (
    MODES,
    NEEDS_DURATION,
    OBJECTIVES,
    REPRESENTATIONS,
    SCALING_PARTS,
    STARTS,
    ZONE_MODES,
    Mode,
    ObjectiveName,
    ObjectiveOptions,
    PlanOptions,
    Representation,
    ScalingPart,
    SolverOptions,
    Start,
    TranscriptionOptions,
    ZoneModeOptions,
)
from zonetraj.planning.planner import (
    default_intervals,
    objective_value,
    plan,
    shortest_naive_duration,
    straight_line,
    straight_line_knots,
)
from zonetraj.planning.result import Motion, Plan, TimeLaw
from zonetraj.planning.zone_modes import ZoneConstraint

__all__ = ["MODES", "NEEDS_DURATION", "OBJECTIVES", "REPRESENTATIONS", "SCALING_PARTS", "STARTS", "ZONE_MODES",
           "BSplineMotion", "Knots", "Mode", "Motion", "Objective", "ObjectiveName", "ObjectiveOptions", "Plan",
           "PlanOptions", "Representation", "ScalingPart", "SolverOptions", "Start", "TimeLaw",
           "TranscriptionOptions", "ZoneConstraint", "ZoneModeOptions", "default_intervals", "objective_value",
           "plan", "shortest_naive_duration", "straight_line", "straight_line_knots"]
