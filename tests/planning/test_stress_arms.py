"""scripts/stress_arms.py on rpr3: its cases report the plans they ran, and --from-free starts
inside and outside from the pair's free plan."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np

import zonetraj
from zonetraj.model import Limits
from zonetraj.planning import SolverOptions, TranscriptionOptions
from zonetraj.study import draw_pairs, pair_duration

ROOT = Path(__file__).resolve().parents[2]


def _stress_arms():
    spec = importlib.util.spec_from_file_location("stress_arms", ROOT / "scripts" / "stress_arms.py")
    module = sys.modules.setdefault(spec.name, importlib.util.module_from_spec(spec))
    spec.loader.exec_module(module)
    return module


def test_from_free_starts_the_zone_modes_from_the_free_plan_and_reports_each_plan(rpr3, rpr3_zone, monkeypatch):
    stress = _stress_arms()
    pair = draw_pairs(rpr3, rpr3_zone, 1, seed=3)[0]
    limits = Limits.for_robot(rpr3)
    settings = stress.Settings(2.0, TranscriptionOptions(intervals=20), SolverOptions(starts=("direct",)), True)
    calls = []
    real_plan = zonetraj.plan

    def recording(*args, **kwargs):
        calls.append((kwargs["mode"], kwargs["options"].guess, real_plan(*args, **kwargs)))
        return calls[-1][2]

    monkeypatch.setattr(zonetraj, "plan", recording)
    cases = stress.pair_cases(rpr3, rpr3_zone, limits, pair, ("inside", "free", "outside"), settings)
    assert [mode for mode, _, _ in calls] == ["free", "inside", "outside"]
    free = calls[0][2]
    assert calls[0][1] is None and calls[1][1] is free and calls[2][1] is free
    assert [c.mode for c in cases] == ["inside", "free", "outside"]
    by_mode = {mode: result for mode, _, result in calls}
    for case in cases:
        result = by_mode[case.mode]
        assert (case.status, case.iterations, case.energy_J) == (result.solver_status, result.iterations,
                                                                 result.energy_J)
        assert case.cpu_s > 0 and not case.failed
        assert result.duration_s == pair_duration(rpr3, pair.start, pair.goal, limits, 2.0)
    assert stress.summary(cases).startswith("3 cases, 0 failed; iterations median "
                                            f"{np.median([c.iterations for c in cases]):.0f}")
