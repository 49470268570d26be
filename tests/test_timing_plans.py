"""Motion laws on the planner's paths: TOPPRA agrees with the NLP's minimum time on the same
path, and the laws of ``inside`` plans stay inside the real zone."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.limits import Limits
from zonetraj.planning import plan
from zonetraj.timing import ruckig_law, toppra_law
from zonetraj.zones import analyze

ENDPOINTS = {"free": ([0.5, -0.3, -1.0], [2.5, 0.3, 1.0]),
             "inside": ([0.5, -0.45, 0.0], [2.5, 0.45, 0.0])}  # along the rpr3 zone's q3 = 0 band


@pytest.fixture(scope="module")
def zone(rpr3):
    return analyze(rpr3).zone


def min_time(robot, zone, mode):
    start, goal = ENDPOINTS[mode]
    return plan(robot, np.array(start), np.array(goal), zone=zone, mode=mode, objective="time",
                limits=Limits.for_robot(robot))


@pytest.fixture(scope="module")
def inside_plan(rpr3, zone):
    return min_time(rpr3, zone, "inside")


@pytest.fixture(scope="module", params=sorted(ENDPOINTS))
def min_time_plan(request, rpr3, zone, inside_plan):
    return inside_plan if request.param == "inside" else min_time(rpr3, zone, request.param)


@pytest.mark.parametrize("margin", [0.0, 0.01])
def test_toppra_duration_equals_the_nlp_minimum_time_within_2_percent(rpr3, zone, min_time_plan, margin):
    limits = Limits.for_robot(rpr3)
    law = toppra_law(rpr3, min_time_plan.path, limits, zone=zone if min_time_plan.mode == "inside" else None,
                     margin=margin)
    report = law.check(rpr3, limits)
    assert report.ok, report.summary()
    assert law.info["unrounded_duration"] == pytest.approx(min_time_plan.duration_s, rel=0.02)


def test_laws_of_inside_plans_stay_inside_the_zone(rpr3, zone, inside_plan):
    limits = Limits.for_robot(rpr3)
    assert not zone.contains(np.array([1.0, 0.0, 0.5]))  # the zone is a proper subset: the check can fail
    for law in (toppra_law(rpr3, inside_plan.path, limits, zone=zone),
                ruckig_law(rpr3, inside_plan.path, limits, zone=zone)):
        report = law.check(rpr3, limits, zone)
        assert report.ok, report.summary()
        assert report["zone"].ok and zone.contains(law.q).all()
