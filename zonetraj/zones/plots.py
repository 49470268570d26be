"""Figures of a zone analysis (matplotlib): element surfaces and projections, the extremal
lines and the zone — the paper's Figs. 2–13 for rpr3 — drawn from a :class:`ZoneAnalysis` alone
(so they can be redrawn from a loaded zone.json). Each function returns the ``Figure``;
``zonetraj.save_png`` writes it."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import LinearSegmentedColormap, ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from zonetraj.errors import InputError
from zonetraj.zones.results import ZoneAnalysis
from zonetraj.zones.zone import ZoneGrid

_GRID = 121  # points per axis of the surfaces and maps
# The zone's colour in every figure (zone.png, plan.png, the study's figures): a pale green fill
# and a darker edge. The motions' colours (zonetraj.study.plots.MODE_COLOURS) avoid green.
ZONE_COLOUR = "#b7dfb0"
ZONE_EDGE = "#4a8a44"


def zone_patch(label: str = "zone") -> Patch:
    """The zone's legend entry."""
    return Patch(facecolor=ZONE_COLOUR, edgecolor=ZONE_EDGE, label=label)


def _label(analysis: ZoneAnalysis, joint: int) -> str:
    info = analysis.joints[joint]
    return f"{info['name']} ({'m' if info['type'] == 'slide' else 'rad'})"


def _plane(analysis: ZoneAnalysis, joints: tuple[int, int], points: int = _GRID):
    """Axes and full configurations (points², n) over two joints, the others mid-range."""
    ranges = np.array([j["range"] for j in analysis.joints], dtype=float)
    axes = [np.linspace(ranges[j, 0], ranges[j, 1], points) for j in joints]
    mesh = np.meshgrid(*axes, indexing="ij")
    q = np.tile(ranges.mean(axis=1), (mesh[0].size, 1))
    for j, m in zip(joints, mesh):
        q[:, j] = m.ravel()
    return axes, q


def _term_index(analysis: ZoneAnalysis, name: str) -> int:
    names = [t.name for t in analysis.zone.terms]
    if name not in names:
        raise InputError(f"{name!r} is constant or not an element: use one of the varying elements {', '.join(names)}")
    return names.index(name)


def _plane_joints(analysis: ZoneAnalysis) -> tuple[int, int]:
    joints = analysis.zone.joints
    if len(joints) != 2:
        raise InputError(f"plane figures need a zone over two joints, this one has {len(joints)}: draw "
                         "its extremal lines instead (extremal_lines_figure)")
    return joints[0], joints[1]


def surface_figure(analysis: ZoneAnalysis, name: str, title: str = "") -> Figure:
    """3-D surface of element ``name`` over the zone's two joints (Figs. 2–7)."""
    j0, j1 = _plane_joints(analysis)
    (a0, a1), q = _plane(analysis, (j0, j1))
    values = analysis.zone.element_values(q)[:, _term_index(analysis, name)].reshape(len(a0), len(a1))
    report = analysis.element(name)
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(projection="3d")
    x0, x1 = np.meshgrid(a0, a1, indexing="ij")
    ax.plot_surface(x0, x1, values, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel(_label(analysis, j0))
    ax.set_ylabel(_label(analysis, j1))
    ax.set_zlabel(f"{name} ({report.unit})")
    ax.set_title(title or f"{name}({analysis.joints[j0]['name']}, {analysis.joints[j1]['name']})")
    return fig


def projection_figure(analysis: ZoneAnalysis, name: str, joint: int, title: str = "") -> Figure:
    """Element ``name`` against one joint, one curve per value of the other (Figs. 8–11): the
    surface seen along the other joint's axis."""
    j0, j1 = _plane_joints(analysis)
    other = j1 if joint == j0 else j0
    (a0, a1), q = _plane(analysis, (joint, other), points=_GRID)
    values = analysis.zone.element_values(q)[:, _term_index(analysis, name)].reshape(len(a0), len(a1))
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.subplots()
    colors = matplotlib.colormaps["viridis"](np.linspace(0, 1, 13))
    for c, k in zip(colors, np.linspace(0, len(a1) - 1, 13).astype(int)):
        ax.plot(a0, values[:, k], color=c, lw=1)
    mappable = ScalarMappable(cmap="viridis", norm=Normalize(a1[0], a1[-1]))
    fig.colorbar(mappable, ax=ax, label=_label(analysis, other))
    ax.set_xlabel(_label(analysis, joint))
    ax.set_ylabel(f"{name} ({analysis.element(name).unit})")
    ax.set_title(title or f"projection of {name} onto ({name}, {analysis.joints[joint]['name']})")
    ax.grid(alpha=0.3)
    return fig


def _draw_points(ax, points: np.ndarray, j0: int, j1: int, ranges: np.ndarray, style: dict) -> None:
    """Points (k, n) of an extremal set in the (j0, j1) plane: NaN in one coordinate (any value)
    makes a line across the plane, NaN in both the whole plane (not drawn)."""
    for p in points:
        x, y = p[j0], p[j1]
        if np.isnan(x) and not np.isnan(y):
            ax.plot(ranges[j0], [y, y], **style)
        elif np.isnan(y) and not np.isnan(x):
            ax.plot([x, x], ranges[j1], **style)
        elif not (np.isnan(x) or np.isnan(y)):
            ax.plot([x], [y], marker="o" if style["ls"] == "-" else "s", ms=4 + style["lw"], linestyle="none",
                    markerfacecolor="none" if style["ls"] == "--" else style["color"], color=style["color"])


def extremal_lines_figure(analysis: ZoneAnalysis, title: str = "") -> Figure:
    """Where each element's modulus is extremal in the zone's plane (Fig. 12): maxima of |e|
    dashed, minima solid (zero level sets as contours), points as dots."""
    j0, j1 = _plane_joints(analysis)
    (a0, a1), q = _plane(analysis, (j0, j1))
    values = analysis.zone.element_values(q)
    ranges = np.array([j["range"] for j in analysis.joints], dtype=float)
    fig = Figure(figsize=(7.2, 5.4))
    ax = fig.subplots()
    colors = matplotlib.colormaps["tab10"](np.arange(len(analysis.zone.terms)) % 10)
    m = len(analysis.zone.terms)
    for k, (term, color) in enumerate(zip(analysis.zone.terms, colors)):
        report = analysis.element(term.name)
        width = 1.0 + 0.6 * (m - k)  # later elements thinner, so coinciding lines stay visible
        if report.abs_min_on_zero_set:
            field = values[:, k].reshape(len(a0), len(a1))
            ax.contour(a0, a1, field.T, levels=[0.0], colors=[color], linestyles="solid", linewidths=width)
        else:
            _draw_points(ax, report.abs_argmin_points, j0, j1, ranges, {"color": color, "ls": "-", "lw": width})
        _draw_points(ax, report.abs_argmax_points, j0, j1, ranges, {"color": color, "ls": "--", "lw": width})
        ax.plot([], [], color=color, label=term.name)
    ax.plot([], [], color="k", ls="-", marker="o", label="min |e| (line, point)")
    ax.plot([], [], color="k", ls="--", marker="s", markerfacecolor="none", label="max |e| (line, point)")
    ax.set_xlim(ranges[j0])
    ax.set_ylim(ranges[j1])
    ax.set_xlabel(_label(analysis, j0))
    ax.set_ylabel(_label(analysis, j1))
    ax.set_title(title or "extremal lines of the moduli of the nonzero elements")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=9)
    return fig


