"""Track replay: MuJoCo's simulation follows feasible laws, reports saturation where a law asks
more than the actuators give, and its energy converges to the law's as the timestep shrinks."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import numpy as np
import pytest

from tests.replay.conftest import nlp, toppra
from zonetraj.errors import InputError, SolverError
from zonetraj.model import load_robot, mechanical_energy_J
from zonetraj.replay import TrackingGains, resample_law, track_replay
from zonetraj.replay.track import MAX_TRACK_STEPS, track_steps

FOLLOWS = 2e-4  # rad or m: the stated tracking accuracy at the arms' 1 ms timestep (measured ≤ 6e-5)


@pytest.mark.parametrize("controller", ["computed_torque", "pd"])
def test_a_feasible_law_is_followed_and_ends_at_the_goal_at_rest(rpr3, rpr3_toppra, controller):
    replay = track_replay(rpr3, rpr3_toppra, TrackingGains(controller=controller))
    assert np.abs(replay.tracking_error).max() <= FOLLOWS
    assert replay.at_goal and replay.final_position_error.max() <= 1e-5
    assert not replay.saturated.any() and replay.saturation_fraction == 0.0
    assert replay.failures(FOLLOWS) == []
    assert replay.t[-1] == pytest.approx(rpr3_toppra.duration_s) and replay.timestep_s == 1e-3


def test_armature_damping_springs_and_friction_are_followed_too(passive3, passive3_toppra):
    replay = track_replay(passive3, passive3_toppra)
    assert np.abs(replay.tracking_error).max() <= FOLLOWS and replay.at_goal and not replay.saturated.any()


@pytest.mark.slow
def test_the_seven_joint_arm_is_followed_under_computed_torque():
    robot = load_robot("chain7")
    low, high = robot.bounds.T
    law = toppra(robot, np.linspace(low + 0.3 * (high - low), low + 0.7 * (high - low), 4))
    replay = track_replay(robot, law)
    assert np.abs(replay.tracking_error).max() <= FOLLOWS and replay.at_goal and not replay.saturated.any()


def test_a_urdf_arm_is_driven_through_a_motor_per_joint_bounded_by_its_urdf_efforts():
    """A URDF declares no actuators; the loaded model has one motor (gear 1) per joint, and the
    URDF's <limit effort> still bounds each joint."""
    robot = load_robot(Path(__file__).parents[1] / "data" / "two_link.urdf")
    model = robot.mujoco_model()
    assert model.nu == 2 and list(model.actuator_trnid[:, 0]) == [0, 1] and np.all(model.actuator_gear[:, 0] == 1)
    np.testing.assert_array_equal(robot.effort_limits, [40.0, 20.0])
    law = toppra(robot, np.linspace([-0.8, 1.0], [0.6, -0.4], 4))
    replay = track_replay(robot, law)
    assert np.abs(replay.tracking_error).max() <= FOLLOWS and replay.at_goal and not replay.saturated.any()


def test_a_law_beyond_the_effort_limits_is_reported_saturated(rpr3):
    """TOPPRA timed with 1.6× the actuators' force ranges: the actuators clamp, the report says
    for how long and from when, and the arm falls behind."""
    law = toppra(rpr3, velocity=10.0, acceleration=100.0, effort=1.6 * rpr3.effort_limits)
    beyond = np.abs(law.tau) > rpr3.effort_limits * (1 + 1e-6)
    assert beyond.any()
    replay = track_replay(rpr3, law)
    assert replay.saturation_fraction > 0.05 and replay.saturated_time_s > 0.05
    np.testing.assert_allclose(np.abs(replay.tau), np.minimum(np.abs(replay.tau), rpr3.effort_limits * (1 + 1e-12)))
    first_step = int(np.argmax(replay.saturated.any(axis=1)))
    first_law = law.t[int(np.argmax(beyond.any(axis=1)))]
    assert abs(replay.t[first_step] - first_law) <= 2e-3  # where the law first asks too much
    lines = replay.failures()
    assert any(line.startswith("track replay: the actuators saturated for") and "on joint" in line for line in lines)


