"""Real arms from their vendors' URDFs: import, limits, locking and cut chains, and the
dynamics against Pinocchio (the rigid arm) and MuJoCo (as loaded, with its passive terms)."""

from __future__ import annotations

import importlib.metadata
import logging
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.errors import ModelError
from zonetraj.model import Limits, load_robot
from zonetraj.model.real_arms import REAL_ARMS, real_arm_path

pinocchio = pytest.importorskip("pinocchio", reason="the test extra installs pin (Pinocchio)")
try:
    importlib.metadata.distribution("example-robot-data")
except importlib.metadata.PackageNotFoundError:
    pytest.skip('example-robot-data is not installed: pip install -e ".[test]"', allow_module_level=True)

RTOL = 1e-9
_robots: dict[str, object] = {}


def arm(name):
    """The named arm, loaded once per test module (its symbolic model takes seconds to build)."""
    if name not in _robots:
        _robots[name] = load_robot(name)
    return _robots[name]


def states(robot, count, seed):
    """Random (q, q̇, q̈) in the joint box, |q̇ᵢ| in [0.5, 2] rad/s with random signs (away from
    rest, where MuJoCo's soft friction loss equals the Coulomb term zonetraj models)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.bounds.T
    q = rng.uniform(lo, hi, (count, robot.n))
    qd = rng.uniform(0.5, 2.0, (count, robot.n)) * rng.choice([-1, 1], (count, robot.n))
    return q, qd, rng.uniform(-3, 3, (count, robot.n))


def pinocchio_model(robot):
    """Pinocchio's model of the robot's URDF with the same joints locked, and q → its q."""
    full = pinocchio.buildModelFromUrdf(str(robot.path))
    reference = pinocchio.neutral(full)
    for name, value in robot.locked.items():
        reference[full.idx_qs[full.getJointId(name)]] = value
    model = pinocchio.buildReducedModel(full, [full.getJointId(name) for name in robot.locked], reference)

    def configuration(q):
        out = pinocchio.neutral(model)
        for name, value in zip(robot.joint_names, q):
            joint = model.joints[model.getJointId(name)]
            if joint.nq == 2:  # a continuous joint: (cos θ, sin θ)
                out[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                out[joint.idx_q] = value
        return out

    order = [model.joints[model.getJointId(name)].idx_v for name in robot.joint_names]
    return model, configuration, order


def close(actual, expected):
    scale = max(np.abs(expected).max(), 1.0)
    np.testing.assert_allclose(actual, expected, rtol=0, atol=RTOL * scale)


@pytest.mark.parametrize("name", sorted(REAL_ARMS))
def test_named_arm_matches_pinocchio_on_the_rigid_arm(name):
    """M = crba (symmetrized), bias = rnea(q, q̇, 0) and G = computeGeneralizedGravity, ≤ 1e-9
    relative, for zonetraj's rigid part (Pinocchio has no damping, armature or friction)."""
    robot = arm(name)
    model, configuration, order = pinocchio_model(robot)
    data = model.createData()
    dyn = robot.dynamics
    assert np.all(np.array([j.armature for j in robot.joints]) == 0)  # URDF has none: M is rigid
    for q, qd, _ in zip(*states(robot, 5, seed=14)):
        pq = configuration(q)
        mass = pinocchio.crba(model, data, pq)
        mass = np.triu(mass) + np.triu(mass, 1).T
        close(dyn.M(q), mass[np.ix_(order, order)])
        bias = dyn.inverse(q, qd, np.zeros(robot.n)) - dyn.passive(q, qd, np.zeros(robot.n))
        pqd = np.zeros(model.nv)
        pqd[order] = qd
        close(bias, pinocchio.rnea(model, data, pq, pqd, np.zeros(model.nv))[order])
        close(dyn.G(q), pinocchio.computeGeneralizedGravity(model, data, pq)[order])


@pytest.mark.parametrize("name", sorted(REAL_ARMS))
def test_named_arm_matches_mujoco_as_loaded(name):
    """M = mj_fullM and τ = mj_inverse on robot.mujoco_model(), damping and armature included
    (xArm7: damping 2–10). MuJoCo's friction loss (xArm7: 1 N·m) is a soft constraint, the
    Coulomb term only where it saturates (docs/model.md): τ is compared without it, and the
    friction where MuJoCo's saturates."""
    robot = arm(name)
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    mass = np.zeros((model.nv, model.nv))
    for q, qd, qdd in zip(*states(robot, 5, seed=15)):
        data.qpos[:], data.qvel[:] = q, qd
        mujoco.mj_forward(model, data)
        data.qacc[:] = qdd  # mj_forward overwrites it
        mujoco.mj_inverse(model, data)
        mujoco.mj_fullM(model, data, mass)
        close(robot.dynamics.M(q), mass)
        friction = np.array([j.frictionloss for j in robot.joints]) * np.sign(qd)
        close(robot.dynamics.inverse(q, qd, qdd) - friction, data.qfrc_inverse + data.qfrc_constraint)
        saturated = np.isclose(np.abs(data.qfrc_constraint), np.abs(friction), rtol=1e-12)
        close(friction[saturated], -data.qfrc_constraint[saturated])


