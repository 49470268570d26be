"""A vendor's URDF made ready for MuJoCo's compiler, and what the URDF holds that MJCF cannot.

The dynamics need only each link's ``<inertial>``; the ``<visual>`` and ``<collision>`` geometry
names meshes (often by ``package://`` paths, or in ``.dae`` files) that stop MuJoCo's compiler.
So the geometry is removed from a copy of the XML, parsed with the standard library, and MuJoCo
compiles that string: the user's folder is never written, and the numbers are the file's own
(saving a URDF-loaded model with ``mj_saveLastXML`` would round them).

MuJoCo's URDF import reads ``<limit lower upper effort>`` into the joint's range and
``actfrcrange`` and ``<dynamics damping friction>`` into its passive terms; URDF's velocity
limit has no MJCF counterpart, so :func:`read_urdf` returns it beside the XML.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from zonetraj.errors import ModelError

_GEOMETRY = ("visual", "collision")


@dataclass(frozen=True)
class UrdfText:
    """A URDF prepared for MuJoCo.

    Attributes:
        xml: the URDF without its visual and collision elements.
        dropped: how many ``<visual>`` and ``<collision>`` elements were removed.
        velocity_limits: joint name → ``<limit velocity>`` (rad/s or m/s), for the joints that
            give a positive one.
    """

    xml: str
    dropped: int
    velocity_limits: dict[str, float]


def is_urdf(path: Path) -> bool:
    """Whether ``path`` holds URDF (its root element is ``<robot>``) rather than MJCF."""
    if path.suffix.lower() == ".urdf":
        return True
    # A pull parser fed by hand, not iterparse: iterparse's generator, left after the first
    # event, closes its file whenever the garbage collector gets to it, and a Ctrl-C arriving
    # then is swallowed as an exception in a finalizer.
    parser = ET.XMLPullParser(events=("start",))
    with open(path, "rb") as source:
        for chunk in iter(lambda: source.read(1 << 16), b""):
            try:
                parser.feed(chunk)
                for _, element in parser.read_events():  # raises the ParseError feed() held back
                    return element.tag == "robot"
            except ET.ParseError:
                return False  # MuJoCo's parser reports the error with its line
    return False


def read_urdf(path: Path) -> UrdfText:
    """The URDF of ``path`` without visual and collision geometry, with its velocity limits.

    Raises:
        ModelError: the file is not well-formed XML.
    """
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ModelError(f"cannot read URDF {path}: {exc}; fix the XML") from exc
    dropped = 0
    for link in root.iter("link"):
        for element in [child for child in link if child.tag in _GEOMETRY]:
            link.remove(element)
            dropped += 1
    velocity: dict[str, float] = {}
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        value = float(limit.get("velocity", "0")) if limit is not None else 0.0
        if value > 0:  # 0 (or absent) is the URDF default: no limit given
            velocity[joint.get("name", "")] = value
    return UrdfText(xml=ET.tostring(root, encoding="unicode"), dropped=dropped, velocity_limits=velocity)
