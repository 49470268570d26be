"""scripts/benchmarks/bench_anchors.py without Crocoddyl: its one evaluator of every solver's
motion (MuJoCo's τ, the energy, the limits' use) on a zonetraj plan, its grid, and the one-line
error when Crocoddyl is missing."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from zonetraj.model import Limits
from zonetraj.planning import plan
from zonetraj.study import draw_pairs, pair_duration

ROOT = Path(__file__).resolve().parents[2]


def _bench():
    spec = importlib.util.spec_from_file_location("bench_anchors", ROOT / "scripts" / "benchmarks" / "bench_anchors.py")
    module = sys.modules.setdefault(spec.name, importlib.util.module_from_spec(spec))
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def free_plan(rpr3, rpr3_zone):
    """rpr3's first drawn pair planned free for minimum energy at the study's T, and its limits."""
    pair = draw_pairs(rpr3, rpr3_zone, 1, seed=0)[0]
    limits = Limits.for_robot(rpr3)
    duration_s = pair_duration(rpr3, pair.start, pair.goal, limits)
    return plan(rpr3, pair.start, pair.goal, rpr3_zone, "free", "energy", duration_s=duration_s), limits


def test_the_evaluator_gives_the_plans_energy_and_effort_on_its_own_samples(rpr3, free_plan):
    """On the plan's dense samples MuJoCo's τ is the planner's dynamics' (rpr3 has no friction, so
    they agree to rounding): the same energy and peak effort."""
    bench = _bench()
    result, limits = free_plan
    evaluation = bench.evaluate(rpr3, limits, *result.motion.evaluate(result.dense.t))
    assert evaluation.energy_J == pytest.approx(result.energy_J, rel=1e-9)
    assert evaluation.use["τ"] == pytest.approx((np.abs(result.dense.tau) / limits.effort).max(), rel=1e-9)


def test_the_evaluator_energy_on_the_knot_grid_is_the_plans_within_the_sampling_error(rpr3, free_plan):
    """On the bench's grid (100 knots × 10) and on the plan's dense samples the trapezoid rule
    errs differently; each error is estimated by halving that grid's step (the trapezoid's error
    falls 4× a halving: error ≈ 4/3 of the change), and the two energies agree within twice
    the sum."""
    bench = _bench()
    result, limits = free_plan
    energy = lambda t: bench.evaluate(rpr3, limits, *result.motion.evaluate(t)).energy_J
    T = result.duration_s
    grid, finer = energy(bench.knot_grid(T, 100, 10)), energy(bench.knot_grid(T, 100, 20))
    dense = result.dense.t
    own, halved = energy(dense), energy(np.sort(np.concatenate([dense, (dense[1:] + dense[:-1]) / 2])))
    tolerance = 2 * 4 / 3 * (abs(grid - finer) + abs(own - halved))
    assert 0 < tolerance < 1e-3 * result.energy_J
    assert abs(grid - result.energy_J) <= tolerance


def test_the_limit_use_follows_the_motion_played_twice_as_fast(rpr3, free_plan):
    """The plan keeps its limits (to the planner's tolerance, 1e-6 of each); the same path in half
    the time has twice its q̇, four times its q̈ and the same joint range use."""
    bench = _bench()
    result, limits = free_plan
    t, q, qd, qdd = result.motion.evaluate(bench.knot_grid(result.duration_s, 100, 10))
    kept = bench.evaluate(rpr3, limits, t, q, qd, qdd)
    assert kept.worst_violation <= 1e-6
    fast = bench.evaluate(rpr3, limits, t / 2, q, 2 * qd, 4 * qdd)
    assert fast.use["range"] == kept.use["range"]
    assert fast.use["q̇"] == pytest.approx(2 * kept.use["q̇"], rel=1e-12)
    assert fast.use["q̈"] == pytest.approx(4 * kept.use["q̈"], rel=1e-12)
    assert fast.worst_violation > 1
    assert fast.worst_violation == pytest.approx(max(fast.use.values()) - 1, rel=1e-12)


def test_the_knot_grid_holds_both_sides_of_every_interior_knot():
    bench = _bench()
    grid = bench.knot_grid(2.0, 4, 5)
    assert grid.shape == (4 * 6,) and grid[0] == 0 and grid[-1] == pytest.approx(2.0, rel=1e-15)
    assert np.all(np.diff(grid) >= 0)
    knots = np.linspace(0, 2.0, 5)[1:-1]
    assert [np.sum(np.isclose(grid, knot, rtol=0, atol=1e-15)) for knot in knots] == [2, 2, 2]


def test_without_crocoddyl_the_bench_names_the_extra_in_one_line(monkeypatch, capsys):
    bench = _bench()
    monkeypatch.setitem(sys.modules, "crocoddyl", None)  # import crocoddyl raises ImportError
    assert bench.main(["--arms", "ur5"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and 'pip install ".[anchors]"' in err
