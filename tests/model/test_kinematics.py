"""Site/body positions against MuJoCo, and inverse kinematics for Cartesian endpoints (with an
orientation: checked by MuJoCo's forward kinematics of every solution)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model import load_robot, point_function, solve_ik
from zonetraj.model.kinematics import ORIENTATION_TOLERANCE_RAD, REACH_TOLERANCE_M
from zonetraj.model.mounting import Mounting, mounted_robot


def test_site_and_body_positions_match_mujoco(arm):
    model = arm.mujoco_model()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    lo, hi = arm.bounds.T
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, i) for i in range(model.nsite)]
    body = max(k for k, link in enumerate(arm.links) if link.name not in names)  # a site's name wins
    points = {name: NumericFunction(point_function(arm, name)) for name in names + [arm.links[body].name]}
    for _ in range(5):
        q = lo + rng.random(arm.n) * (hi - lo)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        for i, name in enumerate(names):
            np.testing.assert_allclose(points[name](q)[0], data.site_xpos[i], atol=1e-12)
        np.testing.assert_allclose(points[arm.links[body].name](q)[0], data.xpos[body + 1], atol=1e-12)


def test_point_jacobian_matches_finite_differences(rpr3):
    point = NumericFunction(point_function(rpr3, "tool"))
    q = np.array([0.7, -0.1, 0.4])
    step = 1e-6
    numeric = np.column_stack([(point(q + step * e)[0] - point(q - step * e)[0]) / (2 * step) for e in np.eye(3)])
    np.testing.assert_allclose(point(q)[1], numeric, atol=1e-8)


def test_ik_without_zone_picks_the_solution_nearest_the_box_middle(rpr3):
    q = np.array([0.7, -0.3, 1.2])
    target = NumericFunction(point_function(rpr3, "tool"))(q)[0]
    result = solve_ik(rpr3, target, "tool")
    middle = rpr3.bounds.mean(axis=1)
    width = np.ptp(rpr3.bounds, axis=1)
    distances = np.linalg.norm((result.solutions - middle) / width, axis=1)
    assert np.linalg.norm((result.q - middle) / width) == pytest.approx(distances.min())


def test_unreachable_target_reports_its_distance(rpr3):
    # the tool reaches at most q2 + l2 + l3 = 1.5 m from the axis: 3 m out at the shoulder height is 1.5 m away
    with pytest.raises(InputError, match=r"nearest reachable point is 1\.5 m away"):
        solve_ik(rpr3, np.array([3.0, 0.0, 1.0]), "tool")


@pytest.mark.parametrize("target, name, message", [
    (np.array([0.5, 0.5, 1.0]), "gripper", "neither a site nor a moving body"),
    (np.array([0.5, np.nan, 1.0]), "tool", "3 finite numbers"),
])
def test_bad_ik_requests_are_refused(rpr3, target, name, message):
    with pytest.raises(InputError, match=message):
        solve_ik(rpr3, target, name)


def _tilted_ur5(tmp_path):
    """The UR5 with a site turned in its wrist (so a site's own orientation counts) and off its axis."""
    written = mounted_robot("ur5", Mounting(base_xyz=(0.0, 0.0, 0.1)), tmp_path / "ur5.xml").path  # as MJCF
    spec = mujoco.MjSpec.from_file(str(written))
    spec.body("wrist_3_link").add_site(name="tilted", pos=[0.02, 0.09, 0.01],
                                       quat=Rotation.from_euler("xyz", [0.4, -0.9, 0.2]).as_quat(scalar_first=True))
    path = tmp_path / "ur5_tilted.xml"
    path.write_text(spec.to_xml(), encoding="utf-8")
    return load_robot(path)


def _pose(model, data, kind, name):
    """(position (3,), axes (3, 3)) of site or body ``name`` after mj_kinematics."""
    frame = data.site(name) if kind == "site" else data.body(name)
    return frame.xpos.copy(), frame.xmat.reshape(3, 3).copy()


@pytest.mark.parametrize("arm_name, kind, name", [("ur5", "site", "tilted"), ("panda", "body", "panda_link7")])
def test_ik_with_an_orientation_reaches_the_pose_in_mujoco(tmp_path, arm_name, kind, name):
    pytest.importorskip("cmeel")  # the named arms come with example-robot-data
    robot = _tilted_ur5(tmp_path) if arm_name == "ur5" else load_robot(arm_name)
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    lo, hi = robot.bounds.T
    data.qpos[:] = lo + np.random.default_rng(11).random(robot.n) * (hi - lo)
    mujoco.mj_kinematics(model, data)
    target, axes = _pose(model, data, kind, name)
    rpy = Rotation.from_matrix(axes).as_euler("xyz")  # extrinsic x, y, z: Rz·Ry·Rx
    result = solve_ik(robot, target, name, rpy)
    assert len(result.solutions) >= 2 and "position and orientation" in result.reason
    for q in result.solutions:
        assert np.all((q >= lo) & (q <= hi))
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        position, reached = _pose(model, data, kind, name)
        assert np.linalg.norm(position - target) <= REACH_TOLERANCE_M
        assert Rotation.from_matrix(reached.T @ axes).magnitude() <= ORIENTATION_TOLERANCE_RAD


def test_an_orientation_needs_six_joints(rpr3):
    with pytest.raises(InputError, match="needs at least 6 joints and rpr3 has 3"):
        solve_ik(rpr3, np.array([0.44, 0.26, 0.54]), "tool", np.zeros(3))


def test_an_unreachable_pose_reports_both_errors():
    pytest.importorskip("cmeel")
    message = r"with rpy \[3\.1, 0\.0, 0\.0\] rad .* nearest fit is [\d.]+ m and [\d.e-]+ rad away"
    with pytest.raises(InputError, match=message) as raised:
        solve_ik(load_robot("ur5"), np.array([2.0, 0.0, 0.5]), "wrist_3_link", np.array([3.1, 0.0, 0.0]))
    assert "\n" not in str(raised.value)
