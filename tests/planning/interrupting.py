"""SIGINT sent to this process from a watcher thread at a chosen moment of the main thread.

The moment is a predicate on the main thread's innermost Python frame, so a test can interrupt
IPOPT itself (a CasADi call made by the planner's solve) or TOPPRA rather than whatever Python
happens to run after a fixed delay."""

from __future__ import annotations

import contextlib
import gc
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from types import FrameType

import pytest

from zonetraj.planning._interrupt import StopOnInterrupt
from zonetraj.planning._nlp import PlanningNLP

Moment = Callable[[FrameType], bool]


def _callers(frame: FrameType | None) -> Iterator[FrameType]:
    while frame is not None:
        yield frame
        frame = frame.f_back


def in_ipopt(frame: FrameType) -> bool:
    """The main thread is inside a CasADi call made by the planner's ``PlanningNLP.solve``, the
    IPOPT solve (and not in CasADi calls made elsewhere, as in the guess's inverse dynamics)."""
    outside_casadi = (f for f in _callers(frame) if Path(f.f_code.co_filename).name not in ("casadi.py",
                                                                                            "_interrupt.py"))
    first = next(outside_casadi, None)
    return (Path(frame.f_code.co_filename).name == "casadi.py" and first is not None
            and first.f_code.co_name == "solve" and Path(first.f_code.co_filename).name == "_nlp.py")


def in_toppra(frame: FrameType) -> bool:
    """The main thread is inside the toppra package."""
    return any(f"{os.sep}toppra{os.sep}" in f.f_code.co_filename for f in _callers(frame))


def raised_in(excinfo: pytest.ExceptionInfo, moment: Moment) -> bool:
    """The exception was raised while the main thread was at ``moment``: a frame of its
    traceback is (promptness as an event: the work interrupted had not ended)."""
    tb = excinfo.tb
    while tb is not None:
        if moment(tb.tb_frame):
            return True
        tb = tb.tb_next
    return False


def in_planning_solve(frame: FrameType) -> bool:
    """The frame is, or is called from, the planner's ``PlanningNLP.solve``."""
    return any(f.f_code.co_name == "solve" and Path(f.f_code.co_filename).name == "_nlp.py" for f in _callers(frame))


def ipopt_iterations(monkeypatch: pytest.MonkeyPatch) -> list[bool]:
    """Record every call of IPOPT's iteration callback (one per iteration, the initial point's
    included) in the returned list: whether it asked IPOPT to stop."""
    calls: list[bool] = []
    real = StopOnInterrupt.eval

    def counted(self, arg: list) -> list:
        stop = real(self, arg)
        calls.append(bool(float(stop[0])))
        return stop

    monkeypatch.setattr(StopOnInterrupt, "eval", counted)
    return calls


def last_ipopt_stats() -> dict:
    """IPOPT's statistics of the main thread's most recent planning solve."""
    return next(reversed(PlanningNLP._local.cache.values())).solver.stats()


def _main_frame(main: int | None) -> FrameType | None:
    """The main thread's innermost frame, with the garbage collector off while
    ``sys._current_frames()`` holds the interpreter's thread-list lock: a collection started by
    its allocations can run a finalizer that takes the same lock, and the watcher and the main
    thread then wait for each other forever (seen as an idle hang of this suite on Python 3.11.7:
    the watcher in gc_collect_main under _PyThread_CurrentFrames, the main thread waiting for the GIL)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        return sys._current_frames().get(main) if main is not None else None
    finally:
        if enabled:
            gc.enable()


@contextlib.contextmanager
def sigint_at(moment: Moment, timeout_s: float = 60.0,
              snapshot: Callable[[], object] | None = None) -> Iterator[dict[str, object]]:
    """Within the block, send SIGINT once the main thread reaches ``moment``; the yielded dict
    gets ``sent`` (absent if it was never sent), the value of ``snapshot()`` just before the
    signal (True without one)."""
    record: dict[str, object] = {}
    main, done = threading.main_thread().ident, threading.Event()

    def watch() -> None:
        deadline = time.monotonic() + timeout_s
        while not done.is_set() and time.monotonic() < deadline:
            frame = _main_frame(main)
            if frame is not None and moment(frame):
                record["sent"] = snapshot() if snapshot is not None else True
                os.kill(os.getpid(), signal.SIGINT)
                return
            time.sleep(0.002)

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    try:
        yield record
    finally:
        done.set()
        watcher.join()
