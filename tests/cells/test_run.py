"""The energy-optimal split's re-plans (zonetraj.cells.run.replan_at): a front's own plan where
the split's T is one of its plans' durations, else an energy plan at T warm from the front."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.cells.front import FrontOptions, energy_time_front
from zonetraj.cells.run import SAME_DURATION, replan_at
from zonetraj.planning import PlanOptions

PAIR = (np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5]))


@pytest.fixture(scope="module")
def front(rpr3):
    return energy_time_front(rpr3, *PAIR, None, "free", front=FrontOptions(points=2, recheck=0))


def test_a_front_duration_reuses_its_plan(rpr3, front):
    for duration, kept in [(front.minimum_duration_s, front.time_optimal), *((p.duration_s, p.plan) for p in
                                                                              front.points)]:
        assert replan_at(rpr3, None, "free", *PAIR, front, duration * (1 + SAME_DURATION / 2), PlanOptions()) is kept


def test_another_duration_is_planned_for_energy_at_it(rpr3, front):
    first, last = front.points
    T = (first.duration_s + last.duration_s) / 2
    planned = replan_at(rpr3, None, "free", *PAIR, front, T, PlanOptions())
    assert planned.objective == "energy" and planned.duration_s == pytest.approx(T, rel=1e-12)
    assert last.energy_J * (1 - 2e-3) <= planned.energy_J <= first.energy_J * (1 + 2e-3)  # the front's order
