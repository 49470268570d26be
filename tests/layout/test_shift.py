"""A rigid shift d of the task points: the candidate is the cell with its tool positions moved
by d (joint values kept), so its full cell run on the arm mounted once at the origin, with the
points mapped into the arm's frame, gives the plan and energy of the cell with its points moved
by d and its base at the candidate's pose, mounted there in MuJoCo and solved by IK in the
cell's frame."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tests.layout.conftest import POSE, Z
from zonetraj.cells.points import resolve_points
from zonetraj.cells.run import run_cell
from zonetraj.layout.candidates import candidate_cell, placed_cell, rank_candidate
from zonetraj.model.mounting import Mounting

SHIFT = np.array([0.03, -0.02, 0.04])  # m


def _moved(cell, d):
    return {name: p if p.xyz is None else dataclasses.replace(p, xyz=tuple(np.add(p.xyz, d)))
            for name, p in cell.points.items()}


@pytest.fixture(scope="module")
def timed(context):
    """The context with a takt of 1.5 times the cycle's minimum at the shifted pose (so the moves
    are energy plans, not the time-optimal ones)."""
    row = dict(zip(("x", "y", "yaw_deg", "shift_x", "shift_y", "shift_z"), [*POSE[:3], *SHIFT]))
    minimum = rank_candidate(context, row)["cycle_time_s"]
    cell = dataclasses.replace(context.layout.cell, takt_s=1.5 * minimum)
    return dataclasses.replace(context, layout=dataclasses.replace(context.layout, cell=cell))


def test_the_placed_cell_is_the_cell_moved_by_the_shift(timed):
    layout = timed.layout
    pose = np.concatenate([POSE[:3], SHIFT])
    placed = placed_cell(layout, pose)
    assert placed.points == _moved(layout.cell, SHIFT)
    assert placed.points["home"] == layout.cell.points["home"]  # joint values stay
    assert placed.mounting.base_xyz == (POSE[0], POSE[1], Z)
    assert placed.mounting.base_rpy == (0.0, 0.0, pytest.approx(np.radians(POSE[2]), abs=1e-15))


@pytest.mark.slow  # a whole layout search or cell run
def test_a_shifted_candidate_plans_as_the_cell_with_its_points_moved(timed, tmp_path):
    layout, robot, zone = timed.layout, timed.robot, timed.zone
    pose = np.concatenate([POSE[:3], SHIFT])
    arm_frame = candidate_cell(layout, pose)
    # The reference: the points moved by hand, the base mounted at the pose in the model itself.
    reference = dataclasses.replace(layout.cell, points=_moved(layout.cell, SHIFT),
                                    mounting=Mounting(base_xyz=(POSE[0], POSE[1], Z),
                                                      base_rpy=(0.0, 0.0, float(np.radians(POSE[2])))))
    found = run_cell(arm_frame, tmp_path / "a", front_points=2, recheck=0)
    expected = run_cell(reference, tmp_path / "b", front_points=2, recheck=0)
    # The IK reaches each point within REACH_TOLERANCE_M (1e-6 m), and the mounted model is written
    # with 6 significant digits: the configurations agree to ~1e-5 rad, the plans' T_min and energies
    # to ~1e-5 relative (IPOPT's tol 1e-8 is far below).
    assert np.allclose(found.points["pick"].q, expected.points["pick"].q, atol=1e-4)
    for name in found.fronts:
        assert found.fronts[name].minimum_duration_s == pytest.approx(expected.fronts[name].minimum_duration_s,
                                                                      rel=1e-4)
    energy = found.strategies["energy_optimal"].cycle.energy_J
    assert energy == pytest.approx(expected.strategies["energy_optimal"].cycle.energy_J, rel=1e-4)
    # Not the same as without the shift (the pick moves by 5 cm in the arm's frame):
    unshifted = resolve_points(candidate_cell(layout, np.concatenate([POSE[:3], np.zeros(3)])), robot, zone)
    assert np.linalg.norm(unshifted["pick"].q - found.points["pick"].q) > 1e-2
