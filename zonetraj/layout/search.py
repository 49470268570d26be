"""The search over the placement region: the cell's own placement, the coarse grid (every
candidate assessed, the reachable ones ranked), then a local refinement around the grid's best
by Nelder–Mead (:func:`scipy.optimize.minimize`) on the free axes, within the budget; then the
full cell run of the ranking's top few and of the given placement (:func:`confirm_top`).

Why Nelder–Mead and not CMA-ES (``cma``): the search has 1–4 variables and a budget of tens of
plans left after the grid; CMA-ES's default population in 3-D is 7 plans per generation and it
needs several generations to adapt its covariance, while a Nelder–Mead simplex (d + 1 vertices)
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

from zonetraj.layout.candidates import CONFIRM_FIELDS, given_pose, row_pose
from zonetraj.layout.spec import POSE_COLUMNS, LayoutSpec

Evaluate = Callable[[list[dict[str, Any]]], list[dict[str, Any]]]
POSE_DIGITS = 9  # poses equal to this many decimals are the same candidate (planned once)


class _BudgetSpent(Exception):
    """The refinement needs a plan the budget has no room for."""


def _pose_key(pose: np.ndarray) -> tuple[float, ...]:
    return tuple(round(float(v), POSE_DIGITS) for v in pose)


def _request(pose: np.ndarray, source: str) -> dict[str, Any]:
    """What a task is given: the candidate's pose (:data:`~zonetraj.layout.spec.POSE_COLUMNS`) and source."""
    return {**{name: float(v) for name, v in zip(POSE_COLUMNS, pose)}, "source": source}


def search_layout(layout: LayoutSpec, evaluate: Evaluate) -> list[dict[str, Any]]:
    """Every candidate's row (:func:`zonetraj.layout.candidates.evaluate_candidate`: assessed,
    and ranked when every point is reached) with its ``source``: ``given`` (the cell's
    placement, ranked besides the budget unless it is a grid point), ``grid`` or ``refine``, and
    ``on_grid``. ``evaluate`` runs a list of requests (:func:`_request`: pose and source; all the
    grid's at once, so workers run them side by side) and returns their rows
    (:func:`zonetraj.layout.workers.task_evaluator`: as tasks, here or on Dask)."""
    from scipy.optimize import minimize

    seen: dict[tuple[float, ...], dict[str, Any]] = {}
    given_at = given_pose(layout.cell)
    grid_poses = layout.grid_poses()
    on_grid = {_pose_key(pose) for pose in grid_poses}
    requests = [_request(given_at, "given")] + [_request(pose, "grid") for pose in grid_poses
                                                  if _pose_key(pose) != _pose_key(given_at)]
    rows = []
    for request, row in zip(requests, evaluate(requests)):
        key = _pose_key(row_pose(request))
        rows.append(dict(row, source=request["source"], on_grid=key in on_grid))  # a stored row's source may differ
        seen[key] = rows[-1]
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
            if left <= 0:
                raise _BudgetSpent
            row = dict(evaluate([_request(pose, "refine")])[0], source="refine", on_grid=False)
            seen[_pose_key(pose)] = row
            rows.append(row)
            left -= row["planned"]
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