def test_panda_limits_are_the_urdf_file_s():
    """Velocity and effort limits and the joint ranges are the URDF's <limit> values."""
    robot = arm("panda")
    limits = {j.get("name"): j.find("limit").attrib for j in ET.parse(robot.path).getroot().iter("joint")
              if j.find("limit") is not None}
    expected = np.array([[float(limits[n][k]) for k in ("velocity", "effort", "lower", "upper")]
                         for n in robot.joint_names])
    got = Limits.for_robot(robot)
    np.testing.assert_array_equal(got.velocity, expected[:, 0])
    np.testing.assert_array_equal(got.effort, expected[:, 1])
    np.testing.assert_array_equal(robot.bounds, expected[:, 2:])
    assert got.velocity[3] == 2.175
    np.testing.assert_array_equal(Limits.for_robot(robot, velocity=1.0).velocity, np.ones(7))  # still overridable


def test_continuous_joints_get_one_turn():
    kinova = load_robot("kinova")
    types = {j.get("name"): j.get("type") for j in ET.parse(kinova.path).getroot().iter("joint")}
    for joint in kinova.joints:
        if types[joint.name] == "continuous":
            assert joint.range == (-np.pi, np.pi)


def test_missing_extra_names_the_pip_command(monkeypatch):
    def absent(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "distribution", absent)
    with pytest.raises(ModelError, match=r'pip install "zonetraj\[arms\]"'):
        load_robot("panda")


def test_unlocked_panda_is_refused_naming_lock_and_chain():
    path = real_arm_path("panda")
    with pytest.raises(ModelError, match=r"panda_finger_joint1.*panda_finger_joint2.*--lock.*--chain BASE:TIP"):
        load_robot(path)


# A tree: a two-joint arm whose second body carries a finger (slide) and a welded side body
# beside the next hinge; the locked joint follows a free one in body 'upper'. Ranges are in degrees
# (MJCF's default): twist's ±60° holds the values it is locked at below.
TREE = """<mujoco model="tree"><worldbody>
<body name="base" pos="0 0 0.1"><joint name="j0" axis="0 0 1" damping="0.2" armature="0.01"/>
  <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1.5"/>
  <body name="upper" pos="0.3 0 0" euler="0 20 0">
    <joint name="j1" axis="0 1 0" pos="0.01 0 0"/>
    <joint name="twist" axis="1 0 0" pos="0 0.02 0" range="-60 60"/>
    <geom type="box" size="0.1 0.03 0.02" pos="0.1 0.01 0" mass="0.8"/>
    <body name="finger" pos="0.2 0 0.05"><joint name="slide" type="slide" axis="0 0 1" range="0.01 0.04"/>
      <geom type="box" size="0.01 0.01 0.03" mass="0.2"/></body>
    <body name="fore" pos="0.2 0 0"><joint name="j2" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0.25 0 0" size="0.02" mass="0.6"/></body>
  </body></body></worldbody></mujoco>"""


def full_reference(path, locked, q_free, free_names, qd, qdd):
    """M and τ of the unlocked file in MuJoCo, locked joints held at their values with zero
    velocity and acceleration, restricted to the free joints: what welding them must give."""
    model = mujoco.MjModel.from_xml_path(str(path))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT  # the finger touches the forearm
    data = mujoco.MjData(model)
    index = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j): j for j in range(model.njnt)}
    free = [index[n] for n in free_names]
    for name, value in locked.items():
        data.qpos[index[name]] = value
    data.qpos[free], data.qvel[free] = q_free, qd
    mujoco.mj_forward(model, data)
    data.qacc[:] = 0
    data.qacc[free] = qdd
    mujoco.mj_inverse(model, data)
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)
    return mass[np.ix_(free, free)], data.qfrc_inverse[free]


@pytest.mark.parametrize("options, locked", [
    ({"lock": {"twist": 0.4, "slide": None}}, {"twist": 0.4, "slide": 0.025}),  # 0 is outside slide's range
    ({"chain": ("world", "fore")}, {"slide": 0.025}),
    ({"chain": ("base", "fore"), "lock": {"twist": -0.3}}, {"j0": 0.0, "twist": -0.3, "slide": 0.025}),
])
def test_locked_joints_and_cut_chains_equal_the_welded_arm(tmp_path, options, locked):
    """Locking keeps the locked bodies' mass rigidly attached at the locked value: M and τ equal
    the unlocked arm's at that value (MuJoCo), and locking at 0 equals a hand-edited file."""
    path = tmp_path / "tree.xml"
    path.write_text(TREE)
    robot = load_robot(path, **options)
    assert robot.locked == locked
    assert set(robot.joint_names).isdisjoint(locked)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(*robot.bounds.T)
        qd, qdd = rng.uniform(0.5, 2, robot.n) * rng.choice([-1, 1], robot.n), rng.uniform(-3, 3, robot.n)
        mass, tau = full_reference(path, locked, q, robot.joint_names, qd, qdd)
        close(robot.dynamics.M(q), mass)
        close(robot.dynamics.inverse(q, qd, qdd), tau)


