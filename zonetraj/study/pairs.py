"""Where the study's motions start and end: start/goal pairs drawn inside the zone from a seed,
read from a CSV file, or the one default pair (25 % and 75 % of every joint range, moved into
the zone).

A pairs file is a CSV with a header row and the columns ``start`` and ``goal`` (and optionally
``pair``, a name), one pair per row; each configuration is q1,…,qn in the model's joint order,
rad or m, quoted because it holds commas::

    pair,start,goal
    p01,"1.2,-0.1,0.4","4.0,0.2,-0.9"

:func:`pairs_csv` writes the same form, so a study's ``pairs.csv`` can be run again.
"""

from __future__ import annotations

import csv
import io
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.robot import Robot
from zonetraj.study._arguments import arm, robot_and_zone
from zonetraj.zones.placement import pairs_in_zone, project_into_zone
from zonetraj.zones.zone import Zone

# Endpoints by default: the points at these fractions of every joint range, moved into the zone.
DEFAULT_ENDPOINT_FRACTIONS = (0.25, 0.75)
# How deep inside the zone (units of g) endpoints are put or drawn: twice the planner's default
# zone margin, so that they pass its endpoint check.
ENDPOINT_MARGIN = 1e-2
# Drawn pairs are at least this far apart in range-normalized joint space (each joint's range
# counts 1): a real motion, not a twitch. Random points in a 3-D unit box are 0.66 apart on
# average.
MIN_PAIR_DISTANCE = 0.5
# `zonetraj run`'s pairs by default, in the zone and in each control region: about 275 s for rpr3
# with the two default controls on the idle 2-core machine of README (about 6 s a pair and region,
# nearly all of it planning), and at least 8.
DEFAULT_PAIRS = 15
# On longer arms a pair costs minutes (the Panda: about 5 min of planning for its five modes on
# that machine, docs/study.md), so the default there is a small study that ends in about 15 min.
LONG_ARM_JOINTS = 4
LONG_ARM_PAIRS = 3
DEFAULT_SEED = 0
COLUMNS = ("pair", "start", "goal")
# The most rows a pairs file may hold: at seconds to minutes of planning a pair, more is a study of
# weeks (and a file of millions of rows a mistake, refused before its rows are parsed).
MAX_PAIRS = 10_000


def default_pair_count(n: int) -> int:
    """`zonetraj run`'s number of drawn pairs for an arm of ``n`` joints."""
    return LONG_ARM_PAIRS if checks.integer(n, "n", minimum=1) >= LONG_ARM_JOINTS else DEFAULT_PAIRS


@dataclass(frozen=True)
class Pair:
    """One motion of the study: its ``name`` (the folder DIR/pairs/<name>/) and ``start``,
    ``goal`` (n,), rad or m."""

    name: str
    start: np.ndarray
    goal: np.ndarray


def pair_names(count: int) -> list[str]:
    """p01, p02, … (zero-padded to sort in order; at least two digits)."""
    count = checks.integer(count, "count", minimum=0)
    width = max(2, len(str(count)))
    return [f"p{k:0{width}d}" for k in range(1, count + 1)]


def default_endpoints(robot: Robot, zone: Zone) -> tuple[np.ndarray, np.ndarray]:
    """Start and goal (n,) each: the configurations at 25% and 75% of every joint range, moved to
    the nearest point inside the zone (range-normalized distance) — the goal within the start's
    connected part of the zone, so that an inside motion exists."""
    robot_and_zone(robot, zone)
    low, high = robot.bounds.T
    start_target, goal_target = (low + f * (high - low) for f in DEFAULT_ENDPOINT_FRACTIONS)
    start = project_into_zone(robot, zone, start_target, ENDPOINT_MARGIN)
    part = zone.part(start)
    if part is not None and zone.part(project_into_zone(robot, zone, goal_target, ENDPOINT_MARGIN)) != part:
        goal_target = zone.nearest_in_part(part, goal_target)
    return start, project_into_zone(robot, zone, goal_target, ENDPOINT_MARGIN)


def draw_pairs(robot: Robot, zone: Zone, count: int, seed: int, *,
               min_distance: float = MIN_PAIR_DISTANCE) -> list[Pair]:
    """``count`` start/goal pairs drawn uniformly in the joint box from ``seed``, kept when both
    endpoints lie inside the zone with g ≤ −2·ENDPOINT_MARGIN (what the planner's inside mode
    accepts, with room to spare), in one connected part of it (so an inside motion exists), at
    least ``min_distance`` apart in range-normalized coordinates
    (:func:`zonetraj.zones.pairs_in_zone` without projection: the endpoints spread uniformly
    over the zone). The first k pairs of a larger count are the k pairs of a smaller one.

    Raises:
        InputError: an argument is not of its type (count an integer ≥ 1, seed ≥ 0, min_distance
            > 0), or too few pairs found (the zone is too small to draw from).
    """
    robot_and_zone(robot, zone)
    count = checks.integer(count, "count", minimum=0)
    min_distance = checks.real(min_distance, "min_distance", positive=True)
    if count < 1:
        raise InputError(f"--pairs {count}: give at least one pair")
    drawn = pairs_in_zone(robot, zone, count, seed, min_separation=min_distance, margin=ENDPOINT_MARGIN,
                          project=False)
    return [Pair(name, start, goal) for name, (start, goal) in zip(pair_names(count), drawn)]


def drawn_source(seed: int, min_distance: float = MIN_PAIR_DISTANCE) -> str:
    """How :func:`draw_pairs` chose its pairs, in words (for the report)."""
    seed, min_distance = checks.integer(seed, "seed", minimum=0), checks.real(min_distance, "min_distance")
    return (f"drawn from seed {seed} uniformly in the joint box and kept when both endpoints lie inside the zone "
            f"with g ≤ −{2 * ENDPOINT_MARGIN:g}, in one connected part of it, at least {min_distance:g} apart in "
            "range-normalized joint coordinates")


