"""The cell's figures (matplotlib's object API, :mod:`zonetraj._core.files`): the cycle's Gantt
chart, every move's energy–time front with the strategies' points on it, the energy per move
of the three strategies, and the tool's path in 3-D. Each draws a :class:`CellRun`'s numbers,
the ones cell.json holds."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from zonetraj.cells.run import CellRun
from zonetraj.model.kinematics import point_function

# One colour per strategy in every figure; the move/dwell/wait colours of the Gantt chart.
STRATEGY_COLOURS = {"energy_optimal": "#1f5fbf", "speed_override": "#f08c00", "time_optimal_wait": "#c8102e"}
STRATEGY_LABELS = {"energy_optimal": "energy-optimal split", "speed_override": "one speed override",
                   "time_optimal_wait": "time-optimal, then wait"}
SEGMENT_COLOURS = {"move": "#1f5fbf", "dwell": "#9aa5b1", "wait": "#f3c16b"}


def gantt_figure(run: CellRun) -> Figure:
    """One row per strategy: its cycle's moves, dwells and wait over time, the takt marked."""
    figure = Figure(figsize=(11, 0.9 * len(run.strategies) + 1.4), layout="constrained")
    ax = figure.add_subplot()
    for row, strategy in enumerate(run.strategies.values()):
        for segment in strategy.cycle.segments:
            ax.broken_barh([(segment.start_s, segment.duration_s)], (row - 0.35, 0.7),
                           facecolors=SEGMENT_COLOURS[segment.kind], edgecolors="white")
            if segment.kind == "move":
                ax.text(segment.start_s + segment.duration_s / 2, row, segment.name.split("_", 1)[-1],
                        ha="center", va="center", color="white", fontsize=7, clip_on=True)
    takt = run.strategies["energy_optimal"].split.takt_s
    ax.axvline(takt, color="black", linestyle="--", linewidth=1)
    ax.text(takt, len(run.strategies) - 0.45, f" takt {takt:.3f} s", va="bottom", fontsize=8)
    ax.set_yticks(range(len(run.strategies)), [STRATEGY_LABELS[name] for name in run.strategies])
    ax.invert_yaxis()
    ax.set_xlabel("cycle time, s")
    ax.set_title(f"{run.spec.name}: the cycle (blue moves, grey dwells, yellow the wait for the takt)")
    return figure


def fronts_figure(run: CellRun) -> Figure:
    """Each move's front E(T) (its points and fit, T_min marked) with the three strategies' moves
    (their laws' energies at their durations), and the other mode's front when compared."""
    count = len(run.fronts)
    columns = min(count, 3)
    rows = -(-count // columns)
    figure = Figure(figsize=(4.4 * columns, 3.4 * rows), layout="constrained")
    other = run.comparison.fronts if run.comparison is not None and run.comparison.fronts else {}
    for k, (name, front) in enumerate(run.fronts.items()):
        ax = figure.add_subplot(rows, columns, k + 1)
        durations = [p.duration_s for p in front.points]
        ax.plot(durations, [p.energy_J for p in front.points], "o", color="#333333", markersize=4,
                label=f"front ({front.mode})")
        hull_t, hull_e = front.hull
        ax.plot(hull_t, hull_e, "-", color="#333333", linewidth=1)
        ax.plot([front.minimum_duration_s], [front.time_optimal_energy_J], "s", color="#333333", markersize=5,
                label="time-optimal")
        knee = front.points[front.knee_index]
        ax.plot([knee.duration_s], [knee.energy_J], "*", color="#2a9d3f", markersize=11, label="knee")
        if name in other:
            theirs = other[name]
            ax.plot([p.duration_s for p in theirs.points], [p.energy_J for p in theirs.points], ".--",
                    color="#888888", linewidth=0.8, label=f"front ({theirs.mode})")
        index = list(run.fronts).index(name)
        for strategy, result in run.strategies.items():
            measured = [s.energy_J for s in result.cycle.segments if s.kind == "move"][index]
            ax.plot([result.split.durations_s[index]], [measured], "D", color=STRATEGY_COLOURS[strategy],
                    markersize=6, label=STRATEGY_LABELS[strategy], fillstyle="none", markeredgewidth=1.6)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("duration T, s")
        ax.set_ylabel(f"{run.spec.energy} energy, J")
        if k == 0:
            ax.legend(fontsize=7)
    return figure


def energy_figure(run: CellRun) -> Figure:
    """Bars: each move's energy (its law, under the cell's model) per strategy, and the cycle's."""
    names = list(run.fronts)
    figure = Figure(figsize=(max(6.0, 1.5 * len(names) + 3), 3.8), layout="constrained")
    ax = figure.add_subplot()
    width = 0.8 / len(run.strategies)
    x = np.arange(len(names) + 1)
    for k, (strategy, result) in enumerate(run.strategies.items()):
        per_move = [s.energy_J for s in result.cycle.segments if s.kind == "move"]
        values = [*per_move, result.cycle.energy_J]
        ax.bar(x + (k - (len(run.strategies) - 1) / 2) * width, values, width, color=STRATEGY_COLOURS[strategy],
               label=f"{STRATEGY_LABELS[strategy]} ({result.cycle.energy_J:.3g} J)")
    ax.set_xticks(x, [name.split("_", 1)[-1] for name in names] + ["whole cycle"], fontsize=8)
    ax.set_ylabel(f"{run.spec.energy} energy, J")
    ax.set_title("energy per move and of the cycle, by strategy")
    ax.legend(fontsize=8)
    return figure


def tool_path_figure(run: CellRun) -> Figure | None:
    """The tool's path over the energy-optimal cycle in 3-D (world frame, m), the points marked;
    None when the cell names no tool."""
    if run.spec.tool is None:
        return None
    point = point_function(run.robot, run.spec.tool)
    law = run.strategies["energy_optimal"].cycle.law
    step = max(1, len(law.t) // 2000)
    xyz = np.array([np.asarray(point(q)[0]).ravel() for q in law.q[::step]])
    figure = Figure(figsize=(6.5, 5.5), layout="constrained")
    ax = figure.add_subplot(projection="3d")
    ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], color=STRATEGY_COLOURS["energy_optimal"], linewidth=1.5)
    for name, cell_point in run.points.items():
        if cell_point.tool_xyz is not None:
            ax.scatter(*cell_point.tool_xyz, color="black", s=18)
            ax.text(*cell_point.tool_xyz, f" {name}", fontsize=8)
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_zlabel("z, m")
    ax.set_title(f"the tool ({run.spec.tool}) over the energy-optimal cycle")
    return figure
