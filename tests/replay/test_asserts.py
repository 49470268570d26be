"""assert_replays: silent for a good law; for a corrupted one, an AssertionError naming the
worst sample's time and the joint — found here independently from MuJoCo's own mj_inverse."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tests.reference import mujoco_reference
from zonetraj.replay import assert_replays


def worst(robot, law):
    """(t, joint name) of the largest |τ_law − τ_MuJoCo| / effort limit, by mj_forward + mj_inverse."""
    _, tau = mujoco_reference(robot, law.q, law.qd, law.qdd)
    relative = np.abs(law.tau - tau) / robot.effort_limits
    k, j = np.unravel_index(int(np.argmax(relative)), relative.shape)
    return law.t[k], robot.joint_names[j]


def test_a_good_law_replays(rpr3, rpr3_toppra):
    assert_replays(rpr3, rpr3_toppra, track_tolerance=1e-3)
    assert_replays("rpr3", rpr3_toppra)  # a built-in name works too


@pytest.mark.parametrize("corrupt", ["scaled", "shifted"])
def test_a_corrupted_law_fails_naming_the_worst_sample_and_joint(rpr3, rpr3_toppra, corrupt):
    law = rpr3_toppra
    if corrupt == "scaled":
        law = replace(law, tau=law.tau * 1.05)
    else:  # q2 shifted by 1 cm, its τ kept
        law = replace(law, q=law.q + np.array([0.0, 0.01, 0.0]))
    t, joint = worst(rpr3, law)
    with pytest.raises(AssertionError) as caught:
        assert_replays(rpr3, law)
    message = str(caught.value)
    assert message.startswith("the toppra law does not replay on rpr3:\ninverse replay:")
    assert f"at t = {t:.4f} s (sample {round(t / law.dt)}) on joint {joint!r}" in message


def test_a_law_the_arm_cannot_follow_closely_enough_fails_naming_the_step_and_joint(rpr3, rpr3_toppra):
    with pytest.raises(AssertionError, match=r"track replay: the arm ran .* rad from the law \(tolerance 1e-07\) "
                                             r"at t = \d\.\d{4} s \(step \d+\) on joint 'q\d'"):
        assert_replays(rpr3, rpr3_toppra, track_tolerance=1e-7)
