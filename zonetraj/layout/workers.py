"""The candidates' plans as tasks: one task per candidate and stage (its ranking cycle; for the
top few the full cell run), stored through the batch package's store
(:class:`zonetraj.batch.TaskStore`) so a killed layout resumes, run here (``workers`` 0), on a
Dask ``LocalCluster`` of K single-threaded processes or on an existing Dask cluster.

The store is ``DIR.tasks/`` beside the output folder (DIR itself is staged and swapped in at the
end, so it cannot hold what a killed run leaves); a full run's cell files go to
``DIR.tasks/cells/<task>/``. A task's key is the digest of the checked cell (not its
``[layout]``) and its model file, the candidate's pose and, for a full run, the layout's front
points, re-checks and whether figures are drawn: a stored result counts only for the same
inputs. Each worker process mounts the arm and analyses its zone once per cell
(:func:`worker_context`), not once per candidate.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import hashlib
import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from zonetraj.batch.runner import dask_client
from zonetraj.batch.store import TaskStore
from zonetraj.layout.candidates import LayoutContext, blank_row, confirm_candidate, evaluate_candidate, row_pose
from zonetraj.layout.search import Evaluate
from zonetraj.layout.spec import POSE_COLUMNS, LayoutSpec

_CONTEXTS: dict[str, LayoutContext] = {}  # this process's arm and zone per cell digest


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


def task_key(layout: LayoutSpec, row: dict[str, Any], stage: str, **inputs: Any) -> tuple[str, str]:
    """(task id, key) of the candidate ``row`` at ``stage`` (``rank``, ``confirm``): the stage
    and pose in the id, the digest of every input (the cell, the pose, ``inputs``) in the key."""
    pose = [row[name] for name in POSE_COLUMNS] + [layout.z]
    key = hashlib.sha256(json.dumps({"cell": _cell_digest(layout), "pose": pose, **inputs}).encode()).hexdigest()
    name = "candidate" if stage == "rank" else stage
    return f"{name}-" + hashlib.sha256(json.dumps(pose).encode()).hexdigest()[:16], key


def worker_context(layout: LayoutSpec, store: str | Path) -> LayoutContext:
    """The :class:`~zonetraj.layout.candidates.LayoutContext` of ``layout``, built once per cell
    in this process (its model file under ``store``/models/)."""
    digest = _cell_digest(layout)
    if digest not in _CONTEXTS:
        _CONTEXTS[digest] = LayoutContext.build(layout, Path(store) / "models" / f"{digest[:16]}.xml")
    return dataclasses.replace(_CONTEXTS[digest], layout=layout)


def plan_task(layout: LayoutSpec, row: dict[str, Any], store: str) -> dict[str, Any]:
    """The row of the candidate at ``row``'s pose, assessed and ranked
    (:func:`~zonetraj.layout.candidates.evaluate_candidate`): read from the store when it holds
    it for the same inputs, else evaluated and stored."""
    tasks = TaskStore(store)
    task, key = task_key(layout, row, "rank")
    stored = tasks.read(task, key)
    if stored is not None:
        return stored["rows"][0]
    tasks.mark_attempt(task)
    planned = evaluate_candidate(worker_context(layout, store), row_pose(row))
    tasks.write(task, key, [planned], failed=planned["cycle_energy_J"] is None)
    return planned


def confirm_task(layout: LayoutSpec, row: dict[str, Any], store: str, figures: bool) -> dict[str, Any]:
    """``row`` with the full cell run's fields (:func:`~zonetraj.layout.candidates.confirm_candidate`)
    and ``cell_folder``, its files: read from the store when it holds them for the same inputs
    (and the folder is still there), else run and stored."""
    tasks = TaskStore(store)
    task, key = task_key(layout, row, "confirm", points=layout.front_points, recheck=layout.recheck,
                         figures=figures)
    folder = Path(store) / "cells" / task
    stored = tasks.read(task, key)
    if stored is not None and (folder / "cell.json").is_file():
        return stored["rows"][0]
    tasks.mark_attempt(task)
    found = dict(row, **confirm_candidate(layout, row, folder, figures=figures), cell_folder=str(folder))
    tasks.write(task, key, [found], failed=found["confirmed_energy_J"] is None)
    return found


@dataclass(frozen=True)
class Evaluators:
    """The two stages as :data:`~zonetraj.layout.search.Evaluate`'s: ``rank`` (the ranking
    cycle) and ``confirm`` (the full cell run)."""

    rank: Evaluate
    confirm: Evaluate


@contextlib.contextmanager
def task_evaluator(layout: LayoutSpec, out: str | Path, *, workers: int = 0, scheduler: str | None = None,
                   figures: bool = True, step: Callable[[str], None] | None = None) -> Iterator[Evaluators]:
    """:class:`Evaluators` that run each row as a task (module docstring) here, on K local worker
    processes or at the Dask ``scheduler``; ``figures``: whether the full runs draw theirs."""
    store = str(store_folder(out))
    step = step or (lambda label: None)
    stages = {"rank": functools.partial(plan_task, store=store),
              "confirm": functools.partial(confirm_task, store=store, figures=figures)}

    def told(stage: str, row: dict[str, Any]) -> None:
        step(f"{'ranked' if stage == 'rank' else 'full run of'} x {row['x']:.3f} m, y {row['y']:.3f} m, "
             f"yaw {row['yaw_deg']:.1f}°")

    if workers == 0 and scheduler is None:
        def here(stage: str, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
            done = []
            for row in rows:
                done.append(stages[stage](layout, row))
                told(stage, done[-1])
            return done
        yield Evaluators(functools.partial(here, "rank"), functools.partial(here, "confirm"))
        return
    from distributed import as_completed

    with dask_client(workers, scheduler) as client:
        def on_dask(stage: str, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
            futures = [client.submit(functools.partial(stages[stage], layout, row), pure=False) for row in rows]
            done = {}
            for future in as_completed(futures):
                try:
                    done[future] = future.result()
                except Exception as exc:  # KilledWorker, a lost task: the row says so
                    row, why = rows[futures.index(future)], f"{type(exc).__name__}: {exc}"
                    done[future] = (dict(blank_row(row_pose(row), layout.z), reason=why) if stage == "rank"
                                    else dict(row, confirmed_energy_J=None, confirm_reason=why))
                told(stage, done[future])
            return [done[future] for future in futures]
        yield Evaluators(functools.partial(on_dask, "rank"), functools.partial(on_dask, "confirm"))
