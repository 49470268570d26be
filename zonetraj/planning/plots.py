"""Figure of a plan: q(t), τ(t), and the path over the zone in two of the zone's joints."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from zonetraj.planning.result import Plan
from zonetraj.zones.plots import ZONE_COLOUR, ZONE_EDGE
from zonetraj.zones.zone import Zone

MAP_RESOLUTION = 161


def map_joints(zone: Zone | None, path: np.ndarray) -> tuple[int, int]:
    """The two joints of a zone map: the zone's first two (rpr3: q2, q3), else the two that
    move most along ``path`` (K, n)."""
    if zone is not None and len(zone.joints) >= 2:
        return zone.joints[0], zone.joints[1]
    travel = np.ptp(path, axis=0)
    first, second = np.argsort(-travel)[:2]
    return int(min(first, second)), int(max(first, second))


def shade_zone(ax: Axes, zone: Zone, bounds: np.ndarray, i: int, j: int, reference_q: np.ndarray) -> None:
    """Shade the zone (exact membership) on the (qᵢ, qⱼ) plane through ``reference_q`` (n,), the
    other joints held there; ``bounds`` (n, 2)."""
    axes = [np.linspace(bounds[k, 0], bounds[k, 1], MAP_RESOLUTION) for k in (i, j)]
    grid_i, grid_j = np.meshgrid(*axes, indexing="ij")
    q = np.tile(reference_q, (grid_i.size, 1))
    q[:, i], q[:, j] = grid_i.ravel(), grid_j.ravel()
    inside = np.asarray(zone.contains(q), dtype=float).reshape(grid_i.shape)
    ax.contourf(axes[0], axes[1], inside.T, levels=[0.5, 1.5], colors=[ZONE_COLOUR])
    ax.contour(axes[0], axes[1], inside.T, levels=[0.5], colors=[ZONE_EDGE], linewidths=0.8)


def plan_figure(plan: Plan, bounds: np.ndarray, zone: Zone | None = None) -> Figure:
    """The figure: q(t) and τ(t) over the dense samples, and (with two joints or more) the path on
    the (qᵢ, qⱼ) map with the zone (exact membership, other joints at their mean along the path)
    shaded; ``bounds`` (n, 2)."""
    mapped = plan.path.shape[1] >= 2
    figure = Figure(figsize=(15 if mapped else 10, 4.5), layout="constrained")
    ax_q, ax_tau, *ax_map = figure.subplots(1, 3 if mapped else 2)
    d = plan.dense
    for j, name in enumerate(plan.joint_names):
        ax_q.plot(d.t, d.q[:, j], label=name)
        ax_tau.plot(d.t, d.tau[:, j], label=name)
    ax_tau.plot(plan.time_law.t, plan.time_law.tau, ".", color="0.3", markersize=2)
    ax_q.set(xlabel="t (s)", ylabel="q (rad or m)", title="joint motion")
    ax_tau.set(xlabel="t (s)", ylabel="τ (N·m or N)", title="efforts (dots: NLP's collocation points)")
    for axis in (ax_q, ax_tau):
        axis.legend(fontsize=8)
        axis.grid(alpha=0.3)
    if mapped:
        _draw_map(ax_map[0], plan, bounds, zone)
    figure.suptitle(f"{plan.robot_name}: {plan.mode} / {plan.objective}, T = {plan.duration_s:.3g} s, "
                    f"J = {plan.objective_value:.4g}, energy {plan.energy_J:.4g} J")
    return figure


def _draw_map(ax: Axes, plan: Plan, bounds: np.ndarray, zone: Zone | None) -> None:
    """The path on the (qᵢ, qⱼ) map of :func:`map_joints`, over the zone when there is one."""
    i, j = map_joints(zone, plan.path)
    if zone is not None:
        shade_zone(ax, zone, bounds, i, j, plan.path.mean(axis=0))
    ax.plot(plan.path[:, i], plan.path[:, j], color="C3", label=f"{plan.mode} path")
    ax.plot(*plan.start[[i, j]], "o", color="k", label="start")
    ax.plot(*plan.goal[[i, j]], "s", color="k", label="goal")
    ax.set(xlim=bounds[i], ylim=bounds[j], xlabel=plan.joint_names[i], ylabel=plan.joint_names[j],
           title="path over the zone (green)" if zone is not None else "path")
    ax.legend(fontsize=8, loc="upper right")
