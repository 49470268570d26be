"""Motion laws on the planner's paths: TOPPRA agrees with the NLP's minimum time on the same
path, the laws of ``inside`` plans stay inside the real zone, and every successful plan's own
(nlp) law passes its check."""

from __future__ import annotations

import importlib.util
import json
import sys

import numpy as np
import pytest

from tests.documented import ROOT, markdown_table, numbers
from zonetraj.errors import InputError
from zonetraj.laws import plan_law, ruckig_law, toppra_law
from zonetraj.laws.checks import LIMIT_RTOL
from zonetraj.laws.options import DEFAULT_DEVIATION_TOLERANCE
from zonetraj.model import Limits
from zonetraj.planning import PlanOptions, plan
from zonetraj.study import Pair, draw_pairs

ENDPOINTS = {"free": ([0.5, -0.3, -1.0], [2.5, 0.3, 1.0]),
             "inside": ([0.5, -0.45, 0.0], [2.5, 0.45, 0.0])}  # along the rpr3 zone's q3 = 0 band
# Fresh durations against the record (docs/runs/README.md gives the measured spread): the NLP's
# minimum time and TOPPRA's on its path, and Ruckig's, which follows the path's curvature more
# closely (measured 1.317 s on an Intel Xeon, 1.347 s on an AMD EPYC: 2.3 %).
TIMING_RTOL = 0.02
RUCKIG_RTOL = 0.05


def min_time(robot, rpr3_zone, mode):
    start, goal = ENDPOINTS[mode]
    return plan(robot, np.array(start), np.array(goal), zone=rpr3_zone, mode=mode, objective="time",
                options=PlanOptions(limits=Limits.for_robot(robot)))


@pytest.fixture(scope="module")
def inside_plan(rpr3, rpr3_zone):
    return min_time(rpr3, rpr3_zone, "inside")


@pytest.fixture(scope="module", params=sorted(ENDPOINTS))
def min_time_plan(request, rpr3, rpr3_zone, inside_plan):
    return inside_plan if request.param == "inside" else min_time(rpr3, rpr3_zone, request.param)


@pytest.mark.parametrize("margin", [0.0, 0.01])
def test_toppra_duration_equals_the_nlp_minimum_time_within_2_percent(rpr3, rpr3_zone, min_time_plan, margin):
    limits = Limits.for_robot(rpr3)
    law = toppra_law(rpr3, min_time_plan.path, limits, zone=rpr3_zone if min_time_plan.mode == "inside" else None,
                     margin=margin)
    report = law.check(rpr3, limits)
    assert report.ok, report.summary()
    assert law.info["unrounded_duration"] == pytest.approx(min_time_plan.duration_s, rel=0.02)


def test_the_timing_table_of_laws_md_is_what_these_plans_give(rpr3, rpr3_zone, min_time_plan):
    """The plans and laws of scripts/examples/compare_timing.py (its endpoints are ENDPOINTS)
    against their record, docs/runs/laws/timing.json, which the table prints
    (tests/study/test_documented.py checks that). The plans are local optima of IPOPT whose last
    bits differ between machines; how much that moves each duration was measured (docs/runs/README.md)."""
    limits, mode = Limits.for_robot(rpr3), min_time_plan.mode
    zone = rpr3_zone if mode == "inside" else None
    recorded = json.loads((ROOT / "docs" / "runs" / "laws" / "timing.json").read_text())["plans"][mode]
    line = next(row for row in markdown_table("docs/laws.md", "| plan | NLP s |") if row["plan"].startswith(mode))
    start, goal = (np.array([float(x.replace("−", "-")) for x in numbers(end)]) for end in line["plan"].split("→"))
    assert np.array_equal(start, ENDPOINTS[mode][0]) and np.array_equal(goal, ENDPOINTS[mode][1])
    assert [recorded["start"], recorded["goal"]] == list(ENDPOINTS[mode])
    exact, default = (toppra_law(rpr3, min_time_plan.path, limits, zone=zone, margin=m) for m in (0.0, 0.01))
    jerk_limited = ruckig_law(rpr3, min_time_plan.path, limits, zone=zone)
    for key, value, rtol in (("nlp_s", min_time_plan.duration_s, TIMING_RTOL),
                             ("toppra_margin_0_s", exact.info["unrounded_duration"], TIMING_RTOL),
                             ("toppra_margin_1_s", default.info["unrounded_duration"], TIMING_RTOL),
                             ("ruckig_s", jerk_limited.duration_s, RUCKIG_RTOL)):
        assert value == pytest.approx(recorded[key], rel=rtol), f"{mode} {key}"
    # Ruckig's deviation is what its tolerance allows, not a number of the record.
    assert jerk_limited.info["max_deviation"] <= DEFAULT_DEVIATION_TOLERANCE


