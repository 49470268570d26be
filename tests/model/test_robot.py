"""Reading arms from MJCF: what is extracted, and the errors for models zonetraj cannot use."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from zonetraj.errors import InputError, ModelError
from zonetraj.model import RPR3Parameters, builtin_model_path, builtin_models, load_robot, rpr3_mjcf


def write(tmp_path, body: str, actuators: str = "") -> str:
    path = tmp_path / "arm.xml"
    path.write_text(f"<mujoco><worldbody>{body}</worldbody><actuator>{actuators}</actuator></mujoco>")
    return path


def test_rpr3_exposes_joints_bounds_and_effort_limits(rpr3):
    params = RPR3Parameters()
    assert rpr3.n == 3
    assert rpr3.joint_names == ["q1", "q2", "q3"]
    assert rpr3.joint_types == ["hinge", "slide", "hinge"]
    np.testing.assert_allclose(rpr3.bounds, [[0, 2 * np.pi], [-params.l2, params.l2],
                                             [-3 * np.pi / 4, 3 * np.pi / 4]])
    np.testing.assert_array_equal(rpr3.effort_limits, [params.effort1, params.effort2, params.effort3])
    np.testing.assert_array_equal(rpr3.gravity, [0, 0, -9.81])


def test_builtin_rpr3_file_is_the_generator_output():
    assert builtin_model_path("rpr3").read_text() == rpr3_mjcf()


def test_every_model_file_is_a_builtin_arm_by_name():
    """The installed package data holds the repository's models/ (so scripts and `zonetraj info
    chain7` work from a plain install), and each loads by its name."""
    shipped = sorted(path.stem for path in (Path(__file__).parents[2] / "models").glob("*.xml"))
    assert builtin_models() == shipped and {"rpr3", "planar2r", "skew5", "chain7"} <= set(shipped)
    for name in shipped:
        robot = load_robot(name)
        assert robot.path == builtin_model_path(name) and robot.n >= 2
    with pytest.raises(ModelError, match="no built-in arm 'rpr4': use one of " + ", ".join(shipped)):
        builtin_model_path("rpr4")


def test_generated_rpr3_follows_its_parameters(tmp_path):
    params = RPR3Parameters(l3=0.8, m3=2.5)
    path = tmp_path / "rpr3_long.xml"
    path.write_text(rpr3_mjcf(params))
    robot = load_robot(path)
    q = np.array([0.1, 0.2, 0.3])
    mass = robot.dynamics.M(q)
    # m33 = m3·l3² and m23 = −m3·l3·sin q3 (method.md §4), up to the point mass's 1e-9 inertia
    assert mass[2, 2] == pytest.approx(params.m3 * params.l3**2, abs=1e-8)
    assert mass[1, 2] == pytest.approx(-params.m3 * params.l3 * np.sin(q[2]), abs=1e-12)


def test_generator_rejects_nonpositive_parameters():
    with pytest.raises(InputError, match=r"l3 = -1.0 must be a positive"):
        RPR3Parameters(l3=-1.0)


def test_effort_limits_from_forcerange_and_from_gear_times_ctrlrange():
    raw = load_robot("skew5").mujoco_model()
    robot = load_robot("skew5")
    np.testing.assert_array_equal(robot.effort_limits[:4], raw.actuator_forcerange[:4, 1])
    # motor a5 has no forcerange: |gear| · gain · max|ctrl|
    assert robot.effort_limits[4] == pytest.approx(raw.actuator_gear[4, 0] * raw.actuator_ctrlrange[4, 1])


def test_unlimited_hinge_gets_full_turn_and_no_actuator_means_no_effort_limit(tmp_path):
    robot = load_robot(write(tmp_path, '<body><joint name="j" type="hinge"/><geom size="0.1" mass="1"/></body>'))
    np.testing.assert_allclose(robot.bounds, [[-np.pi, np.pi]])
    assert np.isinf(robot.effort_limits[0])


@pytest.mark.parametrize("body, fault", [
    ('<body name="b"><freejoint name="f"/><geom size="0.1"/></body>', "joint 'f' of body 'b' is a free joint"),
    ('<body name="b"><joint name="s" type="ball"/><geom size="0.1"/></body>', "joint 's' of body 'b' is a ball joint"),
    ('<body name="a"><joint name="j1"/><geom size="0.1"/></body>'
     '<body name="c"><joint name="j2"/><geom size="0.1"/></body>', "body 'c' branches off the chain"),
    ('<body name="b"><geom size="0.1"/></body>', "has no joints"),
    ('<body name="b"><joint name="s" type="slide"/><geom size="0.1"/></body>', "slide joint 's' has no range"),
])
def test_unsupported_models_name_the_fault(tmp_path, body, fault):
    with pytest.raises(ModelError, match=fault):
        load_robot(write(tmp_path, body))


def test_branch_deeper_in_the_tree_is_rejected(tmp_path):
    body = ('<body name="root"><joint name="j0"/><geom size="0.1"/>'
            '<body name="left"><joint name="j1"/><geom size="0.1"/></body>'
            '<body name="right"><joint name="j2"/><geom size="0.1"/></body></body>')
    with pytest.raises(ModelError, match=r"body 'right' branches off the chain .* 'left'.*--lock j2.*--chain BASE:TIP"):
        load_robot(write(tmp_path, body))


def test_welded_side_bodies_are_allowed(tmp_path):
    body = ('<body name="root"><joint name="j0"/><geom size="0.1"/>'
            '<body name="cover"><geom size="0.05"/></body>'
            '<body name="next"><joint name="j1"/><geom size="0.1" pos="0.2 0 0"/></body></body>')
    assert load_robot(write(tmp_path, body)).n == 2


def test_unparseable_file_and_missing_file(tmp_path):
    broken = tmp_path / "broken.xml"
    broken.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(ModelError, match=r"cannot read model .*broken.xml"):
        load_robot(broken)
    names = r"\(chain7, planar2r, rpr3, skew5, panda, ur5, ur10, xarm7, kinova\)"
    with pytest.raises(ModelError, match=r"not found: give an MJCF or URDF file path or a model name " + names):
        load_robot(tmp_path / "nothing.xml")


def test_summary_columns_fit_long_names(tmp_path):
    body = ('<body name="upper_arm_link_of_the_robot"><joint name="shoulder_pan_joint" range="-1 1"/><geom size="0.1"/>'
            '<body name="b"><joint name="j" type="slide" range="-1 1"/><geom size="0.1"/></body></body>')
    lines = load_robot(write(tmp_path, body)).summary().splitlines()
    joint_header, link_header = (next(line for line in lines if line.split()[0] == word) for word in ("joint", "link"))
    rows = {line.split()[0]: line for line in lines[1:]}
    for name, kind in (("shoulder_pan_joint", "hinge"), ("j", "slide")):
        assert rows[name].index(kind) == joint_header.index("type")  # one column, whatever the name's length
    assert rows["shoulder_pan_joint"].split()[:2] == ["shoulder_pan_joint", "hinge"]
    mass_end = link_header.index("mass kg") + len("mass kg")
    for name in ("upper_arm_link_of_the_robot", "b"):
        mass = rows[name].split()[1]
        assert rows[name].index(mass, 2 + len(name)) + len(mass) == mass_end  # right-aligned under its header


def test_pseudo_inertia_of_point_mass_is_m_r_rt(rpr3):
    """H = ∫ r rᵀ dm; for the (almost) point mass of link 3 that is m [c;1][c;1]ᵀ."""
    link = rpr3.links[2]
    c = np.append(link.com, 1.0)
    np.testing.assert_allclose(link.pseudo_inertia, link.mass * np.outer(c, c), atol=1e-8)
