"""The cell file: ``CELL.toml`` read with :mod:`tomllib` and checked, key by key, into a
:class:`CellSpec` (docs/cells.md gives the schema; examples in ``models/cells/``).

Every key is checked before any work or write: a wrong type or value, a missing required key
and an unknown key are each one :class:`InputError` naming the file, the key and the fix. What
needs the arm (a point's joint count, a tool position's reach) is checked when the points are
resolved (:func:`zonetraj.cells.points.resolve_points`), still before anything is written.
Paths in the file are relative to the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, get_args

from zonetraj._core import checks
from zonetraj._core.tables import Key, array, position, read_toml, string, table
from zonetraj.errors import InputError
from zonetraj.model.energy import ENERGY_MODELS, EnergyModel
from zonetraj.model.mounting import TOOL_SITE, Mounting

CellMode = Literal["inside", "free"]
CELL_MODES: tuple[CellMode, ...] = get_args(CellMode)
IKChoice = Literal["zone", "energy"]
IK_CHOICES: tuple[IKChoice, ...] = get_args(IKChoice)
MODEL_SUFFIXES = (".xml", ".urdf", ".mjcf")


@dataclass(frozen=True)
class PointSpec:
    """A task point: joint values ``q`` (rad or m), or a tool position ``xyz`` (m, world frame
    of the cell) with an optional orientation ``rpy`` of the tool's frame (rad, as ``base_rpy``:
    roll about x, pitch about y, yaw about z, Rz·Ry·Rx), solved by IK with the branch chosen by
    ``ik_choice``."""

    name: str
    q: tuple[float, ...] | None = None
    xyz: tuple[float, float, float] | None = None
    ik_choice: IKChoice = "zone"
    rpy: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class CellSpec:
    """A checked cell file (module docstring).

    Attributes:
        model: a built-in or named arm's name, or the model file's absolute path.
        mounting: the base pose, tool offset and payload (:class:`zonetraj.model.mounting.Mounting`).
        tool: the site or body the points' ``xyz`` are of (the tool offset's site when one is given).
        points: the task points by name, in the file's order.
        moves: the cycle's point names, first = last (a closed cycle): move i goes moves[i] → moves[i+1].
        dwell_s: (len(moves) − 1,) the dwell after each move at its goal, s.
        takt_s: the takt time, s; None for ``minimum`` (every move at its time-optimal duration).
        mode: the planning mode of every move (``inside`` the zone or ``free`` of it).
        energy: the energy model minimized and reported (:data:`zonetraj.model.ENERGY_MODELS`).
    """

    path: Path
    name: str
    model: str
    mounting: Mounting
    tool: str | None
    points: dict[str, PointSpec]
    moves: tuple[str, ...]
    dwell_s: tuple[float, ...]
    takt_s: float | None
    mode: CellMode
    energy: EnergyModel

    @property
    def move_names(self) -> list[str]:
        """``01_home-pick``, …: each move's number and endpoints (file names under ``moves/``)."""
        width = max(2, len(str(len(self.moves) - 1)))
        return [f"{i + 1:0{width}d}_{a}-{b}" for i, (a, b) in enumerate(zip(self.moves[:-1], self.moves[1:]))]


def _vector(value: Any, key: Key, what: str) -> tuple[float, ...]:
    return tuple(checks.real(v, str(key / k)) for k, v in enumerate(array(value, key, what)))


def _triple(value: Any, key: Key, what: str) -> tuple[float, float, float]:
    items = _vector(value, key, what)
    if len(items) != 3:
        raise key.error(f"must be 3 numbers ({what}), got {value!r}")
    return items[0], items[1], items[2]