def test_laws_of_inside_plans_stay_inside_the_zone(rpr3, rpr3_zone, inside_plan):
    limits = Limits.for_robot(rpr3)
    assert not rpr3_zone.contains(np.array([1.0, 0.0, 0.5]))  # the zone is a proper subset: the check can fail
    for law in (toppra_law(rpr3, inside_plan.path, limits, zone=rpr3_zone),
                ruckig_law(rpr3, inside_plan.path, limits, zone=rpr3_zone)):
        report = law.check(rpr3, limits, rpr3_zone)
        assert report.ok, report.summary()
        assert report["zone"].ok and rpr3_zone.contains(law.q).all()


def test_nlp_law_samples_the_plans_own_motion(rpr3, rpr3_zone, inside_plan):
    law = plan_law(rpr3, inside_plan, "nlp", zone=rpr3_zone)
    assert law.duration_s == pytest.approx(np.ceil(inside_plan.duration_s / 1e-3) * 1e-3, abs=1e-12)
    _, q, _, _ = inside_plan.motion.evaluate(np.array([0.0, inside_plan.duration_s]))
    assert np.allclose(law.q[[0, -1]], q, atol=1e-12)
    report = law.check(rpr3, zone=rpr3_zone)
    # the NLP holds its limits at the collocation points and within 2 % between them (plan's dense tolerance)
    assert all(f.ok for f in report.findings if "limits" not in f.name), report.summary()
    assert max(report[name].worst for name in ("velocity limits", "acceleration limits", "effort limits")) <= 1.02


@pytest.mark.parametrize("timing", ["toppra", "ruckig"])
def test_plan_law_retimes_the_plans_path_inside_its_zone(rpr3, rpr3_zone, inside_plan, timing):
    law = plan_law(rpr3, inside_plan, timing, zone=rpr3_zone)
    assert law.method == timing and law.zone["alpha"] == rpr3_zone.alpha
    assert law.check(rpr3, zone=rpr3_zone).ok


def test_plan_law_rejects_unknown_timings(rpr3, inside_plan):
    with pytest.raises(InputError, match="timing 'fast' is not one of toppra, ruckig, nlp"):
        plan_law(rpr3, inside_plan, "fast")


def _stress_laws():
    """scripts/stress_laws.py as a module: its cases and their checks are the test's."""
    spec = importlib.util.spec_from_file_location("stress_laws", ROOT / "scripts" / "stress_laws.py")
    module = sys.modules.setdefault(spec.name, importlib.util.module_from_spec(spec))
    spec.loader.exec_module(module)
    return module


README_START, README_GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])


def test_readmes_example_plan_gives_an_nlp_law_that_passes_its_check(rpr3, rpr3_zone):
    result = plan(rpr3, README_START, README_GOAL, zone=rpr3_zone, mode="inside", objective="energy", duration_s=2.0)
    law = plan_law(rpr3, result, "nlp", zone=rpr3_zone)  # raises SolverError if its check fails
    assert law.check(rpr3, zone=rpr3_zone).ok
    assert np.abs(law.tau / law.limits.effort).max() <= 1 + LIMIT_RTOL


def test_every_successful_plan_of_these_pairs_modes_and_durations_gives_an_nlp_law_that_passes(rpr3, rpr3_zone):
    """README's pair in every mode at 1.3, 2 and 4× its shortest T, and three drawn pairs in every
    mode, each at one of those durations in turn; scripts/stress_laws.py runs many more."""
    stress = _stress_laws()
    readme = Pair("readme", README_START, README_GOAL)
    results = stress.outcomes(rpr3, rpr3_zone, [readme])
    drawn = draw_pairs(rpr3, rpr3_zone, 3, seed=1)
    results += [outcome for pair, factor in zip(drawn, stress.FACTORS)
                for outcome in stress.outcomes(rpr3, rpr3_zone, [pair], factors=(factor,))]
    assert len(results) == len(stress.MODES) * (len(stress.FACTORS) + len(drawn))
    planned = [r for r in results if r.planned]
    assert planned and [r for r in planned if r.law_failure is not None] == []