def zone_figure(analysis: ZoneAnalysis, title: str = "") -> Figure:
    """The zone on its grid (Fig. 13) with each element's near-minimum region outlined; for a
    zone over more than two joints, the fraction inside projected onto pairs of joints."""
    zone = analysis.zone
    if len(zone.joints) == 1:
        return _line_zone_figure(analysis, title)
    if len(zone.joints) != 2 or zone.grid is None:
        return _projected_zone_figure(analysis, title)
    j0, j1 = zone.joints
    a0, a1 = zone.grid.axes  # the stored mask, as the fraction was measured on it
    q = np.tile(np.array([j["range"] for j in analysis.joints], dtype=float).mean(axis=1), (zone.grid.mask.size, 1))
    q[:, zone.joints] = zone.grid.points()
    normalized = zone.normalized(q)
    inside = zone.grid.mask
    fig = Figure(figsize=(7.2, 5.4))
    ax = fig.subplots()
    ax.pcolormesh(a0, a1, inside.T, cmap=ListedColormap(["white", ZONE_COLOUR]), vmin=0, vmax=1, shading="auto")
    colors = [c for k, c in enumerate(matplotlib.color_sequences["tab10"]) if k != 2]  # no green: the zone's
    for k, (term, color) in enumerate(zip(zone.terms, colors * len(zone.terms))):
        field = normalized[:, k].reshape(len(a0), len(a1))
        if field.min() <= zone.alpha <= field.max():
            ax.contour(a0, a1, field.T, levels=[zone.alpha], colors=[color], linewidths=1)
        ax.plot([], [], color=color, label=f"{term.name}: n = {zone.alpha:g}")
    ax.set_xlabel(_label(analysis, j0))
    ax.set_ylabel(_label(analysis, j1))
    ax.set_title(title or f"zone ({zone.combine}, α = {zone.alpha:g}): {100 * zone.fraction:.1f}% of the workspace")
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], zone_patch()], loc="center left",
              bbox_to_anchor=(1.01, 0.5), fontsize=9)
    return fig


