"""A one-joint arm end to end: planned, timed and drawn by the ``plan`` command, with the
energy of a closed form."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.model import load_robot
from zonetraj.planning import plan

MASS_KG, COM_M, G = 2.0, 0.25, 9.81
# A pendulum about y with its centre of mass COM_M along x: height −COM_M sin q.
PENDULUM = f"""<mujoco model="pendulum1">
  <compiler angle="radian"/>
  <option gravity="0 0 -{G}" timestep="0.001"/>
  <worldbody>
    <body name="link">
      <joint name="q1" type="hinge" axis="0 1 0" range="-3 3" limited="true"/>
      <inertial pos="{COM_M} 0 0" mass="{MASS_KG}" diaginertia="0.01 0.05 0.05"/>
    </body>
  </worldbody>
  <actuator><motor joint="q1" ctrlrange="-30 30" ctrllimited="true"/></actuator>
</mujoco>
"""


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    path = tmp_path_factory.mktemp("pendulum") / "pendulum1.xml"
    path.write_text(PENDULUM)
    return path


def test_a_one_joint_plan_is_written_timed_and_drawn(pendulum, tmp_path):
    out = tmp_path / "out"
    status = main(["plan", str(pendulum), "--mode", "free", "--start=-1", "--goal=1", "--duration", "2",
                   "--intervals", "20", "--timing", "toppra", "--out", str(out)])
    assert status == 0
    assert {p.name for p in out.iterdir()} >= {"plan.json", "path.csv", "plan.png", "law.csv", "law.json", "law.png"}


def test_a_one_joint_energy_plan_spends_the_drop_in_potential_energy(pendulum):
    """Rest to rest, ∫|τq̇|dt ≥ |∫τq̇ dt| = |ΔV|, with equality when τq̇ keeps its sign: the arm
    lowered from q = −1 to 1 rad, braking all the way, spends m g r (sin 1 − sin(−1))."""
    robot = load_robot(pendulum)
    result = plan(robot, np.array([-1.0]), np.array([1.0]), mode="free", duration_s=2.0)
    drop_J = MASS_KG * G * COM_M * 2 * np.sin(1.0)
    assert result.energy_J == pytest.approx(drop_J, rel=1e-3)
    assert result.energy_J >= drop_J * (1 - 1e-5)  # the bound, within the dense samples' trapezoid rule
