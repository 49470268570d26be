"""Which joints an element depends on is decided the same for any joint range: M and τ equal
MuJoCo's for ranges up to the largest a model may have, and wider ranges are refused."""

from __future__ import annotations

import numpy as np
import pytest

from tests.reference import mujoco_reference
from zonetraj.errors import ModelError
from zonetraj.model import builtin_model_path, load_robot
from zonetraj.model.validation import POSITION_MAX

RANGES = [10.0**k for k in range(0, 13, 2)]
# rpr3's slide q2 and its last hinge q3, as written in models/rpr3.xml.
JOINT_RANGES = {"q2": 'range="-0.5 0.5"', "q3": 'range="-2.356194490192345 2.356194490192345"'}


def widened(tmp_path, joint: str, half_width: float):
    text = builtin_model_path("rpr3").read_text()
    assert JOINT_RANGES[joint] in text
    path = tmp_path / f"rpr3_{joint}.xml"
    path.write_text(text.replace(JOINT_RANGES[joint], f'range="{-half_width:.17g} {half_width:.17g}"'))
    return path


@pytest.mark.parametrize("half_width", RANGES, ids=lambda w: f"{w:.0e}")
@pytest.mark.parametrize("joint", sorted(JOINT_RANGES))
def test_wide_range_gives_mujocos_dynamics_or_is_refused(tmp_path, rpr3, joint, half_width):
    path = widened(tmp_path, joint, half_width)
    if half_width > POSITION_MAX:
        with pytest.raises(ModelError, match=rf"joint '{joint}' range .* is out of scale"):
            load_robot(path)
        return
    robot = load_robot(path)
    assert robot.bounds[robot.joint_names.index(joint)].tolist() == [-half_width, half_width]
    assert robot.dynamics.digest == rpr3.dynamics.digest  # the same folded expressions
    rng = np.random.default_rng(13)
    # inside every range (MuJoCo's τ holds limit forces beyond one), within a metre or radian of 0
    q = rng.uniform(np.maximum(robot.bounds[:, 0], -1.0), np.minimum(robot.bounds[:, 1], 1.0), (4, robot.n))
    q[-1, robot.joint_names.index(joint)] = half_width  # and one at the end of the range
    qd, qdd = rng.normal(size=q.shape), rng.normal(size=q.shape)
    mass_ref, tau_ref = mujoco_reference(robot, q, qd, qdd)
    mass, tau = robot.dynamics.M(q), robot.dynamics.inverse(q, qd, qdd)
    for k in range(len(q)):
        assert np.abs(mass[k] - mass_ref[k]).max() <= 1e-9 * np.abs(mass_ref[k]).max(), (k, mass[k], mass_ref[k])
        assert np.abs(tau[k] - tau_ref[k]).max() <= 1e-9 * np.abs(tau_ref[k]).max(), (k, tau[k], tau_ref[k])
    assert np.all(np.diagonal(mass, axis1=1, axis2=2) > 0)
