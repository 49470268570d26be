"""The figures across variants: how inside's energy ratios and each mode's energy move with a
varied parameter (medians, IQR as error bars; one point per variant, the other parameters
mixed in where the grid varies several)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from zonetraj.batch.report import AGAINST, VariantSummary
from zonetraj.study import Spread


def _errorbar(ax, x: np.ndarray, spreads: list[Spread | None], label: str, colour: str) -> None:
    kept = [(k, s) for k, s in enumerate(spreads) if s is not None and s.count]
    if not kept:
        return
    keep = [k for k, _ in kept]
    median = np.array([s.median for _, s in kept])
    low = median - np.array([s.q1 for _, s in kept])
    high = np.array([s.q3 for _, s in kept]) - median
    ax.errorbar(x[keep], median, yerr=[low, high], fmt="o-", capsize=3, color=colour, label=label)


def parameter_figure(variants: list[VariantSummary], parameter: str, modes: tuple[str, ...]) -> Figure:
    """Left: inside's energy over outside's and naive's against ``parameter``; right: each
    mode's energy at T. Numbers on a numeric axis, other values (a combination) as categories."""
    values = [v.params[parameter] for v in variants]
    numeric = all(isinstance(value, (int, float)) for value in values)
    x = np.array(values, dtype=float) if numeric else np.arange(len(values), dtype=float)
    figure = Figure(figsize=(10, 4), layout="constrained")
    left, right = figure.subplots(1, 2)
    for k, against in enumerate(AGAINST):
        _errorbar(left, x, [None if (r := v.ratio(against)) is None else r.ratio for v in variants],
                  f"inside / {against}", f"C{k + 1}")
    left.axhline(1.0, color="0.3", ls="--", lw=0.8)
    left.set(xlabel=parameter, ylabel="energy ratio (median, IQR)", title=f"inside's energy ratio vs {parameter}")
    for k, mode in enumerate(modes):
        _errorbar(right, x, [next((m.energy_J for m in v.summary.modes if m.mode == mode), None) for v in variants],
                  mode, f"C{k}")
    right.set(xlabel=parameter, ylabel="energy at T, J (median, IQR)", title=f"energy per mode vs {parameter}")
    for ax in (left, right):
        if not numeric:
            ax.set_xticks(x, [str(value) for value in values])
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    return figure
