"""The candidates' plans as tasks: one task per candidate, stored through the batch package's
store (:class:`zonetraj.batch.TaskStore`) so a killed layout resumes, run here (``workers`` 0),
on a Dask ``LocalCluster`` of K single-threaded processes or on an existing Dask cluster.

The store is ``DIR.tasks/`` beside the output folder (DIR itself is staged and swapped in at the
end, so it cannot hold what a killed run leaves). A task's key is the digest of the checked cell
(not its ``[layout]``) and its model file, the candidate's pose and the layout's front points and
re-checks: a stored result counts only for the same inputs.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from zonetraj.batch.runner import dask_client
from zonetraj.batch.store import TaskStore
from zonetraj.layout.candidates import plan_candidate
from zonetraj.layout.search import Evaluate
from zonetraj.layout.spec import LayoutSpec


def store_folder(out: str | Path) -> Path:
    """The task store of the output folder ``out``: ``out.tasks`` beside it."""
    out = Path(out)
    return out.with_name(out.name + ".tasks")


def _cell_digest(layout: LayoutSpec) -> str:
    """The digest of the checked cell (its [layout] left out, so a larger budget or another grid
    reuses the plans made) and of its model file, when it is one."""
    model = Path(layout.cell.model)
    files = hashlib.sha256(model.read_bytes()).hexdigest() if model.is_file() else ""
    return hashlib.sha256((repr(layout.cell) + files).encode()).hexdigest()


def task_key(layout: LayoutSpec, row: dict[str, Any]) -> tuple[str, str]:
    """(task id, key) of the candidate ``row``: its pose in the id, the digest of every input in the key."""
    cell = _cell_digest(layout)
    pose = [row["x"], row["y"], row["yaw_deg"], layout.z]
    inputs = {"cell": cell, "pose": pose, "points": layout.front_points, "recheck": layout.recheck}
    key = hashlib.sha256(json.dumps(inputs).encode()).hexdigest()
    return "candidate-" + hashlib.sha256(json.dumps(pose).encode()).hexdigest()[:16], key


def plan_task(layout: LayoutSpec, row: dict[str, Any], store: str) -> dict[str, Any]:
    """The planned ``row`` (:func:`~zonetraj.layout.candidates.plan_candidate`): read from the
    store when it holds it for the same inputs, else planned and stored."""
    tasks = TaskStore(store)
    task, key = task_key(layout, row)
    stored = tasks.read(task, key)
    if stored is not None:
        return stored["rows"][0]
    tasks.mark_attempt(task)
    planned = plan_candidate(layout, row)
    tasks.write(task, key, [planned], failed=planned["cycle_energy_J"] is None)
    return planned


@contextlib.contextmanager
def task_evaluator(layout: LayoutSpec, out: str | Path, *, workers: int = 0, scheduler: str | None = None,
                   step: Callable[[str], None] | None = None) -> Iterator[Evaluate]:
    """An :data:`~zonetraj.layout.search.Evaluate` that plans each row as a task (module
    docstring) here, on K local worker processes or at the Dask ``scheduler``."""
    store = str(store_folder(out))
    step = step or (lambda label: None)

    def told(row: dict[str, Any]) -> None:
        step(f"planned x {row['x']:.3f} m, y {row['y']:.3f} m, yaw {row['yaw_deg']:.1f}°")

    if workers == 0 and scheduler is None:
        def here(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
            planned = [plan_task(layout, row, store) for row in rows]
            for row in planned:
                told(row)
            return planned
        yield here
        return
    from distributed import as_completed

    with dask_client(workers, scheduler) as client:
        def on_dask(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
            futures = [client.submit(functools.partial(plan_task, layout, row, store), pure=False) for row in rows]
            done = {}
            for future in as_completed(futures):
                try:
                    done[future] = future.result()
                except Exception as exc:  # KilledWorker, a lost task: the row says so
                    done[future] = dict(rows[futures.index(future)], planned=True,
                                        reason=f"{type(exc).__name__}: {exc}")
                told(done[future])
            return [done[future] for future in futures]
        yield on_dask
