"""Wall time by stage: what a long job spent where, summed over every pass through a stage."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator


class StageClock:
    """Sums wall time per named stage. ``seconds`` maps stage → s, in the order the stages
    first ran."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}

    @contextlib.contextmanager
    def stage(self, name: str) -> Iterator[None]:
        """Time the block and add it to stage ``name`` (also when the block raises)."""
        started = time.perf_counter()
        try:
            yield
        finally:
            self.add(name, time.perf_counter() - started)

    def add(self, name: str, seconds: float) -> None:
        """Add ``seconds`` (s, measured elsewhere) to stage ``name``."""
        self.seconds[name] = self.seconds.get(name, 0.0) + seconds
