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

import numpy as np

from zonetraj.errors import ModelError

_GEOMETRY = ("visual", "collision")
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
_OTHER_URDF_TYPES = ("floating", "planar")  # URDF's, but not joints of a fixed-base serial arm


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
    parser: ET.XMLPullParser[ET.Element] = ET.XMLPullParser(events=("start",))
    with open(path, "rb") as source:
        for chunk in iter(lambda: source.read(1 << 16), b""):
            try:
                parser.feed(chunk)
                for event in parser.read_events():  # raises the ParseError feed() held back
                    element = event[-1]  # a "start" event's element (the only events asked for)
                    return isinstance(element, ET.Element) and element.tag == "robot"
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
    try:
        _check_tree(root)
        _check_limits(root)
    except ModelError as exc:
        raise ModelError(f"URDF {path}: {exc}") from None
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


def _check_limits(root: ET.Element) -> None:
    """Every ``<limit>`` number finite (effort and velocity ≥ 0), and a revolute or prismatic
    joint's lower below its upper: MuJoCo's import reads a reversed, equal or NaN range as no
    range at all, and the joint would move over [−π, π] unnoticed."""
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        if limit is None:
            continue
        name, values = joint.get("name"), {}
        for attribute in ("lower", "upper", "effort", "velocity"):
            text = limit.get(attribute)
            if text is None:
                continue
            try:
                values[attribute] = float(text)
            except ValueError:
                values[attribute] = float("nan")
            if not np.isfinite(values[attribute]) or (attribute in ("effort", "velocity") and values[attribute] < 0):
                kind = "a finite number ≥ 0" if attribute in ("effort", "velocity") else "a finite number"
                raise ModelError(f"joint {name!r} has <limit {attribute}=\"{text}\">: give {kind}")
        given = [attribute for attribute in ("lower", "upper") if attribute in values]
        lower, upper = values.get("lower", 0.0), values.get("upper", 0.0)  # URDF's defaults
        if joint.get("type") in ("revolute", "prismatic") and given and not lower < upper:
            raise ModelError(f"joint {name!r} has <limit lower=\"{lower:g}\" upper=\"{upper:g}\">, an empty range: "
                             "give lower < upper, or make the joint fixed")


def _mass(link: ET.Element) -> float:
    """The ``<inertial><mass value>`` of a link, 0 without one; ModelError for a bad number."""
    mass = link.find("inertial/mass")
    if mass is None:
        return 0.0
    try:
        value = float(mass.get("value", "nan"))
    except ValueError:
        value = float("nan")
    if not value >= 0:  # NaN fails too
        raise ModelError(f"link {link.get('name')!r} has mass {mass.get('value')!r}: give a positive <mass value>")
    return value


def _check_tree(root: ET.Element) -> None:
    """What MuJoCo's URDF import would reject, said in URDF terms with the fix: unknown joint
    types, joints naming missing links, links with two parents (a loop), moving links without mass."""
    links = {name: link for link in root.findall("link") if (name := link.get("name")) is not None}
    parent_joint: dict[str, ET.Element] = {}
    children: dict[str, list[tuple[str, str]]] = {}
    for joint in root.findall("joint"):  # not the <joint> references inside <transmission>
        name, kind = joint.get("name"), joint.get("type")
        if kind in _OTHER_URDF_TYPES:
            raise ModelError(f"joint {name!r} is {kind}: zonetraj models fixed-base serial arms; make it fixed "
                             "or remove it")
        if kind not in _JOINT_TYPES:
            raise ModelError(f"joint {name!r} has type {kind!r}, which URDF does not define: use one of "
                             f"{', '.join(_JOINT_TYPES)}")
        ends: dict[str, str] = {}
        for end in ("parent", "child"):
            element = joint.find(end)
            link = element.get("link") if element is not None else None
            if link not in links:
                raise ModelError(f"joint {name!r} names {end} link {link!r}, which the file does not define: "
                                 "add the link or correct the name")
            ends[end] = link
        child = ends["child"]
        if child in parent_joint:
            raise ModelError(f"link {child!r} is the child of two joints ({parent_joint[child].get('name')!r} and "
                             f"{name!r}): a closed loop cannot be modelled; remove one of them")
        parent_joint[child] = joint
        children.setdefault(ends["parent"], []).append((child, kind))

    carried = _carried_masses(links, children)
    for link, joint in parent_joint.items():
        if joint.get("type") != "fixed" and carried[link] <= 0:
            missing = links[link].find("inertial") is None
            raise ModelError(f"link {link!r} moves (joint {joint.get('name')!r}) but has "
                             f"{'no <inertial>' if missing else 'mass 0'}: give it an <inertial> with a positive "
                             "<mass value> and its <inertia>")


def _carried_masses(links: dict[str, ET.Element], children: dict[str, list[tuple[str, str]]]) -> dict[str, float]:
    """Each link's mass with everything welded to it by fixed joints (what MuJoCo fuses), by a
    walk with a stack of its own: a chain of thousands of links would overflow Python's recursion.
    ModelError for joints that loop (each link has one parent, so a link met again before its
    mass is known is its own ancestor)."""
    carried: dict[str, float] = {}
    entered: set[str] = set()
    for top in links:
        stack = [(top, False)]
        while stack:
            link, expanded = stack.pop()
            welded = [child for child, kind in children.get(link, []) if kind == "fixed"]
            if expanded:
                carried[link] = _mass(links[link]) + sum(carried[child] for child in welded)
            elif link not in carried:
                if link in entered:
                    raise ModelError(f"link {link!r} is its own ancestor: the joints form a loop, which a serial "
                                     "arm cannot have; remove one of them")
                entered.add(link)
                stack.append((link, True))
                stack.extend((child, False) for child in welded)
    return carried
