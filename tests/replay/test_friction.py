"""Replay on arms with friction loss: MuJoCo's friction matched to the dynamics' Coulomb term
holds the track replay of a law on xArm7 (URDF friction 1 N·m on every joint), and the inverse
replay reports the friction part of a τ difference, from MuJoCo's own friction forces."""

from __future__ import annotations

import importlib.metadata
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from tests.replay.conftest import toppra
from zonetraj.errors import InputError
from zonetraj.model import load_robot
from zonetraj.replay import (
    DEFAULT_GOAL_TOLERANCE,
    DEFAULT_TORQUE_TOLERANCE,
    DEFAULT_TRACK_TOLERANCE,
    inverse_replay,
    replay_model,
    track_replay,
)
from zonetraj.replay.engine import COULOMB_SOLIMP, COULOMB_SOLREF


def straight_toppra(robot):
    """A TOPPRA law on a straight path across the middle of the joint box (35 % → 65 % of each
    range, ranges clipped to ±3 rad): every joint moves, xArm7's light joint 7 by 1.8 rad."""
    low, high = np.clip(robot.bounds.T, -3, 3)
    return toppra(robot, np.linspace(low + 0.35 * (high - low), low + 0.65 * (high - low), 4))


@pytest.fixture(scope="module")
def xarm7():
    try:
        importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip('example-robot-data is not installed: pip install -e ".[test]"')
    return load_robot("xarm7")


@pytest.fixture(scope="module")
def xarm7_law(xarm7):
    return straight_toppra(xarm7)


def mujoco_friction(model, law):
    """(K, n) the friction loss MuJoCo's own mj_inverse applies, from its friction rows (efc_force;
    qfrc_inverse holds −efc_force, the effort against it)."""
    data, frictional = mujoco.MjData(model), int(mujoco.mjtConstraint.mjCNSTR_FRICTION_DOF)
    out = np.zeros_like(law.q)
    for k in range(len(law.t)):
        data.qpos[:], data.qvel[:] = law.q[k], law.qd[k]
        mujoco.mj_forward(model, data)
        data.qacc[:] = law.qdd[k]
        mujoco.mj_inverse(model, data)
        rows = np.flatnonzero(data.efc_type[:data.nefc] == frictional)
        out[k, data.efc_id[rows]] = -data.efc_force[rows]
    return out


def test_the_replay_model_gets_the_dynamics_friction_only_where_there_is_friction(xarm7, rpr3):
    matched, kept = replay_model(xarm7), replay_model(xarm7, friction="file")
    assert np.all(matched.dof_frictionloss > 0)
    np.testing.assert_array_equal(matched.dof_solref, np.tile(COULOMB_SOLREF, (xarm7.n, 1)))
    np.testing.assert_array_equal(matched.dof_solimp, np.tile(COULOMB_SOLIMP, (xarm7.n, 1)))
    assert not np.array_equal(kept.dof_solref, matched.dof_solref)
    frictionless = replay_model(rpr3)  # no friction loss: the file's settings stay
    np.testing.assert_array_equal(frictionless.dof_solref, rpr3.mujoco_model().dof_solref)


def test_matched_friction_reproduces_the_models_tau_on_xarm7(xarm7, xarm7_law):
    replay = inverse_replay(xarm7, xarm7_law)
    assert replay.friction == "coulomb" and replay.failures(DEFAULT_TORQUE_TOLERANCE) == []
    np.testing.assert_allclose(replay.friction_share, 1.0, atol=DEFAULT_TORQUE_TOLERANCE)


def test_the_files_soft_friction_is_reported_as_the_difference(xarm7, xarm7_law):
    """With xArm7's own (default) solreffriction MuJoCo applies part of F on the light joint 7;
    the friction part is MuJoCo's own friction-row force less the model's Coulomb term, the rest
    is within the tolerance, and the message says so instead of blaming the law."""
    replay = inverse_replay(xarm7, xarm7_law, friction="file")
    applied = mujoco_friction(replay_model(xarm7, friction="file"), xarm7_law)
    np.testing.assert_allclose(replay.coulomb + replay.friction_error, applied, atol=1e-9)
    assert (np.abs(replay.frictionless_error) / replay.torque_scale).max() <= DEFAULT_TORQUE_TOLERANCE
    assert replay.friction_share[-1] < 0.5  # joint 7: its inverse weight is 50x the others'
    [line] = replay.failures(DEFAULT_TORQUE_TOLERANCE)
    assert "dry friction" in line and "friction 'coulomb'" in line and "another model file" not in line
    assert replay.to_dict()["friction_share"] == pytest.approx(replay.friction_share.tolist())


def test_an_edited_law_on_an_arm_with_friction_is_still_blamed_on_the_law(passive3, passive3_toppra):
    replay = inverse_replay(passive3, replace(passive3_toppra, tau=passive3_toppra.tau * 1.05))
    [line] = replay.failures(DEFAULT_TORQUE_TOLERANCE)
    assert "another model file, or its samples edited" in line and "dry friction" not in line
    np.testing.assert_allclose(replay.friction_error, 0.0, atol=1e-9)  # passive3 declares stiff friction


def test_the_track_replay_of_a_law_on_xarm7_holds_and_ends_at_the_goal(xarm7, xarm7_law):
    """At 1 ms: the file's soft friction leaves joint 7 behind (its feed-forward carries the full
    1 N·m); matched to the model, the arm follows within the tolerance and ends at the goal."""
    held = track_replay(xarm7, xarm7_law, timestep_s=1e-3)
    assert held.failures(DEFAULT_TRACK_TOLERANCE) == [] and held.at_goal and not held.saturated.any()
    assert held.final_position_error.max() <= DEFAULT_GOAL_TOLERANCE
    drifted = track_replay(xarm7, xarm7_law, timestep_s=1e-3, friction="file")
    assert drifted.friction == "file" and not drifted.at_goal
    assert drifted.metrics.max_tracking_error[-1] > DEFAULT_TRACK_TOLERANCE


def test_an_unknown_friction_setting_is_refused(rpr3):
    with pytest.raises(InputError, match="friction 'soft' is not one of coulomb, file"):
        replay_model(rpr3, friction="soft")
