"""The study's figures: one pair's paths over the zone with each mode's distance to the zone's
boundary over time, its motions in MuJoCo, and, over every pair, the distributions of energy and
duration per mode and inside's energy ratio per pair.

The per-pair figures draw the objects of a :class:`~zonetraj.study.comparison.Comparison`; the
distributions draw the rows of metrics.csv, the numbers the report prints. Every figure gives a
mode the same colour (:data:`MODE_COLOURS`), none the zone's green.
"""

from __future__ import annotations

import textwrap
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from zonetraj.laws.options import Timing
from zonetraj.model.robot import Robot
from zonetraj.planning.options import Mode
from zonetraj.planning.plots import map_joints, shade_zone
from zonetraj.planning.result import Plan
from zonetraj.study.comparison import Comparison
from zonetraj.study.summary import EQUAL_DURATION, REFERENCE
from zonetraj.zones.plots import ZONE_COLOUR, ZONE_EDGE, zone_patch
from zonetraj.zones.zone import Zone

# One colour per mode in every study figure and the GIF, each far from the zone's green and from
# the others (naive near-black: it is drawn dashed over line's path, which it shares).
MODE_COLOURS = {"inside": "#1f5fbf", "free": "#f08c00", "outside": "#c8102e", "naive": "#202020",
                "line": "#9b59d0"}


def _style(mode: str) -> dict[str, Any]:
    """How a mode's line is drawn: line wide and pale under naive's dashes (they share a path),
    inside wide under the others' thin lines."""
    if mode == "line":
        return {"color": MODE_COLOURS[mode], "lw": 5.0, "alpha": 0.55, "zorder": 2}
    if mode == REFERENCE:  # free may keep the inside plan: inside wider, so it shows round free's line
        return {"color": MODE_COLOURS[mode], "lw": 3.6, "zorder": 2.5}
    return {"color": MODE_COLOURS[mode], "ls": "--" if mode == "naive" else "-", "lw": 1.5, "zorder": 3}


def axis_label(robot: Robot, joint: int) -> str:
    unit = "rad" if robot.joint_types[joint] == "hinge" else "m"
    return f"{robot.joint_names[joint]} ({unit})"


def value_text(robot: Robot, joint: int, value: float) -> str:
    """"q4 = 0.52 rad": a joint's value with its unit."""
    return f"{robot.joint_names[joint]} = {value:.2f} {'rad' if robot.joint_types[joint] == 'hinge' else 'm'}"


def slice_caption(robot: Robot, zone_joints: list[int], i: int, j: int, start: np.ndarray) -> str:
    """What the zone map shows: the zone exactly when it is over joints i and j alone, else its
    slice through ``start`` (n,), the other zone joints' values named."""
    fixed = [k for k in zone_joints if k not in (i, j)]
    if not fixed:
        return f"the zone, exact: it depends on {robot.joint_names[i]} and {robot.joint_names[j]} alone"
    return textwrap.fill("the zone's slice through the start, " + ", ".join(value_text(robot, k, start[k])
                                                                          for k in fixed)
                         + "; the paths are projected onto it: their membership is on the right", 90)


def paths_figure(comparison: Comparison, title: str) -> Figure:
    """Two panels: every planned mode's path on the zone map (the zone's first two joints; the
    other zone joints at the start's values — the start is in the zone, so the slice shows the
    zone round it — named in the map's title), start and goal marked; and
    each mode's distance to the zone's boundary over time (:func:`draw_margins`), which holds for
    a zone over any number of joints."""
    robot, zone = comparison.robot, comparison.zone
    done = _planned(comparison)
    figure = Figure(figsize=(13, 5.5), layout="constrained")
    ax, margins = figure.subplots(1, 2)
    bounds = robot.bounds
    i, j = map_joints(zone, np.vstack([comparison.start, comparison.goal]))
    if done:
        shade_zone(ax, zone, bounds, i, j, comparison.start)
    for mode, plan in done:
        ax.plot(plan.path[:, i], plan.path[:, j], label=mode, **_style(mode))
    ax.plot(*comparison.start[[i, j]], "o", color="k", label="start", zorder=4)
    ax.plot(*comparison.goal[[i, j]], "s", color="k", label="goal", zorder=4)
    ax.set(xlim=bounds[i], ylim=bounds[j], xlabel=axis_label(robot, i), ylabel=axis_label(robot, j),
           title=f"{title}\n{slice_caption(robot, zone.joints, i, j, comparison.start)}")
    ax.title.set_fontsize(9)
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], zone_patch()], fontsize=8, loc="best")
    draw_margins(margins, comparison)
    return figure


