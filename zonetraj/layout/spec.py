"""The placement region of a cell file: its ``[layout]`` table, read beside the cell
(:func:`zonetraj.cells.spec.read_cell`) and checked whole, key by key, before any work.

    [layout]
    x = [-0.2, 0.2]       # m, the base's x in the cell
    y = [-0.2, 0.2]       # m
    yaw = [-30.0, 30.0]   # deg, the base's rotation about the vertical
    z = 0.0               # m, the mounting height (default: the cell's base_xyz z)
    shift_x = [0.0, 0.0]  # m, a rigid shift of every xyz task point (also shift_y, shift_z; default 0)
    grid = [5, 5, 4]      # the coarse grid's points per axis (x, y, yaw), or 6 with the shifts'
                          #   (x, y, yaw, shift_x, shift_y, shift_z); 1 on a fixed axis
    budget = 120          # candidates ranked at most (the grid's reachable ones and the refinement's)
    confirm = 3           # the ranking's top k (and the given placement) re-planned by the full cell run
    points = 8            # energy-optimal points per move's front in a full cell run (as zonetraj cell)
    recheck = 1           # cold re-checks per front in a full cell run (as zonetraj cell)
    screen_top = 10       # the screening: plan only the zone predictor's top k (default a quarter)
    seed = 0              # the bootstrap's seed

Only the base's position and its yaw vary, and the task points may move together by a rigid
shift (points given by joint values stay: they are configurations): a rotation about gravity
and a translation leave the arm's joint-space dynamics and zone unchanged, so every candidate
shares the arm mounted once with the cell's roll and pitch; what changes is where its task
points lie in the arm's frame. Since only the points relative to the base matter, a shift along
x (y) is the base moved by the opposite amount: the two may not both vary. ``shift_z`` is the
one a fixed mounting height cannot give.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj._core import checks
from zonetraj._core.tables import Key, array, read_toml, table
from zonetraj.cells.spec import CellSpec, read_cell
from zonetraj.errors import InputError

AXES = ("x", "y", "yaw", "shift_x", "shift_y", "shift_z")  # a candidate's pose, in this order
POSE_COLUMNS = ("x", "y", "yaw_deg", "shift_x", "shift_y", "shift_z")  # the rows' names of AXES
UNITS = ("m", "m", "deg", "m", "m", "m")
SHIFTS = AXES[3:]
DEFAULT_CONFIRM = 3
# zonetraj cell's front (zonetraj.cells.run.run_cell's defaults, not imported: that module loads
# the planner; tests/layout/test_spec.py checks they agree).
DEFAULT_POINTS = 8
DEFAULT_RECHECK = 1
MAX_GRID = 10_000  # candidates of the coarse grid at most: each is solved by IK


@dataclass(frozen=True)
class LayoutSpec:
    """A checked ``[layout]`` (module docstring) of the cell ``cell``.

    Attributes:
        ranges: (6, 2) the [lo, hi] of :data:`AXES`: x, y (m), yaw (deg) and the points'
            shift x, y, z (m).
        z: the mounting height, m.
        grid: the coarse grid's points per axis (:data:`AXES`).
        budget: candidates ranked at most.
        front_points: front points per move of a full cell run.
        recheck: cold re-checks per front of a full cell run (at most ``front_points``).
        confirm: the ranking's top k re-planned by the full cell run.
        screen_top: k of the screening (the zone predictor's top k planned).
        seed: the bootstrap's seed.
    """

    cell: CellSpec
    ranges: np.ndarray
    z: float
    grid: tuple[int, ...]
    budget: int
    front_points: int
    recheck: int
    confirm: int
    screen_top: int | None
    seed: int

    @property
    def free_axes(self) -> list[int]:
        """The axes whose range is not a single value (the refinement's variables)."""
        return [k for k in range(len(AXES)) if self.ranges[k, 1] > self.ranges[k, 0]]

    @property
    def shifted(self) -> bool:
        """Whether the task points' shift is not zero everywhere (the rows and files then give it)."""
        return bool(np.any(self.ranges[3:] != 0.0))

    def grid_poses(self) -> np.ndarray:
        """(N, 6) the coarse grid's poses (:data:`AXES`), x slowest, shift_z fastest."""
        axes = [np.linspace(lo, hi, count) if count > 1 else np.array([(lo + hi) / 2])
                for (lo, hi), count in zip(self.ranges, self.grid)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(AXES))


def _range(value: Any, key: Key, unit: str, limit: float | None = None) -> tuple[float, float]:
    items = array(value, key, f"[lo, hi] in {unit}")
    if len(items) != 2:
        raise key.error(f"must be 2 numbers [lo, hi] in {unit}, got {value!r}")
    lo, hi = (checks.real(v, str(key / k)) for k, v in enumerate(items))
    if lo > hi:
        raise key.error(f"[{lo:g}, {hi:g}] has lo > hi: give [lo, hi] with lo ≤ hi")
    if limit is not None and max(abs(lo), abs(hi)) > limit:
        raise key.error(f"[{lo:g}, {hi:g}] leaves ±{limit:g} {unit}: give a range inside it")
    return lo, hi


def _grid(value: Any, key: Key, ranges: np.ndarray) -> tuple[int, ...]:
    """The grid's points per axis: 3 (x, y, yaw; the shifts fixed) or 6 (:data:`AXES`)."""
    counts = array(value, key, "points per axis [x, y, yaw] or [x, y, yaw, shift_x, shift_y, shift_z]")
    moving = [name for name, (lo, hi) in zip(SHIFTS, ranges[3:]) if hi > lo]
    if len(counts) == 3 and not moving:
        counts = [*counts, 1, 1, 1]
    elif len(counts) != 6:
        need = f"6 integers {list(AXES)} (the range of {moving[0]} is not one value)" if moving else \
            "3 integers [x, y, yaw] or 6 with the shifts'"
        raise key.error(f"must be {need}, got {value!r}")
    grid = tuple(checks.integer(v, str(key / k), minimum=1) for k, v in enumerate(counts))
    for k, (count, (lo, hi)) in enumerate(zip(grid, ranges)):
        if lo == hi and count > 1:
            raise (key / k).error(f"is {count} on the fixed axis {AXES[k]} ({lo:g}): give 1")
    return grid


def read_layout(path: str | Path) -> LayoutSpec:
    """The cell of ``path`` and its ``[layout]`` (module docstring), both checked whole.

    Raises:
        InputError: the cell is wrong (:func:`zonetraj.cells.spec.read_cell`), it has no
            ``[layout]``, or a key of it is unknown, missing, of the wrong type or out of range.
    """
    path = Path(path)
    cell = read_cell(path)
    key = Key(path, "layout")
    data = read_toml(path, "the cell file", "a CELL.toml").get("layout")
    if data is None:
        raise InputError(f"{path}: no [layout] table: give the placement region (x, y, yaw ranges, grid, budget; "
                         "docs/layout.md)")
    allowed = {"x": "the base's x range [lo, hi], m", "y": "the base's y range [lo, hi], m",
               "yaw": "the base's yaw range [lo, hi], deg", "z": "the mounting height, m",
               **{name: f"the task points' rigid shift along {name[-1]}, a range [lo, hi], m" for name in SHIFTS},
               "grid": "the coarse grid's points per axis [x, y, yaw] (or 6, with the shifts')",
               "budget": "candidates ranked at most",
               "points": f"front points per move of a full cell run (default {DEFAULT_POINTS})",
               "recheck": f"cold re-checks per front of a full cell run (default {DEFAULT_RECHECK})",
               "confirm": "the ranking's top k re-planned by the full cell run",
               "screen_top": "k of the screening: plan only the zone predictor's top k",
               "seed": "the bootstrap's seed"}
    layout = table(data, key, allowed, required=("x", "y", "yaw", "grid", "budget"))
    ranges = np.array([_range(layout["x"], key / "x", "m"), _range(layout["y"], key / "y", "m"),
                       _range(layout["yaw"], key / "yaw", "deg", 360.0),
                       *(_range(layout.get(name, [0.0, 0.0]), key / name, "m") for name in SHIFTS)])
    free = ranges[:, 1] > ranges[:, 0]
    for base, name in zip(("x", "y"), SHIFTS):
        if free[AXES.index(base)] and free[AXES.index(name)]:
            raise (key / name).error(f"varies with {base}: a shift of the points along {base} is the base moved "
                                     f"by the opposite amount: give a range to one of them, one value to the other")
    grid = _grid(layout["grid"], key / "grid", ranges)
    total = int(np.prod(grid))
    if total > MAX_GRID:
        raise (key / "grid").error(f"{list(grid)} makes {total} candidates, more than {MAX_GRID}: coarsen it")
    budget = checks.integer(layout["budget"], str(key / "budget"), minimum=1)
    if budget < total:
        raise (key / "budget").error(f"{budget} is below the grid's {total} candidates: raise the budget or "
                                     "coarsen the grid")
    front_points = checks.integer(layout.get("points", DEFAULT_POINTS), str(key / "points"), minimum=2)
    recheck = checks.integer(layout.get("recheck", DEFAULT_RECHECK), str(key / "recheck"), minimum=0)
    if recheck > front_points:
        raise (key / "recheck").error(f"{recheck} is more than points = {front_points}: give at most that")
    confirm = checks.integer(layout.get("confirm", DEFAULT_CONFIRM), str(key / "confirm"), minimum=0)
    screen_top = (checks.integer(layout["screen_top"], str(key / "screen_top"), minimum=1)
                  if "screen_top" in layout else None)
    return LayoutSpec(cell=cell, ranges=ranges,
                      z=checks.real(layout.get("z", cell.mounting.base_xyz[2]), str(key / "z")),
                      grid=grid, budget=budget, front_points=front_points, recheck=recheck, confirm=confirm,
                      screen_top=screen_top,
                      seed=checks.integer(layout.get("seed", 0), str(key / "seed"), minimum=0))