def test_lock_at_zero_equals_the_hand_edited_file(tmp_path):
    path = tmp_path / "tree.xml"
    path.write_text(TREE)
    edited = tmp_path / "edited.xml"
    edited.write_text(TREE.replace('<joint name="twist" axis="1 0 0" pos="0 0.02 0" range="-60 60"/>', "")
                      .replace('<body name="finger" pos="0.2 0 0.05"><joint name="slide" type="slide" axis="0 0 1" '
                               'range="0.01 0.04"/>', '<body name="finger" pos="0.2 0 0.07">'))
    locked, welded = load_robot(path, lock={"twist": 0.0, "slide": 0.02}), load_robot(edited)
    q, qd, qdd = np.array([0.3, -0.7, 1.1]), np.array([1.0, -0.5, 0.8]), np.array([0.2, 2.0, -1.0])
    close(locked.dynamics.M(q), welded.dynamics.M(q))
    close(locked.dynamics.inverse(q, qd, qdd), welded.dynamics.inverse(q, qd, qdd))


def urdf(joints: str) -> str:
    links = "".join(f'<link name="{n}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" '
                    'ixy="0" ixz="0" iyz="0"/></inertial><visual><geometry><mesh filename="package://nowhere/x.dae"/>'
                    '</geometry></visual><collision><geometry><mesh filename="package://nowhere/x.stl"/></geometry>'
                    '</collision></link>' for n in ("base", "l1", "l2", "l3"))
    return f'<robot name="toy">{links}{joints}</robot>'


HINGE = ('<joint name="{n}" type="revolute"><parent link="{p}"/><child link="{c}"/><origin xyz="0.2 0 0"/>'
         '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="7" velocity="1.5"/>{extra}</joint>')


def test_urdf_with_package_meshes_loads_and_reports_what_was_dropped(tmp_path, caplog):
    path = tmp_path / "toy.urdf"
    path.write_text(urdf("".join(HINGE.format(n=f"j{i}", p=p, c=c, extra="")
                                 for i, (p, c) in enumerate([("base", "l1"), ("l1", "l2"), ("l2", "l3")]))))
    before = path.read_text()
    with caplog.at_level(logging.INFO, logger="zonetraj"):
        robot = load_robot(path)
    assert "removed 8 <visual>/<collision> elements" in caplog.text
    assert path.read_text() == before and sorted(p.name for p in tmp_path.iterdir()) == ["toy.urdf"]
    np.testing.assert_array_equal(robot.velocity_limits, [1.5] * 3)
    np.testing.assert_array_equal(robot.effort_limits, [7] * 3)
    np.testing.assert_array_equal(robot.bounds, [[-1, 1]] * 3)


def test_urdf_mimic_and_branch_are_refused_naming_lock_and_chain(tmp_path):
    path = tmp_path / "mimic.urdf"
    path.write_text(urdf(HINGE.format(n="j0", p="base", c="l1", extra="")
                         + HINGE.format(n="j1", p="l1", c="l2", extra='<mimic joint="j0"/>')))
    with pytest.raises(ModelError, match=r"--lock j1,j0|--lock j0,j1"):
        load_robot(path)
    path = tmp_path / "branch.urdf"
    path.write_text(urdf(HINGE.format(n="j0", p="base", c="l1", extra="")
                         + HINGE.format(n="j1", p="l1", c="l2", extra="")
                         + HINGE.format(n="j2", p="l1", c="l3", extra="")))
    with pytest.raises(ModelError, match=r"joints j1 on one side, j2 on the other.*--lock j2.*--chain BASE:TIP"):
        load_robot(path)
    assert load_robot(path, chain=("base", "l3")).joint_names == ["j0", "j2"]


def test_cli_takes_lock_and_chain_and_named_arms(tmp_path, capsys):
    path = tmp_path / "tree.xml"
    path.write_text(TREE)
    assert main(["info", str(path), "--lock", "twist=0.2,slide"]) == 0
    assert "3 joints" in capsys.readouterr().out
    assert main(["info", str(path), "--chain", "base:finger"]) == 0  # j1, twist and slide move
    assert "3 joints" in capsys.readouterr().out
    assert main(["info", str(path)]) == 2
    assert "--lock" in capsys.readouterr().err
    assert main(["info", "panda"]) == 0
    assert "7 joints" in capsys.readouterr().out