def _configuration(text: str, robot: Robot, where: str) -> np.ndarray:
    try:
        q = np.array([float(v) for v in text.replace(",", " ").split()])
    except ValueError:
        raise InputError(f"{where}: {text!r} is not a list of numbers q1,…,qn") from None
    if q.size != robot.n or not np.all(np.isfinite(q)):
        raise InputError(f"{where}: {text!r} must be {robot.n} finite numbers, one per joint of {robot.name} "
                         f"({', '.join(robot.joint_names)})")
    low, high = robot.bounds.T
    beyond = np.flatnonzero((q < low - 1e-9) | (q > high + 1e-9))  # the planner's tolerance
    if beyond.size:
        j = beyond[0]
        raise InputError(f"{where}: {robot.joint_names[j]} = {q[j]:g} not in [{low[j]:g}, {high[j]:g}]: give "
                         "configurations within the joint ranges")
    return np.clip(q, low, high)


def _names(rows: list[dict], header: list[str], path: Path) -> list[str]:
    """Each row's pair name: its ``pair`` cell, or when blank its row's default name (p01, p02,
    …), or the next default name no row gives when another row gives that one."""
    given: dict[str, int] = {}  # name → line
    for number, row in enumerate(rows, start=2):
        where = f"pairs file {path} line {number}"
        if None in row or any(row.get(name) is None for name in header):
            raise InputError(f"{where}: expected {len(header)} cells ({','.join(header)}); quote each configuration")
        name = (row.get("pair") or "").strip()
        if not name:
            continue
        if not name.replace("-", "").replace("_", "").isalnum():
            raise InputError(f"{where}: pair name {name!r} is not a plain name (letters, digits, - and _)")
        if name in given:
            raise InputError(f"{where}: pair name {name!r} is the name of line {given[name]} too: give each pair "
                             "its own name")
        given[name] = number
    width = max(2, len(str(len(rows))))
    defaults = (f"p{k:0{width}d}" for k in itertools.count(1))
    names, taken = [], set(given)
    for k, row in enumerate(rows, start=1):
        name = (row.get("pair") or "").strip()
        if not name:
            name = f"p{k:0{width}d}"
            while name in taken:
                name = next(defaults)
            taken.add(name)
        names.append(name)
    return names


def read_pairs(path: str | Path, robot: Robot) -> list[Pair]:
    """The pairs of a pairs file (module docstring) for ``robot``, in time linear in its size.
    A row without a name is named as :func:`pair_names` names its row (p01 for the first), or,
    when another row gives that name, the first default name no row gives.

    Raises:
        InputError: the file is missing or unreadable, lacks a ``start`` or ``goal`` column, has
            another column or one twice, a row whose configuration is not n finite numbers within
            the joint ranges, a pair whose start equals its goal, a repeated name, more than
            MAX_PAIRS rows, or no rows; the message names the file, the line and the fix.
    """
    checks.instance(path, (str, Path), "path", "the pairs CSV's path")
    arm(robot)
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"pairs file {path}: cannot read it ({exc.__class__.__name__}: {exc}); give a CSV with "
                         "columns start,goal") from None
    reader = csv.DictReader(io.StringIO(text))
    header = [name.strip() for name in reader.fieldnames or []]
    missing = [name for name in ("start", "goal") if name not in header]
    unknown = [name for name in header if name not in COLUMNS]
    repeated = [name for name in COLUMNS if header.count(name) > 1]
    if missing or unknown or repeated:
        problem = (f"has no column {' or '.join(missing)}" if missing
                   else f"has unknown column(s) {', '.join(unknown)}" if unknown
                   else f"has the column {repeated[0]} {header.count(repeated[0])} times")
        raise InputError(f"pairs file {path} {problem}: its header must be start,goal (or pair,start,goal), "
                         'each cell q1,…,qn in quotes, e.g. "0.1,0.2,0.3"')
    reader.fieldnames = header
    rows = list(itertools.islice(reader, MAX_PAIRS + 1))
    if len(rows) > MAX_PAIRS:
        raise InputError(f"pairs file {path} has more than {MAX_PAIRS} pairs (MAX_PAIRS), a study that would run "
                         "for weeks: split it into files of fewer pairs")
    pairs: list[Pair] = []
    for number, (row, name) in enumerate(zip(rows, _names(rows, header, path)), start=2):
        where = f"pairs file {path} line {number}"
        start = _configuration(row["start"], robot, f"{where}, start")
        goal = _configuration(row["goal"], robot, f"{where}, goal")
        if np.array_equal(start, goal):
            raise InputError(f"{where}: start equals goal, so there is no motion to compare; give distinct endpoints")
        pairs.append(Pair(name, start, goal))
    if not pairs:
        raise InputError(f"pairs file {path} has no pairs: add rows of start,goal under its header")
    return pairs


def pairs_csv(pairs: list[Pair]) -> str:
    """The pairs file of ``pairs`` (module docstring): shortest round-trip numbers, so reading it
    back gives the same configurations."""
    for k, pair in enumerate(checks.instance(pairs, (list, tuple), "pairs", "a list of Pair")):
        checks.instance(pair, Pair, f"pairs[{k}]", "Pair(name, start, goal)")
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(COLUMNS)
    for pair in pairs:
        writer.writerow([pair.name, ",".join(map(repr, pair.start.tolist())), ",".join(map(repr, pair.goal.tolist()))])
    return out.getvalue()
