"""One task = one variant × one motion × one mode: planned at the motion's T, timed by every
timing, replayed in MuJoCo, and its rows (one per timing) stored in ``DIR/tasks/``.

A :class:`Task` is small and names its inputs by file (the variant's model and zone.json), so it
travels to a Dask worker cheaply; each process loads a model and a zone once and keeps them, so
the generated code is loaded from the on-disk compile cache (``ZONETRAJ_CACHE_DIR``) once per
process, never compiled per task. The free mode starts from the inside plan of the same motion,
which the inside task stores (:mod:`zonetraj.batch.store`).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import logging
import os
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj.batch.spec import StudySpec
from zonetraj.batch.store import TaskStore
from zonetraj.batch.variants import PreparedVariant
from zonetraj.model.limits import Limits
from zonetraj.model.loading import load_robot
from zonetraj.model.robot import Robot
from zonetraj.planning.options import Mode
from zonetraj.study import COLUMNS, Failure, ModeResult, StudyOptions, metrics_row, run_mode
from zonetraj.zones.results import load_zone
from zonetraj.zones.zone import Zone

_log = logging.getLogger(__name__)
# The metrics of a row: metrics.csv's columns but the pair (before them) and the law's file (a
# batch study keeps no laws).
METRICS = tuple(c for c in COLUMNS if c not in ("region", "pair", "law"))  # a batch has no controls


def study_columns(varied: tuple[str, ...]) -> tuple[str, ...]:
    """The columns of study.csv: the variant, the parameters it varies, the pair, the metrics."""
    return ("variant", *varied, "pair", *METRICS)


@dataclass(frozen=True)
class Task:
    """One variant × motion × mode (module docstring). ``start``, ``goal``: (n,) as tuples, rad
    or m; ``options``: the study's settings with the variant's limits and duration rule
    (``duration_s`` one T for the motion, or None: ``duration_factor`` × its straight line's
    shortest); ``params``: the varied parameters' values, for the rows; ``inside``: the id and
    key of the inside task the free mode starts from, or None."""

    id: str
    variant: str
    pair: str
    mode: Mode
    model: str
    zone: str
    start: tuple[float, ...]
    goal: tuple[float, ...]
    options: StudyOptions
    params: tuple[tuple[str, Any], ...]
    inside: tuple[str, str] | None = None

    @functools.cached_property
    def key(self) -> str:
        """The digest of the task's inputs: every field, every setting of its options
        (:meth:`StudyOptions.to_dict`) and its model and zone files' contents."""
        files = {name: hashlib.sha256(Path(path).read_bytes()).hexdigest()
                 for name, path in (("model", self.model), ("zone", self.zone))}
        inputs = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        inputs["options"] = self.options.to_dict()
        return hashlib.sha256(json.dumps({**inputs, **files}, sort_keys=True).encode()).hexdigest()


def make_tasks(study: StudySpec, prepared: PreparedVariant) -> list[Task]:
    """The tasks of one prepared variant, motion by motion, in the study's mode order (the
    inside task before the free one it feeds)."""
    variant = next(v for v in study.variants if v.name == prepared.name)
    options = dataclasses.replace(study.options, limits=Limits.from_dict(prepared.limits),
                                  duration_factor=variant.value("duration_factor"),
                                  duration_s=variant.value("duration_s"))
    common: dict[str, Any] = {"variant": prepared.name, "model": prepared.model, "zone": prepared.zone,
                              "options": options, "params": tuple((k, variant.value(k)) for k in study.varied)}
    tasks: list[Task] = []
    for pair in prepared.pairs:
        by_mode: dict[str, Task] = {}
        for mode in study.modes:
            inside = by_mode.get("inside") if mode == "free" else None
            by_mode[mode] = Task(id=f"{prepared.name}-{pair.name}-{mode}", pair=pair.name, mode=mode,
                                 start=tuple(pair.start.tolist()), goal=tuple(pair.goal.tolist()),
                                 inside=None if inside is None else (inside.id, inside.key), **common)
        tasks += by_mode.values()
    return tasks


def _stamp(path: str) -> tuple[str, int, int]:
    stat = os.stat(path)
    return path, stat.st_mtime_ns, stat.st_size


@functools.lru_cache(maxsize=16)
def _robot(stamp: tuple[str, int, int]) -> Robot:
    return load_robot(stamp[0])


@functools.lru_cache(maxsize=16)
def _zone(stamp: tuple[str, int, int]) -> Zone:
    return load_zone(stamp[0])


def _rows(task: Task, result: ModeResult) -> list[dict[str, Any]]:
    head = {"variant": task.variant, **dict(task.params), "pair": task.pair}
    return [{**head, **{name: row[name] for name in METRICS}}
            for row in (metrics_row(result, timing) for timing in task.options.timings)]


def failure_rows(task: Task, message: str) -> list[dict[str, Any]]:
    """The rows of a task stopped by an unexpected error ``message``: stage ``task``."""
    return _rows(task, ModeResult(task.mode, failure=Failure("task", message)))


def _run(task: Task, store: TaskStore) -> ModeResult:
    robot, zone = _robot(_stamp(task.model)), _zone(_stamp(task.zone))
    inside = None
    if task.inside is not None and store.read(*task.inside) is not None:
        inside = store.read_plan(task.inside[0])
    return run_mode(robot, zone, task.mode, np.array(task.start), np.array(task.goal), options=task.options,
                    inside=inside, observers=())  # the batch's bar counts tasks; a worker logs no stages


def execute_task(task: Task, out: str, after: object = None) -> bool:
    """Run ``task`` and store its rows under ``out``/tasks/ (with an attempt record made at the
    start); returns whether a step failed. ``after`` is ignored: on Dask it is the inside
    task's future, so that the free task runs once the inside plan is stored. A failed step is
    a row with its stage, status and reason (:func:`~zonetraj.study.comparison.metrics_row`);
    an unexpected error is stored too, as stage ``task`` with its traceback, so one broken
    motion never stops the study."""
    store = TaskStore(out)
    store.mark_attempt(task.id)
    try:
        result = _run(task, store)
    except Exception as exc:  # recorded as the task's failure, with its traceback
        _log.exception("task %s failed unexpectedly", task.id)
        store.write(task.id, task.key, failure_rows(task, f"{type(exc).__name__}: {exc}"), failed=True,
                    traceback=traceback.format_exc())
        return True
    if task.mode == "inside" and result.plan is not None:
        store.write_plan(task.id, result.plan)  # before the result: a stored inside result has its plan
    failed = bool(result.failures)
    store.write(task.id, task.key, _rows(task, result), failed=failed)
    return failed
