"""SIGINT sent to this process from a watcher thread at a chosen moment of the main thread.

The moment is a predicate on the main thread's innermost Python frame, so a test can interrupt
IPOPT itself (a CasADi call made by the planner's solve) or TOPPRA rather than whatever Python
happens to run after a fixed delay."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from types import FrameType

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


@contextlib.contextmanager
def sigint_at(moment: Moment, timeout_s: float = 60.0) -> Iterator[dict[str, float]]:
    """Within the block, send SIGINT once the main thread reaches ``moment``; the yielded dict
    gets ``sent``, the time.perf_counter() of the signal (absent if it was never sent)."""
    record: dict[str, float] = {}
    main, done = threading.main_thread().ident, threading.Event()

    def watch() -> None:
        deadline = time.monotonic() + timeout_s
        while not done.is_set() and time.monotonic() < deadline:
            frame = sys._current_frames().get(main)
            if frame is not None and moment(frame):
                record["sent"] = time.perf_counter()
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
