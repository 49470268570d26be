"""Running a study's tasks: in this process (``workers=0``), on a Dask ``LocalCluster`` of K
single-threaded worker processes, or on an existing Dask cluster (``scheduler``).

Each variant is prepared (zone analysed, motions drawn) once, as a task of its own; its motion
tasks are submitted when it is ready, each skipped when ``DIR/tasks/`` already holds its
result for the same inputs. So a study restarted after a kill redoes only what had not
finished, and a task whose result is stored — a failure too — is not run again unless
``retry_failed``. A task whose worker died more often than Dask allows
(``distributed.scheduler.allowed-failures``) is stored as failed with that reason, never
retried silently forever. A progress bar on stderr counts the tasks done, failed and their rate.
"""

from __future__ import annotations

import contextlib
import functools
import logging
import socket
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from zonetraj.batch.spec import StudySpec, Variant
from zonetraj.batch.store import TaskStore
from zonetraj.batch.tasks import Task, execute_task, failure_rows, make_tasks
from zonetraj.batch.variants import PreparedVariant, prepare_variant, prepared_before
from zonetraj.errors import InputError, ZonetrajError

_log = logging.getLogger(__name__)


@dataclass
class BatchRun:
    """What a run did: every ``task`` of the prepared variants in study order, the
    ``prepared`` variants, the variants that could not be prepared (name → reason), and how
    many tasks ran now (``executed``) or were found done (``reused``)."""

    tasks: list[Task] = field(default_factory=list)
    prepared: dict[str, PreparedVariant] = field(default_factory=dict)
    variant_failures: dict[str, str] = field(default_factory=dict)
    executed: int = 0
    reused: int = 0
    failed: int = 0

    def rows(self, out: str | Path) -> list[dict[str, Any]]:
        """Every task's rows from the store, in study order."""
        store = TaskStore(out)
        rows: list[dict[str, Any]] = []
        for task in self.tasks:
            result = store.read(task.id, task.key)
            if result is None:  # every task of a run stores its rows, a failure's too: changed since
                raise InputError(f"{store.result_path(task.id)}: no stored result of this task (deleted, or "
                                 "written by another run): run the study again")
            rows += result["rows"]
        return rows


class _Bar:
    """tqdm over the tasks: done (reused ones included), failed, rate; the total grows as
    variants are prepared."""

    def __init__(self, show: bool) -> None:
        self.total = 0  # kept here: tqdm's total may be None
        self.bar = tqdm(total=self.total, desc="study", unit="task", file=sys.stderr, dynamic_ncols=True,
                        disable=not show)
        self.failed = 0

    def add(self, count: int) -> None:
        self.total += count
        self.bar.total = self.total
        self.bar.refresh()

    def done(self, failed: bool, reused: bool = False) -> None:
        self.failed += failed
        self.bar.set_postfix_str(f"failed {self.failed}", refresh=False)
        if reused:
            self.bar.n += 1  # not counted in the rate: nothing ran
            self.bar.last_print_n = self.bar.n
            self.bar.refresh()
        else:
            self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _prepared(run: BatchRun, variant: Variant, prepare: Callable[[], PreparedVariant]) -> PreparedVariant | None:
    """``prepare()``'s variant, or None with its reason kept in ``run``."""
    try:
        prepared = prepare()
    except ZonetrajError as exc:
        _log.error("variant %s: %s", variant.name, exc)
        run.variant_failures[variant.name] = str(exc)
        return None
    run.prepared[variant.name] = prepared
    return prepared


class _Plan:
    """The work left: the variants to prepare, and per prepared variant its tasks (all of
    them, in order) with those to run."""

    def __init__(self, study: StudySpec, out: Path, retry_failed: bool, run: BatchRun, bar: _Bar) -> None:
        self.study, self.store, self.retry_failed, self.run, self.bar = study, TaskStore(out), retry_failed, run, bar
        self.tasks: dict[str, list[Task]] = {}
        self.to_prepare: list[Variant] = []
        self.todo: list[Task] = []  # of the variants prepared before
        for variant in study.variants:
            prepared = prepared_before(study, variant, out)
            if prepared is None:
                self.to_prepare.append(variant)
            else:
                self.run.prepared[variant.name] = prepared
                self.todo += self.add(prepared)

    def add(self, prepared: PreparedVariant) -> list[Task]:
        """Record a prepared variant's tasks; the ones to run, the others counted as done."""
        tasks = self.tasks[prepared.name] = make_tasks(self.study, prepared)
        self.bar.add(len(tasks))
        todo = []
        for task in tasks:
            stored = self.store.read(task.id, task.key)
            if stored is None or (self.retry_failed and stored["failed"]):
                todo.append(task)
            else:
                self.run.reused += 1
                self.bar.done(stored["failed"], reused=True)
        return todo

    def finished(self, task: Task, failed: bool) -> None:
        self.run.executed += 1
        self.bar.done(failed)

    def close(self) -> None:
        self.run.tasks = [task for variant in self.study.variants for task in self.tasks.get(variant.name, [])]


def _run_here(work: _Plan, out: Path, todo: list[Task]) -> None:
    for task in todo:
        work.finished(task, execute_task(task, str(out)))
    for variant in work.to_prepare:
        prepared = _prepared(work.run, variant, functools.partial(prepare_variant, work.study, variant, out))
        for task in [] if prepared is None else work.add(prepared):
            work.finished(task, execute_task(task, str(out)))


