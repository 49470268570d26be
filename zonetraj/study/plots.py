"""The study's figures: one pair's paths over the zone and its motions in MuJoCo, and, over every
pair, the distributions of energy and duration per mode and inside's energy ratio per pair.

The per-pair figures draw the objects of a :class:`~zonetraj.study.comparison.Comparison`; the
distributions draw the rows of metrics.csv, the numbers the report prints.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from zonetraj.model.robot import Robot
from zonetraj.planning.plots import map_joints, shade_zone
from zonetraj.study.comparison import Comparison
from zonetraj.study.summary import EQUAL_DURATION, REFERENCE


def _colours(modes: list[str]) -> dict[str, str]:
    return {mode: f"C{k}" for k, mode in enumerate(modes)}


def axis_label(robot: Robot, joint: int) -> str:
    unit = "rad" if robot.joint_types[joint] == "hinge" else "m"
    return f"{robot.joint_names[joint]} ({unit})"


def paths_figure(comparison: Comparison, title: str) -> Figure:
    """Every planned mode's path on the zone map (the zone's first two joints; the others at the
    paths' mean), start and goal marked."""
    robot, zone = comparison.robot, comparison.zone
    done = [r for r in comparison.results if r.plan is not None]
    colours = _colours([r.mode for r in comparison.results])
    figure = Figure(figsize=(6.5, 5.5), layout="constrained")
    ax = figure.subplots()
    bounds = robot.bounds
    i, j = map_joints(zone, np.vstack([comparison.start, comparison.goal]))
    if zone is not None and done:
        shade_zone(ax, zone, bounds, i, j, np.mean([r.plan.path.mean(axis=0) for r in done], axis=0))
    for result in done:
        style = "--" if result.mode == "naive" else "-"  # naive and line share their path: naive dashed over it
        ax.plot(result.plan.path[:, i], result.plan.path[:, j], style, color=colours[result.mode], label=result.mode,
                lw=2.2 if result.mode == REFERENCE else 1.4)
    ax.plot(*comparison.start[[i, j]], "o", color="k", label="start")
    ax.plot(*comparison.goal[[i, j]], "s", color="k", label="goal")
    ax.set(xlim=bounds[i], ylim=bounds[j], xlabel=axis_label(robot, i), ylabel=axis_label(robot, j), title=title)
    ax.legend(fontsize=8, loc="best")
    return figure


def motion_figure(comparison: Comparison, timing: str = EQUAL_DURATION) -> Figure:
    """q(t) and the applied τ(t) of every mode's ``timing`` law as MuJoCo's track replay ran them,
    one row per joint."""
    robot = comparison.robot
    colours = _colours([r.mode for r in comparison.results])
    figure = Figure(figsize=(11, 2.3 * robot.n + 0.6), layout="constrained")
    axes = np.atleast_2d(figure.subplots(robot.n, 2, sharex=True))
    for result in comparison.results:
        law = result.law(timing)
        if law is None or law.track is None:
            continue
        track = law.track
        for j in range(robot.n):
            axes[j, 0].plot(track.t, track.q[:, j], color=colours[result.mode], label=result.mode)
            axes[j, 1].plot(track.t, track.tau[:, j], color=colours[result.mode], label=result.mode)
    units = {"hinge": "N·m", "slide": "N"}
    for j in range(robot.n):
        axes[j, 0].set_ylabel(axis_label(robot, j))
        axes[j, 1].set_ylabel(f"τ {robot.joint_names[j]} ({units[robot.joint_types[j]]})")
        for ax in axes[j]:
            ax.grid(alpha=0.3)
    if axes[0, 0].lines:
        axes[0, 0].legend(fontsize=8, ncol=2)
    axes[0, 0].set_title("q(t)")
    axes[0, 1].set_title("applied τ(t)")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    figure.suptitle(f"{timing} laws in MuJoCo's tracking simulation, T = {comparison.duration_s:.3f} s")
    return figure


def _strip(ax: Axes, groups: dict[str, list[float]], colours: dict[str, str], ylabel: str, title: str) -> None:
    """Box plots with every value as a dot (jittered deterministically)."""
    names = [name for name, values in groups.items() if values]
    if not names:
        ax.set_title(f"{title}: no values")
        return
    ax.boxplot([groups[name] for name in names], widths=0.5, showfliers=False)
    ax.set_xticks(range(1, len(names) + 1), names)
    for k, name in enumerate(names, start=1):
        values = np.asarray(groups[name])
        jitter = 0.12 * np.sin(np.arange(values.size) * 2.4)  # spread, same picture every run
        ax.plot(k + jitter, values, "o", color=colours[name], alpha=0.6, markersize=4)
    ax.set(ylabel=ylabel, title=title)
    ax.grid(alpha=0.3, axis="y")


def _values(rows: list[dict[str, Any]], mode: str, timing: str, column: str) -> list[float]:
    return [r[column] for r in rows if r["mode"] == mode and r["timing"] == timing and r[column] is not None]


def distributions_figure(rows: list[dict[str, Any]], fast_timing: str | None) -> Figure:
    """Per mode over the pairs: the energy of the equal-duration laws and, with a time-optimal
    timing, its laws' durations (and their energies, each at its own duration)."""
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    colours = _colours(modes)
    panels = 3 if fast_timing else 1
    figure = Figure(figsize=(5 * panels, 4.2), layout="constrained")
    axes = np.atleast_1d(figure.subplots(1, panels))
    _strip(axes[0], {m: _values(rows, m, EQUAL_DURATION, "energy_J") for m in modes}, colours, "energy (J)",
           "energy at the pair's common T")
    if fast_timing:
        _strip(axes[1], {m: _values(rows, m, fast_timing, "duration_s") for m in modes}, colours, "duration (s)",
               f"{fast_timing}: time-optimal duration")
        _strip(axes[2], {m: _values(rows, m, fast_timing, "energy_J") for m in modes}, colours, "energy (J)",
               f"{fast_timing} laws' energy, each at its own duration")
    return figure


def ratios_figure(rows: list[dict[str, Any]]) -> Figure:
    """inside's energy over every other mode's, per pair (equal-duration laws); 1 dashed."""
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    pairs = list(dict.fromkeys(r["pair"] for r in rows))
    colours = _colours(modes)
    energy = {m: {r["pair"]: r["energy_J"] for r in rows if r["mode"] == m and r["timing"] == EQUAL_DURATION
                  and r["energy_J"] is not None} for m in modes}
    figure = Figure(figsize=(max(6.0, 0.22 * len(pairs) + 3), 4.2), layout="constrained")
    ax = figure.subplots()
    x = np.arange(len(pairs))
    for k, mode in enumerate(m for m in modes if m != REFERENCE):
        ratio = [energy[REFERENCE][p] / energy[mode][p] if p in energy[REFERENCE] and energy[mode].get(p) else np.nan
                 for p in pairs]
        ax.plot(x + 0.08 * (k - 1.5), ratio, "o", color=colours[mode], label=f"inside / {mode}", markersize=5)
    ax.axhline(1.0, color="0.3", ls="--", lw=0.8)
    ax.set(xticks=x, ylabel="energy ratio", title="inside's energy over each mode's, per pair (equal duration)")
    ax.set_xticklabels(pairs, rotation=90 if len(pairs) > 12 else 0, fontsize=7 if len(pairs) > 12 else 9)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return figure
