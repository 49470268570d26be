"""Figure of a comparison study: every mode's path over the zone, energies and durations."""

from __future__ import annotations

from matplotlib.figure import Figure
import numpy as np

from zonetraj.model.robot import Robot
from zonetraj.planning.plots import map_joints, shade_zone
from zonetraj.study.comparison import Comparison


def comparison_figure(comparison: Comparison) -> Figure:
    """Paths over the zone map, energy per mode (NLP at the common T and the retimed law), and
    the retimed law's duration per mode."""
    robot, zone = comparison.robot, comparison.zone
    done = [r for r in comparison.results if r.plan is not None]
    figure = Figure(figsize=(15, 4.5), layout="constrained")
    ax_map, ax_energy, ax_time = figure.subplots(1, 3)
    bounds = robot.bounds
    i, j = map_joints(zone, np.vstack([comparison.start, comparison.goal]))
    if zone is not None and done:
        shade_zone(ax_map, zone, bounds, i, j, np.mean([r.plan.path.mean(axis=0) for r in done], axis=0))
    for k, result in enumerate(done):
        ax_map.plot(result.plan.path[:, i], result.plan.path[:, j], color=f"C{k}", label=result.mode)
    ax_map.plot(*comparison.start[[i, j]], "o", color="k", label="start")
    ax_map.plot(*comparison.goal[[i, j]], "s", color="k", label="goal")
    ax_map.set(xlim=bounds[i], ylim=bounds[j], xlabel=_axis_label(robot, i), ylabel=_axis_label(robot, j),
               title="paths over the zone (green)" if zone is not None else "paths")
    ax_map.legend(fontsize=8, loc="upper right")

    names = [r.mode for r in done]
    x = np.arange(len(done))
    ax_energy.bar(x - 0.2, [r.plan.energy_J for r in done], 0.4, label=f"NLP, T = {comparison.duration_s:.2f} s")
    law_energy = [np.nan if r.law is None else r.law.energy_J for r in done]
    law_duration = [np.nan if r.law is None else r.law.duration for r in done]
    ax_energy.bar(x + 0.2, law_energy, 0.4, label=f"{comparison.timing} law")
    ax_energy.set(xticks=x, xticklabels=names, ylabel="energy ∫Σ|τq̇|dt (J)", title="actuator energy")
    ax_energy.legend(fontsize=8)
    ax_time.bar(x, law_duration, 0.5, color="C2")
    ax_time.set(xticks=x, xticklabels=names, ylabel="duration (s)",
                title=f"{comparison.timing}: time-optimal duration on each path")
    for axis in (ax_energy, ax_time):
        axis.grid(alpha=0.3, axis="y")
    failed = [r.mode for r in comparison.failures]
    figure.suptitle(f"{robot.name}: energy-optimal plans by zone mode"
                    + (f" (failed: {', '.join(failed)})" if failed else ""))
    return figure


def _axis_label(robot: Robot, joint: int) -> str:
    unit = "rad" if robot.joint_types[joint] == "hinge" else "m"
    return f"{robot.joint_names[joint]} ({unit})"
