"""The search on a known landscape: the candidates' plans replaced by a quadratic energy with
its minimum inside the region between grid points, so the refinement must beat the grid's best,
stay within the region and plan no more than the budget."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from zonetraj.layout.candidates import blank_row, row_pose
from zonetraj.layout.search import search_layout

LOWEST = np.array([0.03, -0.02])  # x, y m: between the grid's points


def _energy(row):
    return 1.0 + float(np.sum((np.array([row["x"], row["y"]]) - LOWEST) ** 2))


def _fake_plans(requests):
    """Every candidate reached, its energy the quadratic's."""
    return [dict(blank_row(row_pose(r), 0.0), reachable=True, planned=True, cycle_energy_J=_energy(r), cycle_time_s=1.0)
            for r in requests]


@pytest.mark.parametrize("budget", [9, 16])
def test_the_refinement_beats_the_grid_within_the_budget(context, budget):
    ranges = np.array([[0.0, 0.1], [-0.1, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    layout = dataclasses.replace(context.layout, ranges=ranges, grid=(3, 3, 1, 1, 1, 1), budget=budget)
    rows = search_layout(layout, _fake_plans)
    planned = [r for r in rows if r["planned"]]  # the given pose (0, 0, 0) is a grid point: in the budget
    assert len({(r["x"], r["y"]) for r in planned}) == len(planned) <= budget
    grid_best = min(r["cycle_energy_J"] for r in rows if r["on_grid"])
    refined = [r for r in rows if r["source"] == "refine"]
    assert all(0.0 <= r["x"] <= 0.1 and -0.1 <= r["y"] <= 0.0 and r["yaw_deg"] == 0.0 for r in refined)
    if budget == 9:  # the grid takes it all
        assert not refined
    else:
        assert min(r["cycle_energy_J"] for r in refined) < grid_best
