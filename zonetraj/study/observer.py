"""What a running study tells: an observer (Crocoddyl's callbacks are the model) is told when the
study starts, when each stage of each pair and mode starts and ends, and when it is done.

:class:`StudyObserver` does nothing; subclass it and override what you need. The study's
functions (:func:`~zonetraj.study.run_study`, :func:`~zonetraj.study.compare_modes`,
:func:`~zonetraj.study.run_mode`) take a sequence of observers and tell each in turn; by default
:class:`LoggingObserver`, so a study in Python says what it does when logging is configured.
:class:`StageTimes` sums the stages' wall times into a :class:`~zonetraj._core.clock.StageClock`
(``timings.json``), from the same clock readings the observers are told.
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Literal

from zonetraj._core.clock import StageClock

# "task": a batch task that stopped on an unexpected error (zonetraj.batch), not a pipeline step.
Stage = Literal["duration", "planning", "timing", "replay", "task"]


@dataclass(frozen=True)
class StudyStage:
    """One stage of a mode (or, for ``duration``, of a pair): its ``kind`` and, for a law
    (``timing``) or its replays (``replay``), the ``timing`` it is of. ``str()`` is what a
    person reads: "duration", "planning", "nlp law", "replay toppra"."""

    kind: Stage
    timing: str | None = None

    def __str__(self) -> str:
        if self.kind == "timing":
            return f"{self.timing} law"
        return f"replay {self.timing}" if self.kind == "replay" else self.kind


class StudyObserver:
    """Told what a study does; every method does nothing here. ``pair`` is the pair's name
    (None for :func:`~zonetraj.study.compare_modes` called alone), ``mode`` None for a stage of
    the whole pair (its duration)."""

    def started(self, total: int) -> None:
        """The study starts; ``total`` stages will run if none fails (a failure skips the
        stages after it: :meth:`skipped`)."""

    def stage_started(self, pair: str | None, mode: str | None, stage: StudyStage) -> None:
        """``stage`` of ``pair``'s ``mode`` starts."""

    def stage_finished(self, pair: str | None, mode: str | None, stage: StudyStage, seconds: float) -> None:
        """``stage`` ended after ``seconds`` of wall time (s), done or failed."""

    def skipped(self, pair: str | None, mode: str | None, count: int) -> None:
        """``count`` stages of ``pair``'s ``mode`` (all its modes when None) will not run: a
        stage they need failed."""

    def finished(self) -> None:
        """The study is done (also when it stopped on an exception)."""


class LoggingObserver(StudyObserver):
    """Each stage's start and end at INFO on the logger ``zonetraj.study``."""

    def __init__(self, logger: logging.Logger | None = None) -> None:
        self.logger = logger or logging.getLogger("zonetraj.study")
        self.total = self.done = 0

    def started(self, total: int) -> None:
        self.total, self.done = total, 0
        self.logger.info("study: %d stages", total)

    def stage_started(self, pair: str | None, mode: str | None, stage: StudyStage) -> None:
        self.logger.info("%s: %s (stage %d of %d)", stage_label(pair, mode), stage, self.done + 1, self.total)

    def stage_finished(self, pair: str | None, mode: str | None, stage: StudyStage, seconds: float) -> None:
        self.done += 1
        self.logger.info("%s: %s ended in %.1f s", stage_label(pair, mode), stage, seconds)

    def skipped(self, pair: str | None, mode: str | None, count: int) -> None:
        self.done += count
        self.logger.info("%s: %d stages skipped after a failure", stage_label(pair, mode), count)

    def finished(self) -> None:
        self.logger.info("study: done")


class StageTimes(StudyObserver):
    """Sums each stage's wall time into ``clock`` by kind, the duration counted as planning (the
    stages of ``timings.json``: planning, timing, replay)."""

    def __init__(self, clock: StageClock) -> None:
        self.clock = clock

    def stage_finished(self, pair: str | None, mode: str | None, stage: StudyStage, seconds: float) -> None:
        self.clock.add("planning" if stage.kind == "duration" else stage.kind, seconds)


def stage_label(pair: str | None, mode: str | None) -> str:
    """Which motion a stage is of: "p03 inside", "p03" (the whole pair), "inside", "pair"."""
    return " ".join(part for part in (pair, mode) if part) or "pair"


def mode_stages(timings: Sequence[str], replay: bool) -> int:
    """How many stages one mode runs: its plan, a law per timing and, with ``replay``, each law's
    replays."""
    return 1 + len(timings) * (2 if replay else 1)


class Observers:
    """The observers of one study, told in turn (each event to each observer, in order), each
    stage as one of the pair named ``pair`` (None: :func:`~zonetraj.study.compare_modes` or
    :func:`~zonetraj.study.run_mode` called alone)."""

    def __init__(self, observers: Sequence[StudyObserver] | None, pair: str | None = None) -> None:
        self.observers = tuple((LoggingObserver(),) if observers is None else observers)
        self.pair = pair

    def started(self, total: int) -> None:
        for observer in self.observers:
            observer.started(total)

    def skipped(self, mode: str | None, count: int) -> None:
        for observer in self.observers if count else ():
            observer.skipped(self.pair, mode, count)

    def finished(self) -> None:
        for observer in self.observers:
            observer.finished()

    @contextlib.contextmanager
    def stage(self, mode: str | None, stage: StudyStage) -> Iterator[None]:
        """Tell every observer that ``stage`` starts, run the block, and tell its wall time when it
        ends (also when it raises)."""
        for observer in self.observers:
            observer.stage_started(self.pair, mode, stage)
        started = time.perf_counter()
        try:
            yield
        finally:
            seconds = time.perf_counter() - started
            for observer in self.observers:
                observer.stage_finished(self.pair, mode, stage, seconds)

    @contextlib.contextmanager
    def study(self, total: int) -> Iterator[None]:
        """:meth:`started` before the block, :meth:`finished` after it (also when it raises)."""
        self.started(total)
        try:
            yield
        finally:
            self.finished()
