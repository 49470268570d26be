"""The figure of a motion law: q, q̇, q̈ and τ against t, with the joint ranges and limits drawn."""

from __future__ import annotations

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from zonetraj.laws.law import MotionLaw
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot


def law_figure(law: MotionLaw, robot: Robot, limits: Limits | None = None) -> Figure:
    """The figure of ``law`` (limits: default the law's own).

    Each joint has one colour; its joint range (q panel) and its velocity, acceleration and
    effort limits (±, dashed) are drawn in the same colour.
    """
    limits = limits if limits is not None else law.limits
    units = ["rad" if t == "hinge" else "m" for t in robot.joint_types]
    panels = [("q", law.q, None, ""), ("q̇", law.qd, "velocity", "/s"), ("q̈", law.qdd, "acceleration", "/s²"),
              ("τ", law.tau, "effort", "")]
    fig = Figure(figsize=(9, 10))
    axes = fig.subplots(len(panels), 1, sharex=True)
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (symbol, values, limit_name, suffix) in zip(axes, panels):
        for j in range(law.n):
            colour = colours[j % len(colours)]
            unit = ("N·m" if units[j] == "rad" else "N") if symbol == "τ" else units[j] + suffix
            ax.plot(law.t, values[:, j], color=colour, lw=1.2, label=f"{robot.joint_names[j]} [{unit}]")
            bound = robot.bounds[j] if limit_name is None else (
                None if limits is None else np.array([-1, 1]) * getattr(limits, limit_name)[j])
            if bound is not None and np.all(np.isfinite(bound)):
                for b in bound:
                    ax.axhline(b, color=colour, lw=0.8, ls="--", alpha=0.7)
        ax.set_ylabel(symbol)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=law.n)
    axes[0].set_title(f"{law.method} motion law, {law.duration_s:.3f} s, {law.t.size} samples "
                      f"(dashed: joint ranges / ± limits)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return fig