def _arm(data: Any, key: Key, folder: Path) -> tuple[str, Mounting, str | None]:
    allowed = {"model": "a built-in or named arm, or an MJCF/URDF path relative to the cell file",
               "base_xyz": "the base's position [x, y, z], m", "base_rpy": "the base's roll, pitch, yaw, rad",
               "tool": "the site or body the points' xyz are of",
               "tool_body": "the body a tool offset is fixed to", "tool_offset": "the tool point [x, y, z] in "
               "tool_body's frame, m", "payload_body": "the body the payload sits on",
               "payload_kg": "the payload's mass, kg", "payload_pos": "the payload's position in payload_body, m"}
    arm = table(data, key, allowed, required=("model",))
    model = string(arm["model"], key / "model", "an arm name or a model path")
    if model.endswith(MODEL_SUFFIXES) or "/" in model:
        resolved = folder / model
        if not resolved.is_file():
            raise (key / "model").error(f"{resolved} is not a file: give a model path relative to the cell file, "
                                        "or a built-in or named arm")
        model = str(resolved)
    if "tool" in arm and "tool_body" in arm:
        raise (key / "tool").error("and tool_body are both given: give tool (a site or body) or tool_body with "
                                   "tool_offset, not both")
    if "tool_offset" in arm and "tool_body" not in arm:
        raise (key / "tool_offset").error("needs the body it is fixed to: give tool_body")
    if ("payload_kg" in arm) != ("payload_body" in arm):
        given, needed = ("payload_kg", "payload_body") if "payload_kg" in arm else ("payload_body", "payload_kg")
        raise (key / given).error(f"needs {needed}: a payload is a mass on a body")
    if "payload_pos" in arm and "payload_kg" not in arm:
        raise (key / "payload_pos").error("needs payload_body and payload_kg")
    payload_kg = checks.real(arm.get("payload_kg", 0.0), str(key / "payload_kg"))
    if payload_kg < 0:
        raise (key / "payload_kg").error(f"{payload_kg:g} is negative: give a mass ≥ 0 kg")
    tool_body = string(arm["tool_body"], key / "tool_body", "a body name") if "tool_body" in arm else None
    mounting = Mounting(
        base_xyz=position(arm.get("base_xyz", [0.0, 0.0, 0.0]), key / "base_xyz"),
        base_rpy=_triple(arm.get("base_rpy", [0.0, 0.0, 0.0]), key / "base_rpy", "roll, pitch, yaw in rad"),
        tool_body=tool_body,
        tool_offset=position(arm.get("tool_offset", [0.0, 0.0, 0.0]), key / "tool_offset"),
        payload_body=string(arm["payload_body"], key / "payload_body", "a body name") if "payload_body" in arm
        else None,
        payload_kg=payload_kg,
        payload_pos=position(arm.get("payload_pos", [0.0, 0.0, 0.0]), key / "payload_pos"))
    tool = TOOL_SITE if tool_body else (string(arm["tool"], key / "tool", "a site or body name") if "tool" in arm
                                        else None)
    return model, mounting, tool


def _points(data: Any, key: Key, default_choice: IKChoice, tool: str | None) -> dict[str, PointSpec]:
    if not isinstance(data, dict) or not data:
        raise key.error("must be tables [points.NAME] with q = [...] or xyz = [...]: give the cycle's points")
    allowed = {"q": "the joint values, rad or m", "xyz": "the tool position [x, y, z], m",
               "rpy": "the tool frame's roll, pitch, yaw with xyz, rad",
               "ik_choice": f"how the IK branch is chosen: {', '.join(IK_CHOICES)}"}
    points = {}
    for name, entry in data.items():
        at = Key(key.path, f"points.{name}")
        point = table(entry, at, allowed)
        if ("q" in point) == ("xyz" in point):
            raise at.error("give exactly one of q (joint values) or xyz (a tool position solved by IK)")
        if "rpy" in point and "xyz" not in point:
            raise (at / "rpy").error("orients a tool position: give xyz with it, or q alone")
        if "ik_choice" in point and "xyz" not in point:
            raise (at / "ik_choice").error("applies to xyz points only: a point given by q needs no IK")
        if "xyz" in point and tool is None:
            raise (at / "xyz").error("is a tool position, but [arm] names no tool: set [arm] tool (a site or "
                                     "body) or tool_body and tool_offset")
        points[name] = PointSpec(
            name=name, q=_vector(point["q"], at / "q", "joint values") if "q" in point else None,
            xyz=position(point["xyz"], at / "xyz") if "xyz" in point else None,
            ik_choice=checks.choice(point.get("ik_choice", default_choice), IK_CHOICES, str(at / "ik_choice")),
            rpy=_triple(point["rpy"], at / "rpy", "roll, pitch, yaw in rad") if "rpy" in point else None)
    return points


