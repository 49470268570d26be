"""Path planning: a CasADi NLP solved by IPOPT for a rest-to-rest motion inside, free of or
outside the zone, optimal for energy, effort or time under the arm's limits; its result, the
:class:`Plan`. Figures: :mod:`zonetraj.planning.plots` (imports matplotlib)."""

from zonetraj.planning.objectives import Objective
from zonetraj.planning.options import (MODES, NEEDS_DURATION, OBJECTIVES, ZONE_MODES, Mode, ObjectiveName,
                                       ObjectiveOptions, SolverOptions, TranscriptionOptions, ZoneModeOptions)
from zonetraj.planning.planner import objective_value, plan, shortest_naive_duration, straight_line_knots
from zonetraj.planning.result import Knots, Plan, TimeLaw
from zonetraj.planning.zone_modes import ZoneConstraint

__all__ = ["MODES", "NEEDS_DURATION", "OBJECTIVES", "ZONE_MODES", "Knots", "Mode", "Objective", "ObjectiveName",
           "ObjectiveOptions", "Plan", "SolverOptions", "TimeLaw", "TranscriptionOptions", "ZoneConstraint",
           "ZoneModeOptions", "objective_value", "plan", "shortest_naive_duration", "straight_line_knots"]
