"""The study's results on disk, one file per task, so that a killed study loses nothing that
finished and a restart redoes nothing that did.

Under ``DIR/tasks/``: ``<task>.json``, the task's rows and the digest of its inputs (a result
counts only for the same inputs), written atomically when the task ends, and, for an inside
task, ``<task>.plan.pkl``, the plan the free mode of the same motion starts from. Under
``DIR/attempts/``: one file per execution of a task, made when it starts (which worker and
process ran it), so the record shows every rerun, e.g. of a task whose worker was killed.
"""

from __future__ import annotations

import json
import os
import pickle
import socket
import time
from pathlib import Path
from typing import Any

from zonetraj._core.files import write_atomically, write_bytes_atomically
from zonetraj.planning.result import Plan

FORMAT = "zonetraj.batch.task/1"


class TaskStore:
    """The per-task files of the study folder ``out`` (module docstring)."""

    def __init__(self, out: str | Path) -> None:
        self.out = Path(out)
        self.tasks = self.out / "tasks"
        self.attempts = self.out / "attempts"

    def result_path(self, task_id: str) -> Path:
        return self.tasks / f"{task_id}.json"

    def read(self, task_id: str, key: str) -> dict[str, Any] | None:
        """The stored result of ``task_id`` when its inputs' digest is ``key``, else None."""
        try:
            result = json.loads(self.result_path(task_id).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return result if result.get("format") == FORMAT and result.get("key") == key else None

    def write(self, task_id: str, key: str, rows: list[dict[str, Any]], *, failed: bool,
              traceback: str | None = None) -> Path:
        """Store the task's ``rows`` (atomically: a kill leaves the old file or none)."""
        result = {"format": FORMAT, "task": task_id, "key": key, "failed": failed, "rows": rows,
                  "traceback": traceback}
        return write_atomically(self.result_path(task_id), json.dumps(result, indent=1) + "\n")

    def mark_attempt(self, task_id: str) -> Path:
        """Record that this process starts executing ``task_id``."""
        host, pid, now = socket.gethostname(), os.getpid(), time.time_ns()
        record = {"task": task_id, "host": host, "pid": pid, "started_ns": now}
        return write_atomically(self.attempts / f"{task_id}.{host}-{pid}-{now}.json", json.dumps(record) + "\n")

    def write_plan(self, task_id: str, plan: Plan) -> Path:
        return write_bytes_atomically(self.tasks / f"{task_id}.plan.pkl", pickle.dumps(plan))

    def read_plan(self, task_id: str) -> Plan | None:
        """The plan an earlier execution of ``task_id`` stored, None if there is none."""
        try:
            return pickle.loads((self.tasks / f"{task_id}.plan.pkl").read_bytes())
        except OSError:
            return None
