"""Malformed URDFs: each gives one clear error naming the element and the fix, before MuJoCo's
compiler sees the file; a missing mesh does not matter (the geometry is dropped and said)."""

from __future__ import annotations

import logging

import pytest

from zonetraj import load_robot
from zonetraj.cli import main
from zonetraj.errors import ModelError

_INERTIAL = ('<inertial><origin xyz="0.1 0 0"/><mass value="{mass}"/>'
             '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>')
_LIMIT = '<limit lower="-1" upper="1" effort="10" velocity="2"/>'


def _urdf(first_inertial: str = _INERTIAL.format(mass=1), first_geometry: str = "", second_mass: str = "1",
          first_type: str = "revolute", extra: str = "") -> str:
    """A two-link arm (base → a → b), with one part replaced."""
    return f"""<robot name="two">
  <link name="base"/>
  <link name="a">{first_inertial}{first_geometry}</link>
  <link name="b">{_INERTIAL.format(mass=second_mass)}</link>
  <joint name="j1" type="{first_type}"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>{_LIMIT}</joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>{_LIMIT}</joint>
  {extra}
  <transmission name="t1"><joint name="j1"/></transmission>
</robot>
"""


def _limited(limit: str) -> str:
    """The arm with its first joint's <limit> replaced."""
    return _urdf().replace(_LIMIT, limit, 1)


_LOOP = f'<joint name="j3" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 1 0"/>{_LIMIT}</joint>'
CORPUS = {
    "missing inertial": (_urdf(first_inertial=""), "link 'a' moves (joint 'j1') but has no <inertial>: give it an "
                         "<inertial> with a positive <mass value> and its <inertia>"),
    "zero mass": (_urdf(second_mass="0"), "link 'b' moves (joint 'j2') but has mass 0: give it an <inertial> with a "
                  "positive <mass value> and its <inertia>"),
    "negative mass": (_urdf(second_mass="-1"), "link 'b' has mass '-1': give a positive <mass value>"),
    "mass not a number": (_urdf(second_mass="heavy"), "link 'b' has mass 'heavy': give a positive <mass value>"),
    "a loop": (_urdf(extra=_LOOP), "link 'a' is the child of two joints ('j1' and 'j3'): a closed loop cannot be "
               "modelled; remove one of them"),
    "unknown joint type": (_urdf(first_type="screw"), "joint 'j1' has type 'screw', which URDF does not define: use "
                           "one of revolute, continuous, prismatic, fixed"),
    "floating joint": (_urdf(first_type="floating"), "joint 'j1' is floating: zonetraj models fixed-base serial arms; "
                       "make it fixed or remove it"),
    "reversed range": (_limited('<limit lower="2" upper="-2" effort="10"/>'), 'joint \'j1\' has <limit lower="2" '
                       'upper="-2">, an empty range: give lower < upper, or make the joint fixed'),
    "equal range": (_limited('<limit lower="0.5" upper="0.5"/>'), 'joint \'j1\' has <limit lower="0.5" upper="0.5">, '
                    'an empty range: give lower < upper, or make the joint fixed'),
    "NaN lower": (_limited('<limit lower="nan" upper="1"/>'), 'joint \'j1\' has <limit lower="nan">: give a finite '
                  'number'),
    "a word as upper": (_limited('<limit lower="-1" upper="far"/>'), 'joint \'j1\' has <limit upper="far">: give a '
                        'finite number'),
    "negative effort": (_limited('<limit lower="-1" upper="1" effort="-5"/>'), 'joint \'j1\' has <limit '
                        'effort="-5">: give a finite number ≥ 0'),
    "infinite velocity": (_limited('<limit lower="-1" upper="1" velocity="inf"/>'), 'joint \'j1\' has <limit '
                          'velocity="inf">: give a finite number ≥ 0'),
    "missing link": (_urdf(extra='<joint name="j3" type="fixed"><parent link="nowhere"/><child link="b"/></joint>'),
                     "joint 'j3' names parent link 'nowhere', which the file does not define: add the link or correct "
                     "the name"),
}


@pytest.mark.parametrize("name", CORPUS)
def test_each_malformed_urdf_gives_its_one_line_error(tmp_path, capsys, name):
    text, message = CORPUS[name]
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    with pytest.raises(ModelError) as caught:
        load_robot(path)
    assert str(caught.value) == f"URDF {path}: {message}"
    assert main(["info", str(path)]) == 2
    assert capsys.readouterr().err == f"zonetraj: error: URDF {path}: {message}\n"


def test_a_missing_mesh_is_dropped_with_the_other_geometry_and_said(tmp_path, caplog):
    mesh = '<visual><geometry><mesh filename="package://nowhere/meshes/a.stl"/></geometry></visual>'
    path = tmp_path / "arm.urdf"
    path.write_text(_urdf(first_geometry=mesh))
    with caplog.at_level(logging.INFO, logger="zonetraj"):
        robot = load_robot(path)
    assert robot.joint_names == ["j1", "j2"]
    assert ("model arm.urdf: removed 1 <visual>/<collision> elements (the dynamics need only <inertial>)"
            in [r.getMessage() for r in caplog.records])


def test_a_welded_child_carries_the_mass_of_a_link_without_inertial(tmp_path):
    """MuJoCo fuses links on fixed joints: a moving link with no <inertial> of its own is fine when
    what is welded to it has mass (the check follows the fusion, not the letter)."""
    welded = (f'<link name="a_mass">{_INERTIAL.format(mass=1)}</link>'
              '<joint name="weld" type="fixed"><parent link="a"/><child link="a_mass"/></joint>')
    path = tmp_path / "arm.urdf"
    path.write_text(_urdf(first_inertial="", extra=welded))
    assert load_robot(path).n == 2
