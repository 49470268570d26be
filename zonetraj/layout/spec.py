"""The placement region of a cell file: its ``[layout]`` table, read beside the cell
(:func:`zonetraj.cells.spec.read_cell`) and checked whole, key by key, before any work.

    [layout]
    x = [-0.2, 0.2]       # m, the base's x in the cell
    y = [-0.2, 0.2]       # m
    yaw = [-30.0, 30.0]   # deg, the base's rotation about the vertical
    z = 0.0               # m, the mounting height (default: the cell's base_xyz z)
    grid = [5, 5, 4]      # the coarse grid's points per axis (x, y, yaw); 1 on a fixed axis
    budget = 120          # candidates planned at most (the grid's reachable ones and the refinement's)
    points = 2            # energy-optimal points per move's front when a candidate is planned
    recheck = 0           # cold re-checks per front (zonetraj cell makes 2; each costs a cold solve)
    screen_top = 10       # the screening: plan only the zone predictor's top k (default a quarter)
    seed = 0              # the bootstrap's seed

Only the base's position and its yaw vary: a rotation about gravity and a translation leave the
arm's joint-space dynamics and zone unchanged, so every candidate shares the arm mounted once
with the cell's roll and pitch; what changes is where its task points lie in the arm's frame.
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

AXES = ("x", "y", "yaw")
MAX_GRID = 10_000  # candidates of the coarse grid at most: each is solved by IK


@dataclass(frozen=True)
class LayoutSpec:
    """A checked ``[layout]`` (module docstring) of the cell ``cell``.

    Attributes:
        ranges: (3, 2) the [lo, hi] of x (m), y (m) and yaw (deg).
        z: the mounting height, m.
        grid: the coarse grid's points per axis (x, y, yaw).
        budget: candidates planned at most.
        front_points: front points per move when a candidate is planned.
        recheck: cold re-checks per front (at most ``front_points``).
        screen_top: k of the screening (the zone predictor's top k planned).
        seed: the bootstrap's seed.
    """

    cell: CellSpec
    ranges: np.ndarray
    z: float
    grid: tuple[int, int, int]
    budget: int
    front_points: int
    recheck: int
    screen_top: int | None
    seed: int

    @property
    def free_axes(self) -> list[int]:
        """The axes whose range is not a single value (the refinement's variables)."""
        return [k for k in range(3) if self.ranges[k, 1] > self.ranges[k, 0]]

    def grid_poses(self) -> np.ndarray:
        """(N, 3) the coarse grid's (x m, y m, yaw deg), x slowest, yaw fastest."""
        axes = [np.linspace(lo, hi, count) if count > 1 else np.array([(lo + hi) / 2])
                for (lo, hi), count in zip(self.ranges, self.grid)]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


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
               "grid": "the coarse grid's points per axis [x, y, yaw]", "budget": "candidates planned at most",
               "points": "front points per move when a candidate is planned",
               "recheck": "cold re-checks per front (default 0)",
               "screen_top": "k of the screening: plan only the zone predictor's top k",
               "seed": "the bootstrap's seed"}
    layout = table(data, key, allowed, required=("x", "y", "yaw", "grid", "budget"))
    ranges = np.array([_range(layout["x"], key / "x", "m"), _range(layout["y"], key / "y", "m"),
                       _range(layout["yaw"], key / "yaw", "deg", 360.0)])
    counts = array(layout["grid"], key / "grid", "points per axis [x, y, yaw]")
    if len(counts) != 3:
        raise (key / "grid").error(f"must be 3 integers [x, y, yaw], got {layout['grid']!r}")
    grid = tuple(checks.integer(v, str(key / "grid" / k), minimum=1) for k, v in enumerate(counts))
    for k, (count, (lo, hi)) in enumerate(zip(grid, ranges)):
        if lo == hi and count > 1:
            raise (key / "grid" / k).error(f"is {count} on the fixed axis {AXES[k]} ({lo:g}): give 1")
    total = int(np.prod(grid))
    if total > MAX_GRID:
        raise (key / "grid").error(f"{list(grid)} makes {total} candidates, more than {MAX_GRID}: coarsen it")
    budget = checks.integer(layout["budget"], str(key / "budget"), minimum=1)
    if budget < total:
        raise (key / "budget").error(f"{budget} is below the grid's {total} candidates: raise the budget or "
                                     "coarsen the grid")
    front_points = checks.integer(layout.get("points", 2), str(key / "points"), minimum=2)
    recheck = checks.integer(layout.get("recheck", 0), str(key / "recheck"), minimum=0)
    if recheck > front_points:
        raise (key / "recheck").error(f"{recheck} is more than points = {front_points}: give at most that")
    screen_top = (checks.integer(layout["screen_top"], str(key / "screen_top"), minimum=1)
                  if "screen_top" in layout else None)
    return LayoutSpec(cell=cell, ranges=ranges,
                      z=checks.real(layout.get("z", cell.mounting.base_xyz[2]), str(key / "z")),
                      grid=(grid[0], grid[1], grid[2]), budget=budget,
                      front_points=front_points, recheck=recheck, screen_top=screen_top,
                      seed=checks.integer(layout.get("seed", 0), str(key / "seed"), minimum=0))
