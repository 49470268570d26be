"""A plan whose goal is its start: every timing gives a law that holds the configuration for
the plan's duration with τ = G(q), MuJoCo's gravity force at rest."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj.laws import plan_law
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan

Q = np.array([0.5, 0.3, 0.4])
DURATION_S = 2.0


@pytest.fixture(scope="module")
def hold_plan(rpr3):
    return plan(rpr3, Q, Q, mode="free", duration_s=DURATION_S,
                options=PlanOptions(transcription=TranscriptionOptions(intervals=30)))


def gravity(robot, q):
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    return data.qfrc_bias.copy()  # Coriolis terms vanish at rest: G(q)


def test_the_plan_holds_the_configuration(rpr3, hold_plan):
    np.testing.assert_allclose(hold_plan.dense.q, np.tile(Q, (len(hold_plan.dense.t), 1)), atol=1e-6)
    np.testing.assert_allclose(hold_plan.dense.tau, np.tile(gravity(rpr3, Q), (len(hold_plan.dense.t), 1)),
                               atol=1e-4)
    assert hold_plan.energy_J < 1e-6


@pytest.mark.parametrize("timing", ["toppra", "ruckig", "nlp"])
def test_every_timing_holds_for_the_plans_duration_with_the_gravity_torques(rpr3, hold_plan, timing):
    law = plan_law(rpr3, hold_plan, timing)
    assert law.duration_s == pytest.approx(DURATION_S, abs=1e-3)
    np.testing.assert_allclose(law.q, np.tile(Q, (len(law.t), 1)), atol=1e-6)
    np.testing.assert_allclose(law.tau, np.tile(gravity(rpr3, Q), (len(law.t), 1)), atol=1e-4)