def _cycle(data: Any, key: Key, points: dict[str, PointSpec]) -> tuple[tuple[str, ...], tuple[float, ...]]:
    cycle = table(data, key, {"moves": "the point names in visiting order, first = last (a closed cycle)",
                              "dwell_s": "the dwell at each stop, s: one number, or one per move"},
                  required=("moves",))
    moves = tuple(string(name, key / "moves" / k, "a point name")
                  for k, name in enumerate(array(cycle["moves"], key / "moves", "point names")))
    unknown = [name for name in moves if name not in points]
    if unknown:
        raise (key / "moves").error(f"{unknown[0]!r} is not a point: give names of [points.NAME] "
                                    f"({', '.join(points)})")
    if len(moves) < 3:
        raise (key / "moves").error(f"{list(moves)} has fewer than 2 moves: give at least 3 names, first = last")
    if moves[0] != moves[-1]:
        raise (key / "moves").error(f"ends at {moves[-1]!r}, not where it starts ({moves[0]!r}): a cycle is closed, "
                                    f"add {moves[0]!r} at the end")
    repeated = [k for k in range(len(moves) - 1) if moves[k] == moves[k + 1]]
    if repeated:
        raise (key / "moves").error(f"stays at {moves[repeated[0]]!r} (names {repeated[0]} and {repeated[0] + 1}): "
                                    "a dwell is not a move, give it in dwell_s")
    count = len(moves) - 1
    value = cycle.get("dwell_s", 0.0)
    dwells = ([value] * count if not isinstance(value, list)
              else array(value, key / "dwell_s", f"{count} dwells, s, one per move"))
    if len(dwells) != count:
        raise (key / "dwell_s").error(f"has {len(dwells)} values for {count} moves: give one number, or one per move "
                                      "(the dwell at its goal)")
    checked = tuple(checks.real(v, str(key / "dwell_s" / k if isinstance(value, list) else key / "dwell_s"))
                    for k, v in enumerate(dwells))
    negative = [v for v in checked if v < 0]
    if negative:
        raise (key / "dwell_s").error(f"{negative[0]:g} is negative: give dwells ≥ 0 s")
    return moves, checked


def read_cell(path: str | Path) -> CellSpec:
    """The checked cell of the TOML file ``path`` (module docstring; docs/cells.md).

    Raises:
        InputError: the file cannot be read or parsed, or a key is unknown, missing, of the
            wrong type or out of range (the message names the file, the key and the fix).
    """
    path = Path(path)
    data = read_toml(path, "the cell file", "a CELL.toml")
    top = {"name": "the cell's name (the report's title)", "takt_s": 'the takt time, s, or "minimum"',
           "mode": f"the planning mode: {', '.join(CELL_MODES)}",
           "energy": f"the energy model: {', '.join(ENERGY_MODELS)}",
           "ik_choice": f"how IK branches are chosen: {', '.join(IK_CHOICES)}",
           "arm": "[arm]: model, base pose, tool, payload", "points": "[points.NAME]: q or xyz",
           "cycle": "[cycle]: moves and dwell_s",
           "layout": "[layout]: the placement region of zonetraj layout (read by zonetraj.layout.spec)"}
    unknown = [name for name in data if name not in top]
    if unknown:
        raise InputError(f"{path}: unknown table or key {unknown[0]!r}; allowed: {', '.join(top)}")
    missing = [name for name in ("arm", "points", "cycle", "takt_s") if name not in data]
    if missing:
        raise InputError(f"{path}: missing {missing[0]!r}: give {top[missing[0]]}")
    top_key = lambda name: Key(path, "top level", name)
    takt = data["takt_s"]
    if takt == "minimum":
        takt_s = None
    elif isinstance(takt, str):
        raise top_key("takt_s").error(f'{takt!r} is neither a number of seconds nor "minimum"')
    else:
        takt_s = checks.duration(takt, str(top_key("takt_s")))
    model, mounting, tool = _arm(data["arm"], Key(path, "arm"), path.resolve().parent)
    choice = checks.choice(data.get("ik_choice", "zone"), IK_CHOICES, str(top_key("ik_choice")))
    points = _points(data["points"], Key(path, "points"), choice, tool)
    moves, dwells = _cycle(data["cycle"], Key(path, "cycle"), points)
    unused = [name for name in points if name not in moves]
    if unused:
        raise Key(path, f"points.{unused[0]}").error("is not in [cycle] moves: use it or remove it")
    return CellSpec(path=path, name=string(data.get("name", path.stem), top_key("name"), "a title"), model=model,
                    mounting=mounting, tool=tool, points=points, moves=moves, dwell_s=dwells, takt_s=takt_s,
                    mode=checks.choice(data.get("mode", "inside"), CELL_MODES, str(top_key("mode"))),
                    energy=checks.choice(data.get("energy", "mechanical"), ENERGY_MODELS, str(top_key("energy"))))
