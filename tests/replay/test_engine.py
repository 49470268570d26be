"""Efforts to actuator controls: what MuJoCo applies is the effort asked for, through motors,
servos and gears; joints that cannot be driven that way are refused by name."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from tests.replay.conftest import toppra
from zonetraj.errors import InputError
from zonetraj.model import load_robot
from zonetraj.replay import Actuation, replay_model, track_replay

BODY = ('<body><joint name="a" axis="0 1 0"/><inertial pos="0.3 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>'
        '<body pos="0.5 0 0"><joint name="b" axis="0 1 0"/><inertial pos="0.2 0 0" mass="0.5" '
        'diaginertia="0.01 0.01 0.01"/><body pos="0.4 0 0"><joint name="c" type="slide" axis="1 0 0" range="-1 1"/>'
        '<inertial pos="0 0 0" mass="0.3" diaginertia="0.01 0.01 0.01"/></body></body></body>')


def arm(tmp_path, actuators, option=""):
    path = tmp_path / "arm.xml"
    path.write_text(f'<mujoco><compiler angle="radian"/>{option}<worldbody>{BODY}</worldbody>'
                    f'<actuator>{actuators}</actuator></mujoco>')
    return load_robot(path)


def test_motor_servo_and_velocity_actuators_apply_the_effort_asked_for(tmp_path):
    robot = arm(tmp_path, '<velocity joint="c" kv="4" gear="0.5"/><position joint="a" kp="30" kv="2" gear="2"/>'
                          '<motor joint="b" gear="3"/>')
    model = replay_model(robot)
    data = mujoco.MjData(model)
    actuation = Actuation.of(robot, model)
    np.testing.assert_array_equal(actuation.actuator, [1, 2, 0])  # joint order, not file order
    c_tau, c0, c_q, c_qd = actuation.affine()
    rng = np.random.default_rng(0)
    for _ in range(10):
        q, qd, tau = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3) * 5
        data.qpos[:], data.qvel[:] = q, qd
        data.ctrl[actuation.actuator] = c_tau * tau + c0 + c_q * q + c_qd * qd
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.qfrc_actuator, tau, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("actuators, message", [
    ('<motor joint="a"/><motor joint="b"/>', r"joint 'c' has no actuator: .*<motor joint=\"c\""),
    ('<motor joint="a"/><motor joint="a"/><motor joint="b"/><motor joint="c"/>', "joint 'a' has 2 actuators"),
    ('<general name="slow" joint="a" dyntype="filter" dynprm="0.05"/><motor joint="b"/><motor joint="c"/>',
     "actuator 'slow' of joint 'a' has activation dynamics"),
])
def test_joints_that_cannot_be_driven_directly_are_refused_by_name(tmp_path, actuators, message):
    robot = arm(tmp_path, actuators)
    with pytest.raises(InputError, match=message):
        Actuation.of(robot, replay_model(robot))


def test_rk4_models_are_refused_for_track_replay_with_the_fix(tmp_path):
    robot = arm(tmp_path, '<motor joint="a"/><motor joint="b"/><motor joint="c"/>', '<option integrator="RK4"/>')
    law = toppra(robot, np.array([[0.1, 0.2, 0.0], [0.5, -0.2, 0.3]]))
    with pytest.raises(InputError, match=r"integrates with RK4.*integrator=\"implicitfast\""):
        track_replay(robot, law)