def _line_zone_figure(analysis: ZoneAnalysis, title: str) -> Figure:
    """A zone over one joint: each element's normalized modulus against it, the level α and the
    zone shaded."""
    zone = analysis.zone
    joint = zone.joints[0]
    ranges = np.array([j["range"] for j in analysis.joints], dtype=float)
    axis = np.linspace(ranges[joint, 0], ranges[joint, 1], 4 * _GRID)
    q = np.tile(ranges.mean(axis=1), (len(axis), 1))
    q[:, joint] = axis
    fig = Figure(figsize=(7.2, 4.4))
    ax = fig.subplots()
    ax.fill_between(axis, 0, 1, where=zone.contains(q), color=ZONE_COLOUR, label="zone", step="mid")
    for term, values in zip(zone.terms, zone.normalized(q).T):
        ax.plot(axis, values, lw=1.5, label=f"{term.name}")
    ax.axhline(zone.alpha, color="k", ls="--", lw=1, label=f"α = {zone.alpha:g}")
    ax.set_xlim(ranges[joint])
    ax.set_ylim(0, 1)
    ax.set_xlabel(_label(analysis, joint))
    ax.set_ylabel("normalized modulus n_e (1)")
    ax.set_title(title or f"zone ({zone.combine}, α = {zone.alpha:g}): {100 * zone.fraction:.1f}% of the workspace")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=9)
    return fig


# White (none of the other joints' box inside) to the zone's edge colour (all of it).
_ZONE_SHARE = LinearSegmentedColormap.from_list("zone share", ["white", ZONE_COLOUR, ZONE_EDGE])


def _projected_zone_figure(analysis: ZoneAnalysis, title: str) -> Figure:
    """A zone over three joints or more: for each pair of its joints (the first six pairs), the
    share of the other zone joints' box inside, per cell — a projection, not a slice."""
    zone = analysis.zone
    held = zone.measured_on
    points, inside = (held.points(), held.mask.ravel()) if isinstance(held, ZoneGrid) else (held.points, held.inside)
    every = [(a, b) for a in range(len(zone.joints)) for b in range(a + 1, len(zone.joints))]
    pairs = every[:6]
    columns = min(3, len(pairs))
    rows = -(-len(pairs) // columns)
    fig = Figure(figsize=(4.4 * columns, 3.6 * rows), layout="constrained")
    axes = fig.subplots(rows, columns, squeeze=False)
    for ax in axes.ravel()[len(pairs):]:
        ax.set_visible(False)
    for ax, (a, b) in zip(axes.ravel(), pairs):
        # No more bins than grid values per axis: a bin between two grid values would count none.
        bins = [min(24, np.unique(points[:, k]).size) for k in (a, b)]
        total, ex, ey = np.histogram2d(points[:, a], points[:, b], bins=bins)
        hits, _, _ = np.histogram2d(points[inside, a], points[inside, b], bins=[ex, ey])
        image = ax.pcolormesh(ex, ey, (hits / np.maximum(total, 1)).T, cmap=_ZONE_SHARE, vmin=0, vmax=1)
        ax.set_xlabel(_label(analysis, zone.joints[a]))
        ax.set_ylabel(_label(analysis, zone.joints[b]))
    fig.colorbar(image, ax=axes.ravel().tolist(), label="share of the other zone joints' box inside")
    others = len(zone.joints) - 2
    shown = f"{len(pairs)} pairs" if len(pairs) == len(every) else f"the first {len(pairs)} of {len(every)} pairs"
    fig.suptitle(title or f"zone ({zone.combine}, α = {zone.alpha:g}): {100 * zone.fraction:.1f}% of the workspace\n"
                 f"over {len(zone.joints)} joints, a projection onto {shown} of them (not a slice): each cell "
                 f"shaded by the share inside over the other {others} zone joint{'s' if others > 1 else ''}")
    return fig


def measures_figure(analysis: ZoneAnalysis, title: str = "") -> Figure:
    """Each inertia measure's distribution over the workspace (its percentiles against the share of
    the box), its favourable end marked; InputError when the analysis has no measures."""
    inertia = analysis.measures
    if inertia is None:
        raise InputError("the analysis has no inertia measures: analyze with report_measures=True")
    columns = 3
    rows = -(-len(inertia.measures) // columns)
    fig = Figure(figsize=(4.2 * columns, 3.2 * rows), layout="constrained")
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    for ax in axes[len(inertia.measures):]:
        ax.set_visible(False)
    share = np.arange(101)
    for ax, m in zip(axes, inertia.measures):
        ax.plot(share, m.percentiles, color="C0")
        ax.axhline(m.min if m.better == "low" else m.max, color="C2", ls="--", lw=1, label=f"best ({m.better})")
        ax.set_xlabel("share of the workspace below (%)")
        ax.set_ylabel(f"{m.name} ({m.unit})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title or f"inertia measures over the workspace (tool {inertia.tool})")
    return fig


def analysis_figures(analysis: ZoneAnalysis) -> dict[str, Figure]:
    """The figures of ``zonetraj analyze`` by file name: the zone, the inertia measures (when
    reported), and for a zone of elements over two joints the extremal lines and a surface per
    varying element."""
    figures = {"zone.png": zone_figure(analysis)}
    if analysis.measures is not None:
        figures["measures.png"] = measures_figure(analysis)
    element_names = {e.name for e in analysis.elements}
    if len(analysis.zone.joints) == 2 and all(t.name in element_names for t in analysis.zone.terms):
        figures["extremal_lines.png"] = extremal_lines_figure(analysis)
        figures.update({f"surface_{t.name}.png": surface_figure(analysis, t.name) for t in analysis.zone.terms})
    return figures
