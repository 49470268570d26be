"""Heatmaps over the placement region's x, y: per grid cell the share of its yaws that reach
every point, the best zone share over its yaws, the lowest planned cycle energy and the shortest
cycle at full speed over its yaws; the refinement's candidates, the best and the given placement
marked."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

PANELS = {"reachable": "share of yaws reaching every point", "zone_share": "best share in the zone over yaw",
          "cycle_energy_J": "lowest planned cycle energy over yaw, J",
          "cycle_time_s": "shortest cycle at full speed over yaw, s"}


def _cell_values(rows: list[dict[str, Any]], xs: np.ndarray, ys: np.ndarray, name: str) -> np.ndarray:
    values = np.full((len(ys), len(xs)), np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            here = [r for r in rows if np.isclose(r["x"], x) and np.isclose(r["y"], y)]
            if name == "reachable":
                values[i, j] = np.mean([r["reachable"] for r in here])
                continue
            found = [r[name] for r in here if r[name] is not None]
            if found:
                values[i, j] = max(found) if name == "zone_share" else min(found)
    return values


def heatmaps_figure(rows: list[dict[str, Any]], best: dict[str, Any] | None, given: dict[str, Any]) -> Figure:
    """The four heatmaps (module docstring) of the grid's rows."""
    grid = [r for r in rows if r["on_grid"]]
    xs, ys = np.unique([r["x"] for r in grid]), np.unique([r["y"] for r in grid])
    figure = Figure(figsize=(17, 4), layout="constrained")
    for ax, (name, title) in zip(figure.subplots(1, len(PANELS)), PANELS.items()):
        values = _cell_values(grid, xs, ys, name)
        extent = None
        if len(xs) > 1 and len(ys) > 1:
            dx, dy = np.diff(xs).min() / 2, np.diff(ys).min() / 2
            extent = (xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy)
        shares = name in ("reachable", "zone_share")  # on [0, 1], so a constant one reads as what it is
        image = ax.imshow(values, origin="lower", extent=extent, aspect="auto", vmin=0.0 if shares else None,
                          vmax=1.0 if shares else None, cmap="viridis" if shares else "viridis_r")
        figure.colorbar(image, ax=ax)
        if extent is not None:
            refined = [r for r in rows if r["source"] == "refine"]
            ax.plot([r["x"] for r in refined], [r["y"] for r in refined], ".", color="white", label="refinement")
            ax.plot(given["x"], given["y"], "s", color="red", mfc="none", label="given")
            if best is not None:
                ax.plot(best["x"], best["y"], "*", color="orange", ms=12, label="best")
            ax.set_xlabel("base x, m")
            ax.set_ylabel("base y, m")
        else:  # a line of the region (x or y fixed): the cells in grid order, no markers
            ax.set_xlabel("grid cell")
        ax.set_title(title, fontsize=10)
    if len(xs) > 1 and len(ys) > 1:
        figure.axes[0].legend(fontsize=8, loc="upper right")
    return figure
