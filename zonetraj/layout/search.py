"""The search over the placement region: the cell's own placement, the coarse grid (every
candidate assessed, the reachable ones ranked), then a local refinement around the grid's best
by Nelder–Mead (:func:`scipy.optimize.minimize`) on the free axes, within the budget; then the
full cell run of the ranking's top few and of the given placement (:func:`confirm_top`).

Why Nelder–Mead and not CMA-ES (``cma``): the search has 1–3 variables and a budget of tens of
plans left after the grid; CMA-ES's default population in 3-D is 7 plans per generation and it
needs several generations to adapt its covariance, while a Nelder–Mead simplex of 4 vertices
moves from its first reflection. It is deterministic, takes bounds, and SciPy is already a
dependency; ``cma`` is not. Each axis is scaled by the grid's spacing, so the first simplex is
half a grid step around the best grid point. A candidate that cannot be planned scores a
penalty (twice the grid's worst planned energy) so the simplex turns away from it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from typing import Any

import numpy as np

from zonetraj.layout.candidates import CONFIRM_FIELDS, PLAN_FIELDS, LayoutContext, assess, given_pose, row_pose
from zonetraj.layout.spec import LayoutSpec

Evaluate = Callable[[list[dict[str, Any]]], list[dict[str, Any]]]
POSE_DIGITS = 9  # poses equal to this many decimals are the same candidate (planned once)


class _BudgetSpent(Exception):
    """The refinement needs a plan the budget has no room for."""


def _pose_key(pose: np.ndarray) -> tuple[float, ...]:
    return tuple(round(float(v), POSE_DIGITS) for v in pose)


def search_layout(context: LayoutContext, evaluate: Evaluate, *,
                  step: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """Every candidate's row (:func:`zonetraj.layout.candidates.assess`, ranked ones by
    :func:`~zonetraj.layout.candidates.rank_candidate`) with its ``source``: ``given`` (the
    cell's placement, ranked besides the budget unless it is a grid point), ``grid`` or
    ``refine``, and ``on_grid``. ``evaluate`` ranks a list of rows
    (:func:`zonetraj.layout.workers.task_evaluator`: as tasks, here or on Dask)."""
    from scipy.optimize import minimize

    layout = context.layout
    step = step or (lambda label: None)
    seen: dict[tuple[float, ...], dict[str, Any]] = {}

    def assessed(pose: np.ndarray, source: str) -> dict[str, Any]:
        row = dict(assess(context, pose), source=source, on_grid=source == "grid")
        seen[_pose_key(pose)] = row
        return row

    step("the given placement")
    given = assessed(given_pose(layout.cell), "given")
    grid = []
    for k, pose in enumerate(layout.grid_poses()):
        step(f"grid {k + 1}/{int(np.prod(layout.grid))}: reachability and predictors")
        grid.append(seen.get(_pose_key(pose)) or assessed(pose, "grid"))
        grid[-1]["on_grid"] = True  # the given pose may be a grid point
    rows: list[dict[str, Any]] = [given, *(row for row in grid if row is not given)]
    reachable = [row for row in rows if row["reachable"]]
    for row, planned in zip(reachable, evaluate(reachable)):
        row.update({k: planned[k] for k in PLAN_FIELDS})
    energies = [r["cycle_energy_J"] for r in rows if r["cycle_energy_J"] is not None and r["on_grid"]]
    left = layout.budget - sum(r["planned"] for r in rows if r["on_grid"])
    axes = layout.free_axes
    if not energies or left <= 0 or not axes:
        return rows
    penalty = 2.0 * max(energies)
    best = min((r for r in rows if r["cycle_energy_J"] is not None), key=lambda r: r["cycle_energy_J"])
    centre = row_pose(best)
    spacing = np.array([(hi - lo) / max(count - 1, 1) for (lo, hi), count in zip(layout.ranges, layout.grid)])

    def pose_of(u: np.ndarray) -> np.ndarray:
        pose = centre.copy()
        pose[axes] = centre[axes] + u * spacing[axes]
        return np.clip(pose, layout.ranges[:, 0], layout.ranges[:, 1])

    def energy(u: np.ndarray) -> float:
        nonlocal left
        pose = pose_of(u)
        row = seen.get(_pose_key(pose))
        if row is None:
            row = assessed(pose, "refine")
            if row["reachable"] and left <= 0:
                raise _BudgetSpent
            rows.append(row)
            if row["reachable"]:
                left -= 1
                row.update({k: v for k, v in evaluate([row])[0].items() if k in PLAN_FIELDS})
        value = row["cycle_energy_J"]
        return penalty if value is None else float(value)

    bounds = [((lo - c) / h, (hi - c) / h) for (lo, hi), c, h in zip(layout.ranges[axes], centre[axes], spacing[axes])]
    inward = np.array([0.5 if hi >= 0.5 else -0.5 for _, hi in bounds])  # half a step, into the region
    simplex = np.vstack([np.zeros(len(axes)), np.diag(inward)])
    with contextlib.suppress(_BudgetSpent):  # the budget is spent: the plans made so far are the refinement
        minimize(energy, np.zeros(len(axes)), method="Nelder-Mead", bounds=bounds,
                 options={"initial_simplex": simplex, "xatol": 1e-3, "fatol": 1e-6})
    return rows


def confirm_top(layout: LayoutSpec, rows: list[dict[str, Any]], confirm: Evaluate) -> None:
    """Give the ranking's top ``layout.confirm`` rows (lowest ranking energy first) and the given
    placement's, when ranked, the full cell run's fields (:data:`CONFIRM_FIELDS`, ``cell_folder``;
    ``confirm`` runs them: :func:`zonetraj.layout.workers.task_evaluator`). None with confirm = 0."""
    ranked = sorted((r for r in rows if r["cycle_energy_J"] is not None), key=lambda r: r["cycle_energy_J"])
    chosen = ranked[:layout.confirm]
    given = next(r for r in rows if r["source"] == "given")
    if chosen and given["cycle_energy_J"] is not None and all(r is not given for r in chosen):
        chosen.append(given)
    for row, found in zip(chosen, confirm(chosen) if chosen else []):
        row.update({k: found[k] for k in (*CONFIRM_FIELDS, "cell_folder")})
