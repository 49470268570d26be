"""The choices the laws offer, importable without toppra or Ruckig (the command line lists
them before it imports anything heavy)."""

from __future__ import annotations

from typing import Literal, get_args

# How a plan is timed: time-optimal on its path (TOPPRA), jerk-limited along it (Ruckig), or
# the planner's own time law.
Timing = Literal["toppra", "ruckig", "nlp"]
TIMINGS: tuple[Timing, ...] = get_args(Timing)
# Largest joint-space distance (rad and m mixed) the Ruckig law may keep from the path by default.
DEFAULT_DEVIATION_TOLERANCE = 1e-3
