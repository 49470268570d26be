"""The B-spline planner's energy guard (issue 12): on 20 seeded pairs inside rpr3's zone, its dense
energy is within +0.5 % of Hermite–Simpson's (the planner before it, N = 50) in the median and
+2 % at worst, in modes inside and free, at twice each pair's shortest straight-line duration."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.model import Limits
from zonetraj.planning import TranscriptionOptions, plan, shortest_naive_duration
from zonetraj.zones import pairs_in_zone

PAIRS, SEED = 20, 7
MEDIAN_EXCESS, WORST_EXCESS = 0.005, 0.02


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["inside", "free"])
def test_bspline_energy_is_within_the_guard_of_hermite_simpson(rpr3, rpr3_zone, mode):
    limits = Limits.for_robot(rpr3)
    excess = []
    for start, goal in pairs_in_zone(rpr3, rpr3_zone, PAIRS, SEED):
        duration_s = 2 * shortest_naive_duration(rpr3, start, goal, limits)
        energies = [plan(rpr3, start, goal, zone=rpr3_zone, mode=mode, duration_s=duration_s,
                         transcription=TranscriptionOptions(representation=representation)).energy_J
                    for representation in ("bspline", "hermite_simpson")]
        excess.append(energies[0] / energies[1] - 1)
    assert np.median(excess) <= MEDIAN_EXCESS, f"median excess {np.median(excess):+.2%}"
    assert max(excess) <= WORST_EXCESS, f"worst excess {max(excess):+.2%} (pair {int(np.argmax(excess))})"
