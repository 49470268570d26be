"""Writing a replay: ``replay.json`` (the summary), ``replay.csv`` (the series) and ``replay.png``."""

from __future__ import annotations

import json
from pathlib import Path

from zonetraj._core.files import save_png, write_atomically
from zonetraj.replay.results import ReplaySeries


def replay_csv(result: ReplaySeries) -> str:
    """The CSV text of :meth:`ReplaySeries.table`, numbers in shortest round-trip form."""
    header, rows = result.table()
    return "\n".join([",".join(header), *(",".join(map(repr, row)) for row in rows.tolist())]) + "\n"


def write_replay(result: ReplaySeries, out_dir: str | Path, *, extra: dict | None = None) -> list[Path]:
    """Write ``out_dir``/replay.json (``result.to_dict()`` and ``extra``), replay.csv and
    replay.png (:func:`zonetraj.replay.plots.replay_figure`), each atomically; returns their paths."""
    from zonetraj.replay.plots import replay_figure  # matplotlib only when drawing

    out = Path(out_dir)
    summary = {**result.to_dict(), **(extra or {})}
    return [write_atomically(out / "replay.json", json.dumps(summary, indent=2, allow_nan=False) + "\n"),
            write_atomically(out / "replay.csv", replay_csv(result)),
            save_png(replay_figure(result), out / "replay.png")]
