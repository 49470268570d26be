"""Long fixed durations solve, and their energy approaches the work against gravity.

Pair A of docs/planning.md climbs monotonically: at long T the kinetic terms vanish and its
minimum energy tends to |ΔPE|, the potential-energy difference of its endpoints, which
MuJoCo computes independently of the planner's Lagrange–Euler model. Every motion needs at
least |ΔPE| (∫Σ|τᵢq̇ᵢ| dt ≥ |∫Στᵢq̇ᵢ dt| = |ΔPE| on rpr3, which has no passive forces), so
the bound fails both ways: an energy under it is wrong, one far over it is a poor optimum,
a chattering motion or a failed solve (Maximum_Iterations_Exceeded at 100 s and 1000 s before
the NLP was scaled for long durations).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj.model import Robot
from zonetraj.planning import Plan, plan

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
# How far above |ΔPE| the plans may end: at 100 s they measured 1e-4 relative above it.
EXCESS = 1e-3


def potential_energy_J(robot: Robot, q: np.ndarray) -> float:
    """MuJoCo's potential energy of ``robot`` at q (n,), J."""
    model = robot.mujoco_model()
    model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    return float(data.energy[0])


def gravity_work_J(robot: Robot, result: Plan) -> float:
    """∫Σ|Gᵢ(q)q̇ᵢ| dt on the plan's dense samples: its energy with the kinetic terms left out."""
    dense = result.dense
    return float(np.trapezoid(np.abs(robot.dynamics.G(dense.q) * dense.qd).sum(axis=1), dense.t))


@pytest.mark.parametrize("mode, duration_s", [pytest.param("inside", 100.0, marks=pytest.mark.slow),
                                              ("inside", 1000.0), ("free", 100.0)])
def test_a_long_climb_costs_the_work_against_gravity(rpr3, rpr3_zone, mode, duration_s):
    result = plan(rpr3, START, GOAL, zone=rpr3_zone, mode=mode, duration_s=duration_s)
    assert result.solver_status == "Solve_Succeeded" and result.representation == "bspline"
    climb = abs(potential_energy_J(rpr3, GOAL) - potential_energy_J(rpr3, START))
    assert climb * (1 - 1e-6) <= result.energy_J <= climb * (1 + EXCESS)
    assert result.energy_J == pytest.approx(gravity_work_J(rpr3, result), rel=EXCESS)
