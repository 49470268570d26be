"""Writing matplotlib figures as PNGs, atomically.

Figures are built with matplotlib's object API (``matplotlib.figure.Figure``), not pyplot: no
global figure registry or backend choice, so figures can be drawn headless and in several
threads at once (pyplot is not thread-safe), and importing zonetraj leaves the user's backend
alone.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from matplotlib.figure import Figure


def save_png(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` as a PNG via a temporary file in the same folder (no reader sees
    half a file) and return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
