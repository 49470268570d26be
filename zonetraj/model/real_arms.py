"""Industrial arms by name (``"panda"``, ``"ur5"``, …) from the URDFs of ``example-robot-data``.

That package (the optional extra ``zonetraj[arms]``) ships URDFs and meshes but no Python module,
so its files are found through its distribution's metadata. Each arm loads from its unmodified
URDF with its gripper's joints locked, which leaves the serial arm zonetraj models.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

from zonetraj.errors import ModelError

_DISTRIBUTION = "example-robot-data"
_ROBOTS = "cmeel.prefix/share/example-robot-data/robots"


@dataclass(frozen=True)
class RealArm:
    """A named arm: its URDF below the package's ``robots`` folder and the joints locked by
    default (at their default values, :mod:`zonetraj.model.locking`)."""

    urdf: str
    locked: tuple[str, ...] = ()
    what: str = ""


# The Kinova Jaco2 (j2s6s200) URDF has its fingers on fixed joints; the Panda's two fingers are
# prismatic joints, the second a <mimic> of the first, both locked (closed, at 0).
REAL_ARMS: dict[str, RealArm] = {
    "panda": RealArm("panda_description/urdf/panda.urdf", ("panda_finger_joint1", "panda_finger_joint2"),
                     "Franka Emika Panda, 7 joints, fingers locked"),
    "ur5": RealArm("ur_description/urdf/ur5_robot.urdf", (), "Universal Robots UR5, 6 joints"),
    "ur10": RealArm("ur_description/urdf/ur10_robot.urdf", (), "Universal Robots UR10, 6 joints"),
    "xarm7": RealArm("xarm_description/urdf/xarm7.urdf", (), "UFactory xArm7, 7 joints"),
    "kinova": RealArm("kinova_description/robots/kinova.urdf", (), "Kinova Jaco2 j2s6s200, 6 joints"),
}


def real_arm_path(name: str) -> Path:
    """The URDF file of the named arm ``name`` (a key of :data:`REAL_ARMS`).

    Raises:
        ModelError: ``example-robot-data`` is not installed (the message gives the pip command),
            or it lacks the file.
    """
    try:
        distribution = importlib.metadata.distribution(_DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise ModelError(f"the arm {name!r} comes from the package example-robot-data, which is not installed: "
                         'pip install "zonetraj[arms]"') from None
    path = Path(str(distribution.locate_file(_ROBOTS))) / REAL_ARMS[name].urdf
    if not path.is_file():
        raise ModelError(f"the arm {name!r}: example-robot-data {distribution.version} has no {REAL_ARMS[name].urdf}; "
                         'reinstall it with pip install --force-reinstall "zonetraj[arms]"')
    return path
