"""A plan's iterations and IPOPT time count every solve of it (issue 23 part 4), the failed
B-spline solve before a Hermite–Simpson fallback included."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from zonetraj.planning import PlanOptions, TranscriptionOptions, plan, planner

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])


def recording(monkeypatch: pytest.MonkeyPatch, name: str, solves: list, fail: bool = False) -> None:
    """Replace planner.``name`` by a wrapper appending each solution to ``solves`` (failed if ``fail``)."""
    solve = getattr(planner, name)

    def wrapper(*args, **kwargs):
        result = solve(*args, **kwargs)
        solution = result[0] if isinstance(result, tuple) else result
        solves.append(solution)
        if not fail:
            return result
        failed = dataclasses.replace(solution, success=False, status="Restoration_Failed")
        return (failed, *result[1:]) if isinstance(result, tuple) else failed

    monkeypatch.setattr(planner, name, wrapper)


def test_a_hermite_simpson_fallback_counts_the_failed_b_splines_solves(rpr3, monkeypatch):
    bspline, hermite_simpson = [], []
    recording(monkeypatch, "solve_bspline", bspline, fail=True)
    recording(monkeypatch, "_solve_hermite_simpson", hermite_simpson)
    result = plan(rpr3, START, GOAL, mode="free", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=30)))
    assert result.representation == "hermite_simpson" and "after the B-spline failed" in result.start_from
    assert len(bspline) == 1 and bspline[0].iterations > 0 and hermite_simpson
    solves = bspline + hermite_simpson
    assert result.iterations == sum(s.iterations for s in solves)
    assert result.wall_time_s == pytest.approx(sum(s.wall_time_s for s in solves), rel=1e-12)
