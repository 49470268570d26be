"""The cell's points: joint values checked against the arm; tool positions solved by IK, the
branch chosen by the zone or by the holding effort (against MuJoCo's gravity torques)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj.cells.points import holding_effort, resolve_points
from zonetraj.cells.spec import CellSpec, PointSpec
from zonetraj.errors import InputError
from zonetraj.model.limits import Limits
from zonetraj.model.mounting import Mounting

TARGET = (0.44, 0.26, 0.54)


def _spec(tmp_path, **points: PointSpec) -> CellSpec:
    names = list(points)
    return CellSpec(path=tmp_path / "cell.toml", name="test", model="rpr3", mounting=Mounting(), tool="tool",
                    points=points, moves=(*names, names[0]), dwell_s=(0.0,) * len(names), takt_s=None,
                    mode="inside", energy="mechanical")


def test_holding_effort_is_mujocos_gravity_over_the_limits(rpr3):
    model = rpr3.mujoco_model()
    data = mujoco.MjData(model)
    limit = Limits.for_robot(rpr3).effort
    for q in (np.array([1.0, 0.1, 0.3]), np.array([4.0, -0.3, -1.2])):
        data.qpos[:], data.qvel[:], data.qacc[:] = q, 0.0, 0.0
        mujoco.mj_inverse(model, data)
        assert holding_effort(rpr3, q)[0] == pytest.approx(np.sum((data.qfrc_inverse / limit) ** 2), rel=1e-9)


def test_the_branches_by_zone_and_by_holding_effort(tmp_path, rpr3, rpr3_zone):
    spec = _spec(tmp_path, by_zone=PointSpec("by_zone", xyz=TARGET, ik_choice="zone"),
                 by_energy=PointSpec("by_energy", xyz=TARGET, ik_choice="energy"))
    points = resolve_points(spec, rpr3, rpr3_zone)
    solutions = points["by_zone"].ik_solutions
    assert solutions is not None and len(solutions) >= 2  # else there is no choice to test
    for point in points.values():
        assert np.allclose(point.tool_xyz, TARGET, atol=1e-6)
    inside = rpr3_zone.contains(solutions)
    scores = np.where(inside, rpr3_zone.score(solutions), np.inf)
    assert np.array_equal(points["by_zone"].q, solutions[np.argmin(scores)])
    assert np.array_equal(points["by_energy"].q, solutions[np.argmin(holding_effort(rpr3, solutions))])
    assert "zone score" in points["by_zone"].reason and "holding effort" in points["by_energy"].reason


@pytest.mark.parametrize("point, message", [
    (PointSpec("home", q=(0.7, -0.1)), "[points.home] q must have 3 values"),
    (PointSpec("home", q=(0.7, 0.9, 0.0)), "joint 'q2' = 0.9 is outside its range"),
    (PointSpec("home", xyz=(5.0, 0.0, 0.0)), "[points.home] xyz: 'tool' cannot reach"),
    (PointSpec("home", xyz=TARGET, rpy=(0.0, 0.0, 0.0)),
     "[points.home] xyz: a tool orientation needs at least 6 joints"),
])
def test_bad_points_are_named(tmp_path, rpr3, rpr3_zone, point, message):
    with pytest.raises(InputError) as raised:
        resolve_points(_spec(tmp_path, home=point, other=PointSpec("other", q=(1.0, 0.0, 0.0))), rpr3, rpr3_zone)
    assert message in str(raised.value)