def test_replay_energy_converges_to_the_laws_as_the_timestep_shrinks(rpr3):
    """The energy-optimal NLP law (smooth, so its samples hold it well): |E_replay − E_law|, the
    law integrated on the replay's own steps, about halves with the timestep (it is first order),
    down to 1.2e-4 of the law's energy at 0.25 ms. (A TOPPRA law's bang-bang switches between
    samples make the same gaps fall unevenly.)"""
    law = nlp(rpr3)
    gaps = []
    for h in (4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4):
        replay = track_replay(rpr3, law, timestep_s=h)
        _, qd, _, tau = resample_law(law, replay.t)
        gaps.append(abs(replay.metrics.energy_J - mechanical_energy_J(replay.t, tau, qd)))
    assert all(finer < 0.6 * coarser for coarser, finer in itertools.pairwise(gaps)), gaps
    assert gaps[-1] <= 1.2e-4 * law.energy_J
    assert replay.metrics.energy_J == pytest.approx(law.energy_J, rel=2e-4)


def test_gains_default_from_the_inertia_and_can_be_overridden(rpr3, rpr3_toppra):
    omega = 2 * np.pi * 10.0
    computed = track_replay(rpr3, rpr3_toppra)
    np.testing.assert_allclose(computed.kp, omega**2) and np.testing.assert_allclose(computed.kd, 2 * omega)
    pd = track_replay(rpr3, rpr3_toppra, TrackingGains(controller="pd"))
    inertia = np.diag(rpr3.dynamics.M(rpr3_toppra.q[0]))
    np.testing.assert_allclose(pd.kp, inertia * omega**2, rtol=1e-12)
    stiff = track_replay(rpr3, rpr3_toppra, TrackingGains(controller="pd", kp=[400.0, 900.0, 100.0], kd=20.0))
    np.testing.assert_array_equal(stiff.kp, [400.0, 900.0, 100.0]) and np.testing.assert_array_equal(stiff.kd, 20.0)
    # the command is the feed-forward plus exactly the feedback of the gains used
    np.testing.assert_allclose(stiff.tau_command - stiff.tau_ref, stiff.kp * (stiff.q_ref - stiff.q)
                               + stiff.kd * (resample_law(rpr3_toppra, stiff.t - 5e-4)[1] - stiff.qd), atol=1e-9)


def test_a_diverging_simulation_is_a_solver_error_with_mujocos_status(tmp_path, monkeypatch):
    """A pendulum whose motor has no force range, under gains far too stiff for its timestep."""
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warnings to MUJOCO_LOG.TXT in the working folder
    path = tmp_path / "pendulum.xml"
    path.write_text('<mujoco><compiler angle="radian"/><worldbody><body><joint name="j" axis="0 1 0" range="-3 3"/>'
                    '<inertial pos="0.3 0 0" mass="1" diaginertia="0.01 0.01 0.01"/></body></worldbody>'
                    '<actuator><motor joint="j"/></actuator></mujoco>')
    robot = load_robot(path)
    law = toppra(robot, np.array([[-1.0], [1.0]]))
    with pytest.raises(SolverError, match=r"simulation of pendulum diverged \(mjWARN_BAD") as caught:
        track_replay(robot, law, TrackingGains(kp=1e9, kd=1e7))
    assert caught.value.solver == "mujoco" and caught.value.status.startswith("mjWARN_BAD")


@pytest.mark.parametrize("kwargs, message", [
    ({"controller": "lqr"}, "controller 'lqr' is not one of computed_torque, pd"),
    ({"bandwidth_hz": 0}, "bandwidth_hz = 0 must be a positive number"),
    ({"kp": -1.0}, "kp = -1.0 (--kp) must be finite and ≥ 0"),
])
def test_bad_gains_are_input_errors(kwargs, message):
    with pytest.raises(InputError, match=re.escape(message)):
        TrackingGains(**kwargs)


@pytest.mark.parametrize("timestep_s", [1e-9, 3.7e-7])
def test_a_timestep_of_too_many_steps_is_refused_with_the_smallest_allowed(rpr3, rpr3_toppra, timestep_s):
    steps = round(rpr3_toppra.duration_s / timestep_s)
    with pytest.raises(InputError, match=rf"gives {steps} steps over the law's .* more than MAX_TRACK_STEPS = "
                                         rf"{MAX_TRACK_STEPS}: give a timestep ≥ (\S+) s") as refused:
        track_replay(rpr3, rpr3_toppra, timestep_s=timestep_s)
    smallest = float(re.search(r"≥ (\S+) s", str(refused.value)).group(1))
    assert track_steps(rpr3_toppra, smallest) <= MAX_TRACK_STEPS  # it is allowed, and within 1 % of the bound
    assert smallest < 1.01 * rpr3_toppra.duration_s / MAX_TRACK_STEPS
