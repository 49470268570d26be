"""Bad numbers in a model are refused at load, naming the field, the body or joint, and the fix."""

from __future__ import annotations

import logging

import pytest

from zonetraj.errors import ModelError
from zonetraj.model import load_robot

# A hinge and a slide, every number the checks read written out once, so each case below
# changes exactly one of them.
ARM = """<mujoco model="arm2">
  <compiler angle="radian"/>
  <option gravity="{gravity}"/>
  <worldbody>
    <body name="link1" pos="{pos}" quat="{quat}">
      <joint name="j1" type="hinge" axis="{axis}" range="{hinge_range}" damping="{damping}"/>
      <inertial pos="{ipos}" mass="{mass}" diaginertia="{inertia}"/>
      <body name="link2" pos="0 0 1">
        <joint name="j2" type="slide" axis="1 0 0" range="{slide_range}" armature="{armature}"
               stiffness="{stiffness}" frictionloss="{frictionloss}"/>
        <inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="drive" joint="j1" gear="{gear}" forcerange="{forcerange}"/>
  </actuator>
</mujoco>
"""
GOOD = {"gravity": "0 0 -9.81", "pos": "0 0 0", "quat": "1 0 0 0", "axis": "0 0 1", "hinge_range": "-3 3",
        "damping": "0.1", "ipos": "0 0 0.5", "mass": "2", "inertia": "0.2 0.2 0.01", "slide_range": "-0.5 0.5",
        "armature": "0.01", "stiffness": "0", "frictionloss": "0", "gear": "2", "forcerange": "-10 10"}


def write_arm(tmp_path, **changes) -> str:
    path = tmp_path / "arm2.xml"
    path.write_text(ARM.format(**(GOOD | changes)))
    return path


def test_the_good_arm_loads(tmp_path):
    robot = load_robot(write_arm(tmp_path))
    assert robot.joint_names == ["j1", "j2"] and robot.links[0].mass == 2
    assert robot.effort_limits[0] == 20


@pytest.mark.parametrize(("changes", "named"), [
    ({"pos": "nan 0 0"}, "body 'link1' pos [nan, 0, 0] m is not finite"),
    ({"pos": "0 0 1e7"}, "body 'link1' pos [0, 0, 1e+07] m is out of scale"),
    ({"quat": "nan 0 0 1"}, "body 'link1' orientation (quat)"),
    ({"gravity": "0 0 nan"}, "option gravity [0, 0, nan] m/s² is not finite"),
    ({"gravity": "0 0 -1e5"}, "option gravity [0, 0, -100000] m/s² is out of scale"),
    ({"mass": "1e300"}, "body 'link1' mass [1e+300] kg is out of scale"),
    ({"inertia": "1e30 1e30 1e30"}, "body 'link1' principal inertia"),
    ({"ipos": "0 inf 0"}, "body 'link1' centre of mass [0, inf, 0] m is not finite"),
    ({"axis": "0 nan 1"}, "joint 'j1' axis"),
    ({"hinge_range": "-1e10 1e10"}, "joint 'j1' range [-1e+10, 1e+10] rad is out of scale"),
    ({"slide_range": "-inf inf"}, "joint 'j2' range [-inf, inf] m is not finite"),
    ({"slide_range": "-1e10 1e10"}, "joint 'j2' range [-1e+10, 1e+10] m is out of scale"),
    ({"damping": "inf"}, "joint 'j1' damping [inf] N·m·s/rad is not finite"),
    ({"armature": "1e300"}, "joint 'j2' armature [1e+300] kg is out of scale"),
    ({"stiffness": "nan"}, "joint 'j2' stiffness [nan] N/m is not finite"),
    ({"frictionloss": "1e30"}, "joint 'j2' frictionloss [1e+30] N is out of scale"),
    ({"gear": "nan"}, "actuator 'drive' gear [nan, 0, 0, 0, 0, 0] is not finite"),
    ({"forcerange": "-inf inf"}, "actuator 'drive' forcerange [-inf, inf] is not finite"),
], ids=lambda value: "-".join(f"{k}={v}" for k, v in value.items()) if isinstance(value, dict) else None)
def test_bad_number_is_refused_by_name(tmp_path, changes, named):
    with pytest.raises(ModelError) as caught:
        load_robot(write_arm(tmp_path, **changes))
    message = str(caught.value)
    assert named in message and "give " in message, message
    assert "\n" not in message


def test_mujocos_own_warnings_go_to_the_log_not_to_a_file(tmp_path, monkeypatch, caplog):
    """MuJoCo warns about a NaN while parsing; by default it would write MUJOCO_LOG.TXT into
    the working directory."""
    monkeypatch.chdir(tmp_path)
    with caplog.at_level(logging.WARNING, logger="zonetraj"), pytest.raises(ModelError):
        load_robot(write_arm(tmp_path, pos="nan 0 0"))
    assert "MuJoCo: XML contains a 'NaN'" in caplog.text
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
