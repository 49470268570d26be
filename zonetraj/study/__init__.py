"""The comparison study: one motion planned inside, free of and outside the zone and as the
naive straight line, each retimed into a motion law, side by side. Writing the results with
their figures: :mod:`zonetraj.study.outputs` (imports matplotlib)."""

from zonetraj.study.comparison import (DURATION_FACTOR, Comparison, Failure, ModeResult, compare_modes,
                                       default_endpoints)

__all__ = ["DURATION_FACTOR", "Comparison", "Failure", "ModeResult", "compare_modes", "default_endpoints"]
