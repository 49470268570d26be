"""Heatmaps over two of the placement region's axes (:func:`plane_axes`: the base's x, y, or
the task points' shift where those are fixed): per grid cell the share of its candidates (over
the other axes, yaw among them) that reach every point, the best zone share over them, the
lowest ranking cycle energy and the shortest cycle at full speed; the refinement's candidates,
the best and the given placement marked."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

PANELS = {"reachable": "share reaching every point", "zone_share": "best share in the zone",
          "cycle_energy_J": "lowest ranking cycle energy, J", "cycle_time_s": "shortest cycle at full speed, s"}
PLANE = ("x", "y", "shift_x", "shift_y", "shift_z")  # the axes a heatmap may span, in order of preference
LABELS = {"x": "base x, m", "y": "base y, m", "shift_x": "points' shift x, m", "shift_y": "points' shift y, m",
          "shift_z": "points' shift z, m"}


def plane_axes(rows: list[dict[str, Any]]) -> tuple[str, str]:
    """The heatmaps' two axes: the first two of :data:`PLANE` the grid's rows vary along (x, y
    where fewer vary)."""
    grid = [r for r in rows if r["on_grid"]]
    varying = [name for name in PLANE if len({r[name] for r in grid}) > 1]
    chosen = (varying + [name for name in ("x", "y") if name not in varying])[:2]
    return chosen[0], chosen[1]


def _cell_values(rows: list[dict[str, Any]], xs: np.ndarray, ys: np.ndarray, name: str,
                 axes: tuple[str, str]) -> np.ndarray:
    values = np.full((len(ys), len(xs)), np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            here = [r for r in rows if np.isclose(r[axes[0]], x) and np.isclose(r[axes[1]], y)]
            if name == "reachable":
                values[i, j] = np.mean([r["reachable"] for r in here])
                continue
            found = [r[name] for r in here if r[name] is not None]
            if found:
                values[i, j] = max(found) if name == "zone_share" else min(found)
    return values


def heatmaps_figure(rows: list[dict[str, Any]], best: dict[str, Any] | None, given: dict[str, Any],
                    axes: tuple[str, str] = ("x", "y")) -> Figure:
    """The four heatmaps (module docstring) of the grid's rows over ``axes`` (:func:`plane_axes`)."""
    grid = [r for r in rows if r["on_grid"]]
    a, b = axes
    xs, ys = np.unique([r[a] for r in grid]), np.unique([r[b] for r in grid])
    figure = Figure(figsize=(17, 4), layout="constrained")
    for ax, (name, title) in zip(figure.subplots(1, len(PANELS)), PANELS.items()):
        values = _cell_values(grid, xs, ys, name, axes)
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
            ax.plot([r[a] for r in refined], [r[b] for r in refined], ".", color="white", label="refinement")
            ax.plot(given[a], given[b], "s", color="red", mfc="none", label="given")
            if best is not None:
                ax.plot(best[a], best[b], "*", color="orange", ms=12, label="best")
            ax.set_xlabel(LABELS[a])
            ax.set_ylabel(LABELS[b])
        else:  # a line of the region (x or y fixed): the cells in grid order, no markers
            ax.set_xlabel("grid cell")
        ax.set_title(title, fontsize=10)
    if len(xs) > 1 and len(ys) > 1:
        figure.axes[0].legend(fontsize=8, loc="upper right")
    return figure
