"""A candidate's cheap stages against independent references: the IK's configuration puts the
tool, on the arm mounted at the candidate's pose in MuJoCo, on the cell's task point; the zone
share against the crossing of the zone's boundary found by bisection; the inertia predictor
against MuJoCo's mj_fullM."""

from __future__ import annotations

import dataclasses
import itertools

import mujoco
import numpy as np
import pytest

from tests.layout.conftest import HOME, PICK, POSE, Z
from tests.reference import mujoco_reference
from zonetraj.cells.points import resolve_points
from zonetraj.layout.candidates import assess, candidate_cell, predictors, rank_candidate
from zonetraj.model.kinematics import REACH_TOLERANCE_M
from zonetraj.model.mounting import Mounting, mounted_robot


def test_the_ik_reaches_the_point_on_the_arm_mounted_there(context, tmp_path):
    cell = candidate_cell(context.layout, POSE)
    q = resolve_points(cell, context.robot, context.zone)["pick"].q
    placed = Mounting(base_xyz=(POSE[0], POSE[1], Z), base_rpy=(0.0, 0.0, float(np.radians(POSE[2]))))
    model = mounted_robot("rpr3", placed, tmp_path / "placed.xml").mujoco_model()
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    tool = data.site("tool").xpos
    assert np.linalg.norm(tool - np.array(PICK)) <= REACH_TOLERANCE_M + 1e-5  # + the written model's 6 digits
    assert np.all((q >= context.robot.bounds[:, 0]) & (q <= context.robot.bounds[:, 1]))


def test_joint_valued_points_do_not_move_with_the_base(context):
    cell = candidate_cell(context.layout, POSE)
    assert cell.points["home"] == context.layout.cell.points["home"]
    assert cell.points["pick"].xyz != context.layout.cell.points["pick"].xyz


def test_a_point_out_of_reach_is_a_row_with_the_reason(context):
    row = assess(context, np.array([5.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    assert row["reachable"] is False and row["zone_share"] is None
    assert "[points.pick] xyz" in row["reason"] and "cannot reach" in row["reason"]
    assert str(context.layout.cell.path) not in row["reason"]


def _crossing(zone, a, b, inside_at_a):
    """The s in [0, 1] where membership along a + s(b − a) changes, by bisection."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        if bool(zone.contains(a + mid * (b - a))) == inside_at_a:
            lo = mid
        else:
            hi = mid
    return lo


def test_the_zone_share_is_the_inside_part_of_the_segment(context):
    zone, robot = context.zone, context.robot
    lo, hi = robot.bounds.T
    rng = np.random.default_rng(3)
    inside = next(q for q in lo + rng.random((500, robot.n)) * (hi - lo) if zone.contains(q))
    outside = next(q for q in lo + rng.random((500, robot.n)) * (hi - lo) if not zone.contains(q))
    a, b = inside, inside + 0.02 * (outside - inside)  # short: one crossing at most
    while zone.contains(b):
        b = b + 0.5 * (outside - inside) * 0.02
    s = _crossing(zone, a, b, True)
    assert 0 < s < 1
    share = predictors(robot, zone, [a, b])["zone_share"]
    samples = 101  # SEGMENT_SAMPLES: the ends included, so the share is within one sample of s
    assert abs(share - s) <= 1.0 / (samples - 1) + 1e-12


def test_the_inertia_predictor_against_mujoco(context):
    robot = context.robot
    q = [np.array(HOME), np.array([0.1, 0.2, -1.0]), np.array(HOME)]
    found = predictors(robot, context.zone, q)["inertia"]
    terms = []
    for a, b in itertools.pairwise(q):
        s = np.linspace(0.0, 1.0, 101)[:, None]
        path = a + s * (b - a)
        zeros = np.zeros_like(path)
        masses, _ = mujoco_reference(robot, path, zeros, zeros)
        terms += [(b - a) @ m @ (b - a) for m in masses]
    assert found == pytest.approx(np.mean(terms), rel=1e-9)


def test_a_takt_below_the_minimum_is_a_row_with_the_reason_and_the_minimum(context):
    row = assess(context, POSE)
    at_minimum = rank_candidate(context, row)  # the cell's takt is "minimum": every move time-optimal
    assert at_minimum["cycle_energy_J"] is not None and at_minimum["reason"] == ""
    short = dataclasses.replace(context.layout.cell, takt_s=0.5 * at_minimum["cycle_time_s"])
    refused = rank_candidate(dataclasses.replace(context, layout=dataclasses.replace(context.layout, cell=short)), row)
    assert refused["cycle_energy_J"] is None and "below the cycle's minimum" in refused["reason"]
    assert refused["cycle_time_s"] == pytest.approx(at_minimum["cycle_time_s"], rel=1e-12)  # the same plans
