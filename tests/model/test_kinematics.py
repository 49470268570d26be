"""Site/body positions against MuJoCo, and inverse kinematics for Cartesian endpoints."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model import point_function, solve_ik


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