# Connecting to a live scheduler takes milliseconds; Dask's own timeout (30 s) is for the
# whole handshake of a loaded one, after which the study's folder would already be written.
SCHEDULER_CONNECT_TIMEOUT_S = 5.0


def check_scheduler(address: str, timeout_s: float = SCHEDULER_CONNECT_TIMEOUT_S) -> None:
    """Check that a TCP or TLS Dask scheduler listens at ``address`` (``tcp://host:port``; other
    schemes are left to Dask), with a connect timeout of ``timeout_s``: a study checks it before it
    writes anything.

    Raises:
        InputError: the address is malformed, or nothing accepts a connection there.
    """
    try:
        from distributed.comm.addressing import parse_address, parse_host_port
    except ImportError:
        return  # _client says what to install
    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location) if scheme in ("tcp", "tls") else (None, None)
    except ValueError as exc:
        raise InputError(f"--scheduler {address}: not an address ({exc}): give e.g. tcp://host:8786") from None
    if host is None:
        return
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as exc:
        reason = "timed out" if isinstance(exc, TimeoutError) else exc.strerror or str(exc)
        raise InputError(f"--scheduler {address}: cannot connect ({reason}): start the scheduler there, or give "
                         "its address (dask scheduler prints it)") from None


@contextlib.contextmanager
def dask_client(workers: int, scheduler: str | None) -> Iterator[Any]:
    """A Dask client: of the cluster at ``scheduler``, else of a LocalCluster of ``workers`` processes."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError("running on Dask needs dask.distributed: pip install 'zonetraj[cluster]', or give "
                         "--workers 0 to run in this process") from None
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="30s")
        except OSError as exc:  # it listened when checked (check_scheduler), but no Dask handshake came
            raise InputError(f"--scheduler {scheduler}: {exc}: start a Dask scheduler there, or give its address "
                             "(dask scheduler prints it)") from None
        with client:
            yield client
        return
    # One thread per worker process: the planner keeps a solver cache per thread, and
    # processes, not threads, put every core to work on Python-heavy tasks.
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        try:
            yield client
        except BaseException:  # Ctrl-C, or an error: stop now, not after the tasks under way
            _kill_workers(cluster)
            raise


# A nanny's close asks its worker to finish the task under way and kills it only after 0.8 of its
# timeout (distributed's WorkerProcess.kill; 4 s by default): Ctrl-C took 5.1 s on a loaded machine.
# Killing loses nothing: a task stores its result atomically when it ends, and a restart redoes it.
_KILL_AFTER_S = 0.1


def _kill_workers(cluster: Any) -> None:
    """Stop the local ``cluster``'s worker processes at once: each nanny closes (so it does not
    start its worker again) and kills its worker after :data:`_KILL_AFTER_S`."""
    for nanny in list(cluster.workers.values()):
        # TimeoutError: the killed process was not reaped within the timeout; it was sent SIGKILL.
        with contextlib.suppress(TimeoutError):
            cluster.sync(nanny.close, timeout=_KILL_AFTER_S)


def _run_on_dask(work: _Plan, out: Path, todo: list[Task], workers: int, scheduler: str | None) -> None:
    from distributed import as_completed

    with dask_client(workers, scheduler) as client:
        preparing = {client.submit(prepare_variant, work.study, variant, str(out), pure=False): variant
                     for variant in work.to_prepare}
        running: dict[Any, Task] = {}
        pending = as_completed(preparing)

        def submit(tasks: list[Task]) -> None:
            submitted: dict[str, Any] = {}
            for task in tasks:
                after = submitted.get(task.inside[0]) if task.inside else None
                submitted[task.id] = future = client.submit(execute_task, task, str(out), after,
                                                            key=f"{task.id}-{task.key}", pure=False)
                running[future] = task
                pending.add(future)

        submit(todo)
        try:
            for future in pending:
                if future in preparing:
                    prepared = _prepared(work.run, preparing[future], future.result)
                    submit([] if prepared is None else work.add(prepared))
                    continue
                task = running.pop(future)
                try:
                    failed = future.result()
                except Exception as exc:  # KilledWorker, a lost task: stored as its failure
                    _log.error("task %s: %s", task.id, exc)
                    work.store.write(task.id, task.key, failure_rows(task, f"{type(exc).__name__}: {exc}"),
                                     failed=True)
                    failed = True
                work.finished(task, failed)
        except BaseException:  # Ctrl-C, or an error: nothing more of this study runs on the cluster
            client.cancel([*preparing, *running], force=True)
            raise


def run_batch(study: StudySpec, out: str | Path, *, workers: int = 0, scheduler: str | None = None,
              retry_failed: bool = False, progress: bool = False) -> BatchRun:
    """Run every task of ``study`` whose result ``out``/tasks/ lacks (module docstring):
    ``workers`` = 0 in this process, K > 0 on a LocalCluster of K processes, or on the Dask
    cluster at ``scheduler`` (an address such as ``tcp://host:8786``). ``progress``: a bar on
    stderr. Returns what ran; the rows are read from the store (:meth:`BatchRun.rows`)."""
    out = Path(out)
    run, bar = BatchRun(), _Bar(progress)
    try:
        work = _Plan(study, out, retry_failed, run, bar)
        if not work.todo and not work.to_prepare:
            pass  # everything is stored: no cluster to start
        elif workers == 0 and scheduler is None:
            _run_here(work, out, work.todo)
        else:
            _run_on_dask(work, out, work.todo, workers, scheduler)
        work.close()
    finally:
        bar.close()
    run.failed = bar.failed
    return run
