"""What the dynamics do not model is refused (ModelError) or warned about by name on load."""

from __future__ import annotations

import logging

import pytest

from zonetraj.errors import ModelError
from zonetraj.model import load_robot

ARM = ('<body name="upper"><joint name="shoulder" axis="0 1 0" {joint}/><geom name="g1" size="0.05" {geom}/>'
       '<body name="fore" pos="0.5 0 0" {body}><joint name="elbow" axis="0 1 0"/>'
       '<geom name="g2" size="0.05" pos="0.2 0 0" {geom}/><site name="tip" pos="0.4 0 0"/></body></body>')


def write(tmp_path, *, joint="", geom='contype="0" conaffinity="0"', body="", world="", extra="", option=""):
    path = tmp_path / "arm.xml"
    path.write_text(f"<mujoco>{option}<worldbody>{world}{ARM.format(joint=joint, geom=geom, body=body)}</worldbody>"
                    f"{extra}</mujoco>")
    return path


@pytest.mark.parametrize("parts, named", [
    ({"extra": '<equality><joint name="mimic" joint1="shoulder" joint2="elbow"/></equality>'},
     r"equality constraint 'mimic' \(joint\) couples the motion.*active=\"false\""),
    ({"extra": '<tendon><fixed name="belt" stiffness="3"><joint joint="shoulder" coef="1"/>'
               '<joint joint="elbow" coef="-1"/></fixed></tendon>'},
     r"tendon 'belt' has stiffness, which zonetraj's dynamics do not model"),
    ({"extra": '<tendon><fixed name="cable"><joint joint="elbow" coef="1"/></fixed></tendon>'
               '<actuator><motor name="pull" tendon="cable"/></actuator>'},
     r"tendon 'cable' has an actuator"),
    ({"body": 'gravcomp="1"'}, r"bodies 'fore' have gravcomp"),
    ({"option": '<option density="1.2"/>'}, r"fluid forces \(option density = 1.2, viscosity = 0\)"),
    ({"joint": 'damping="1 0.5"'}, r"joints 'shoulder' have nonlinear or plastic springs or dampers"),
])
def test_parts_that_change_the_dynamics_are_refused_by_name(tmp_path, parts, named):
    with pytest.raises(ModelError, match=named):
        load_robot(write(tmp_path, **parts))


def test_parts_that_leave_free_motion_alone_are_warned_about_by_name(tmp_path, caplog):
    """Colliding geoms (the world's floor against both links: MuJoCo filters parent and child
    but not the world), an inactive equality, a tendon that only measures a length and an
    actuator on a site are warned about on the zonetraj logger, and the arm loads."""
    path = write(tmp_path, geom="", world='<geom name="floor" type="plane" size="1 1 0.1" pos="0 0 -1"/>',
                 extra='<equality><joint name="latch" joint1="shoulder" joint2="elbow" active="false"/></equality>'
                       '<tendon><fixed name="gauge"><joint joint="elbow" coef="1"/></fixed></tendon>'
                       '<actuator><motor name="push" site="tip" gear="1 0 0 0 0 0"/></actuator>')
    with caplog.at_level(logging.WARNING, logger="zonetraj"):
        robot = load_robot(path)
    assert robot.n == 2
    text = " ".join(record.getMessage() for record in caplog.records)
    assert "geoms 'floor', 'g1', 'g2' can collide" in text and "replay disables them" in text
    assert "inactive equality constraints 'latch' are ignored" in text
    assert "actuators 'push' do not drive a joint directly" in text
    assert "tendons 'gauge' exert no force" in text
    assert all(record.name.startswith("zonetraj") for record in caplog.records)


def test_a_parent_and_child_do_not_collide_and_silenced_geoms_are_quiet(tmp_path, caplog):
    """MuJoCo filters contacts between a body and its parent: the two links alone raise no warning."""
    with caplog.at_level(logging.WARNING, logger="zonetraj"):
        load_robot(write(tmp_path, geom=""))
        load_robot(write(tmp_path))
    assert not caplog.records
