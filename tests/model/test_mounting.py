"""An arm mounted in a cell: the base pose moves and turns every frame as the rotation
Rz(yaw)·Ry(pitch)·Rx(roll) does (scipy's extrinsic xyz Euler angles), the tool site sits at its
offset, a payload adds its mass, and the dynamics of the written model agree with MuJoCo's
mj_inverse and mj_fullM on it (gravity turned with a tilted base); a URDF's velocity limits carry over."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from zonetraj.errors import InputError
from zonetraj.model import load_robot
from zonetraj.model.kinematics import point_function
from zonetraj.model.mounting import TOOL_SITE, Mounting, mounted_robot, rpy_quaternion

RPY = (0.3, -0.2, 0.7)
XYZ = (0.1, -0.2, 0.4)
Q = [np.array([1.0, 0.1, 0.3]), np.array([4.0, -0.3, -1.2])]


def _site(robot, q, name):
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    return data.site(name).xpos.copy()


def test_rpy_is_extrinsic_xyz():
    expected = Rotation.from_euler("xyz", RPY).as_quat(scalar_first=True)
    assert np.allclose(np.abs(rpy_quaternion(RPY) @ expected), 1.0, atol=1e-12)


@pytest.fixture(scope="module")
def mounted(tmp_path_factory):
    out = tmp_path_factory.mktemp("mounted") / "model.xml"
    return mounted_robot("rpr3", Mounting(base_xyz=XYZ, base_rpy=RPY, tool_body="link3", tool_offset=(0.5, 0.0, 0.1),
                                          payload_body="link3", payload_kg=2.0, payload_pos=(0.5, 0.0, 0.0)), out)


def test_the_base_pose_moves_the_tool(rpr3, mounted):
    rotation = Rotation.from_euler("xyz", RPY).as_matrix()
    for q in Q:  # the base's quaternion written in full (MjSpec.to_xml alone: 6 digits, ~1e-6 off)
        assert np.allclose(_site(mounted, q, "tool"), rotation @ _site(rpr3, q, "tool") + XYZ, rtol=0, atol=1e-14)


def test_the_tool_site_is_at_its_offset(mounted):
    model = mounted.mujoco_model()
    data = mujoco.MjData(model)
    point = point_function(mounted, TOOL_SITE)
    for q in Q:
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        body = data.body("link3")
        assert np.allclose(data.site(TOOL_SITE).xpos, body.xpos + body.xmat.reshape(3, 3) @ [0.5, 0.0, 0.1],
                           atol=1e-12)
        assert np.allclose(np.asarray(point(q)[0]).ravel(), data.site(TOOL_SITE).xpos, atol=1e-12)


def test_the_payload_adds_its_mass(rpr3, mounted):
    assert sum(link.mass for link in mounted.links) == pytest.approx(sum(link.mass for link in rpr3.links) + 2.0)


def test_the_dynamics_agree_with_mujoco_on_the_mounted_arm(mounted):
    model = mounted.mujoco_model()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    for q in Q:
        qd, qdd = rng.normal(size=3), rng.normal(size=3)
        data.qpos[:], data.qvel[:] = q, qd
        mujoco.mj_forward(model, data)
        data.qacc[:] = qdd
        mujoco.mj_inverse(model, data)
        tau = mounted.dynamics.inverse(q[None], qd[None], qdd[None])[0]
        assert np.allclose(tau, data.qfrc_inverse, rtol=1e-9, atol=1e-9)
        mass = np.zeros((3, 3))
        mujoco.mj_fullM(model, data, mass)
        assert np.allclose(mounted.dynamics.M(q), mass, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("arm_name", ["rpr3", "ur5"])
def test_a_pose_of_many_digits_is_written_in_full(tmp_path, arm_name):
    """Every body's world pose is the one without the base pose (the same file otherwise: the
    source's own numbers written by MjSpec.to_xml) turned and shifted, to rounding: to_xml alone
    writes 6 significant digits (errors ~1e-7 here); the tool offset and payload mass are kept exactly."""
    if arm_name != "rpr3":
        pytest.importorskip("cmeel")  # the named arms come with example-robot-data
    xyz, rpy = (0.123456789012, -0.2345678901234, 0.3456789012345), (0.3123456789, -0.2123456789, 0.7123456789)
    plain = load_robot(arm_name)
    body = plain.links[-1].name
    mounting = Mounting(base_xyz=xyz, base_rpy=rpy, tool_body=body, tool_offset=(0.0123456789012, 0.0, 0.0987654321),
                        payload_body=body, payload_kg=1.23456789012, payload_pos=(0.0, 0.0123456789012, 0.0))
    mounted = mounted_robot(arm_name, mounting, tmp_path / "model.xml")
    unturned = mounted_robot(arm_name, dataclasses.replace(mounting, base_xyz=(0.0,) * 3, base_rpy=(0.0,) * 3),
                             tmp_path / "unturned.xml")
    rotation = Rotation.from_euler("xyz", rpy)
    q = plain.bounds.mean(axis=1) + 0.1
    poses = []
    for robot in (unturned, mounted):
        model = robot.mujoco_model()
        data = mujoco.MjData(model)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        poses.append((data.xpos[1:].copy(), data.xquat[1:].copy(), model))
    (plain_pos, plain_quat, _), (pos, quat, model) = poses
    assert np.allclose(pos, rotation.apply(plain_pos) + xyz, rtol=0, atol=1e-14)
    turned = (rotation * Rotation.from_quat(plain_quat, scalar_first=True)).as_quat(scalar_first=True)
    assert np.allclose(np.abs(np.sum(quat * turned, axis=1)), 1.0, rtol=0, atol=1e-14)
    assert model.site(TOOL_SITE).pos.tolist() == list(mounting.tool_offset)
    plain_mass = plain.mujoco_model().body(body).mass[0]
    assert model.body(body).mass[0] == pytest.approx(plain_mass + 1.23456789012, rel=1e-15)


def test_a_tilted_base_turns_gravity(rpr3, tmp_path):
    tilted = mounted_robot("rpr3", Mounting(base_rpy=(np.pi / 2, 0.0, 0.0)), tmp_path / "model.xml")
    rest = np.zeros((1, 3))
    q = Q[0][None]
    assert not np.allclose(tilted.dynamics.inverse(q, rest, rest), rpr3.dynamics.inverse(q, rest, rest))


def test_nothing_to_mount_loads_the_model_itself(rpr3, tmp_path):
    robot = mounted_robot("rpr3", Mounting(), tmp_path / "model.xml")
    assert robot.model_hash == rpr3.model_hash and not (tmp_path / "model.xml").exists()


def test_a_missing_body_is_named(tmp_path):
    with pytest.raises(InputError, match=r"tool_body .hand. is not a body of the model: give one of .*link3"):
        mounted_robot("rpr3", Mounting(tool_body="hand"), tmp_path / "model.xml")


def test_a_urdf_arm_keeps_its_velocity_limits(tmp_path):
    pytest.importorskip("cmeel")  # the named arms come with example-robot-data
    ur5 = load_robot("ur5")
    mounted = mounted_robot("ur5", Mounting(base_xyz=(0.0, 0.0, 0.5)), tmp_path / "model.xml")
    assert np.array_equal(mounted.velocity_limits, ur5.velocity_limits) and np.isfinite(ur5.velocity_limits).all()


def test_a_payload_at_the_point_mass_is_a_heavier_point_mass(tmp_path):
    """rpr3's link3 is a point mass m3 at its tip: 2 kg more there is the generator's arm with m3 + 2."""
    from zonetraj.model import RPR3Parameters, rpr3_mjcf

    heavier = tmp_path / "heavier.xml"
    heavier.write_text(rpr3_mjcf(RPR3Parameters(m3=RPR3Parameters.m3 + 2.0)))
    expected = load_robot(heavier)
    mounted = mounted_robot("rpr3", Mounting(payload_body="link3", payload_kg=2.0, payload_pos=(0.5, 0.0, 0.0)),
                            tmp_path / "model.xml")
    rest = np.zeros((1, 3))
    for q in Q:  # the folded inertia written in full
        assert np.allclose(mounted.dynamics.M(q), expected.dynamics.M(q), rtol=1e-12, atol=1e-12)
        gravity = [robot.dynamics.inverse(q[None], rest, rest) for robot in (mounted, expected)]
        assert np.allclose(*gravity, rtol=1e-12, atol=1e-12)