def draw_margins(ax: Axes, comparison: Comparison) -> None:
    """Each planned mode's score(q(t)) − α over t/T, its plan's dense q(t): ≤ 0 exactly where the
    configuration is in the zone (``Zone.contains``, whatever the number of zone joints); the
    zone's side of the boundary shaded. Exact membership, not the planner's smooth g, which lies
    up to the zone's band above it."""
    zone = comparison.zone
    ax.axhspan(-1.0, 0.0, color=ZONE_COLOUR, zorder=0)
    ax.axhline(0.0, color=ZONE_EDGE, lw=1.0, zorder=1, label="boundary (score = α)")
    low, high = 0.0, 0.0
    for mode, plan in _planned(comparison):
        margin = _margin(plan, zone)
        low, high = min(low, margin.min()), max(high, margin.max())
        ax.plot(plan.dense.t / plan.duration_s, margin, label=mode, **_style(mode))
    pad = 0.05 * max(high - low, zone.alpha)
    ax.set(xlim=(0.0, 1.0), ylim=(low - pad, high + pad), xlabel="t / T",
           ylabel="score(q(t)) − α (normalized modulus; ≤ 0: in the zone)",
           title="each motion's distance to the zone's boundary over time\n(shaded: in the zone)")
    ax.title.set_fontsize(9)
    ax.grid(alpha=0.3)
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], zone_patch("in the zone")], fontsize=8, loc="best")


def _planned(comparison: Comparison) -> list[tuple[Mode, Plan]]:
    """(mode, plan) of every mode that has a plan, in the comparison's order."""
    return [(r.mode, r.plan) for r in comparison.results if r.plan is not None]


def _margin(plan: Plan, zone: Zone) -> np.ndarray:
    """(K,) score − α along the plan's dense samples."""
    return np.asarray(zone.score(plan.dense.q)) - zone.alpha


def motion_figure(comparison: Comparison, timing: Timing = EQUAL_DURATION) -> Figure:
    """q(t) and the applied τ(t) of every mode's ``timing`` law as MuJoCo's track replay ran them,
    one row per joint."""
    robot = comparison.robot
    figure = Figure(figsize=(11, 2.3 * robot.n + 0.6), layout="constrained")
    axes = np.atleast_2d(figure.subplots(robot.n, 2, sharex=True))
    for result in comparison.results:
        law = result.law(timing)
        if law is None or law.track is None:
            continue
        track = law.track
        for j in range(robot.n):
            axes[j, 0].plot(track.t, track.q[:, j], label=result.mode, **_style(result.mode))
            axes[j, 1].plot(track.t, track.tau[:, j], label=result.mode, **_style(result.mode))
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


def _strip(ax: Axes, groups: dict[str, list[float]], ylabel: str, title: str) -> None:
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
        ax.plot(k + jitter, values, "o", color=MODE_COLOURS[name], alpha=0.6, markersize=4)
    ax.set(ylabel=ylabel, title=title)
    ax.grid(alpha=0.3, axis="y")


def _values(rows: list[dict[str, Any]], mode: str, timing: str, column: str) -> list[float]:
    return [r[column] for r in rows if r["mode"] == mode and r["timing"] == timing and r[column] is not None]


def distributions_figure(rows: list[dict[str, Any]], fast_timing: str | None) -> Figure:
    """Per mode over the pairs: the energy of the equal-duration laws and, with a time-optimal
    timing, its laws' durations (and their energies, each at its own duration)."""
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    panels = 3 if fast_timing else 1
    figure = Figure(figsize=(5 * panels, 4.2), layout="constrained")
    axes = np.atleast_1d(figure.subplots(1, panels))
    _strip(axes[0], {m: _values(rows, m, EQUAL_DURATION, "energy_J") for m in modes}, "energy (J)",
           "energy at the pair's common T")
    if fast_timing:
        _strip(axes[1], {m: _values(rows, m, fast_timing, "duration_s") for m in modes}, "duration (s)",
               f"{fast_timing}: time-optimal duration")
        _strip(axes[2], {m: _values(rows, m, fast_timing, "energy_J") for m in modes}, "energy (J)",
               f"{fast_timing} laws' energy, each at its own duration")
    return figure


def ratios_figure(rows: list[dict[str, Any]]) -> Figure:
    """inside's energy over every other mode's, per pair (equal-duration laws); 1 dashed."""
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    pairs = list(dict.fromkeys(r["pair"] for r in rows))
    energy = {m: {r["pair"]: r["energy_J"] for r in rows if r["mode"] == m and r["timing"] == EQUAL_DURATION
                  and r["energy_J"] is not None} for m in modes}
    figure = Figure(figsize=(max(6.0, 0.22 * len(pairs) + 3), 4.2), layout="constrained")
    ax = figure.subplots()
    x = np.arange(len(pairs))
    for k, mode in enumerate(m for m in modes if m != REFERENCE):
        ratio = [energy[REFERENCE][p] / energy[mode][p] if p in energy[REFERENCE] and energy[mode].get(p) else np.nan
                 for p in pairs]
        ax.plot(x + 0.08 * (k - 1.5), ratio, "o", color=MODE_COLOURS[mode], label=f"inside / {mode}", markersize=5)
    ax.axhline(1.0, color="0.3", ls="--", lw=0.8)
    ax.set(xticks=x, ylabel="energy ratio", title="inside's energy over each mode's, per pair (equal duration)")
    ax.set_xticklabels(pairs, rotation=90 if len(pairs) > 12 else 0, fontsize=7 if len(pairs) > 12 else 9)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return figure
