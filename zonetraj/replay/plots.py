"""The figure of a replay: the law and MuJoCo's q(t) and τ(t), and their difference."""

from __future__ import annotations

import matplotlib
from matplotlib.figure import Figure

from zonetraj.replay.results import InverseReplay, ReplaySeries, TrackReplay


def replay_figure(result: ReplaySeries) -> Figure:
    """q(t) and τ(t) of the law (dashed) and of MuJoCo (solid), one colour per joint, and below
    them the difference that judges the replay: τ_MuJoCo − τ_law for an inverse replay, the
    tracking error q_law − q for a track replay (with the effort limits dashed in the τ panel)."""
    inverse = isinstance(result, InverseReplay)
    what = f"mj_step, {result.controller}" if isinstance(result, TrackReplay) else "mj_inverse"
    error, error_label = ((result.tau - result.tau_ref, "τ_MuJoCo − τ_law") if inverse
                          else (result.q_ref - result.q, "q_law − q"))
    panels = [("q", result.q_ref, result.q, "q"), ("τ", result.tau_ref, result.tau, "tau"),
              (error_label, None, error, "tau" if inverse else "q")]
    fig = Figure(figsize=(9, 8))
    axes = fig.subplots(len(panels), 1, sharex=True)
    colours = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (label, reference, replayed, quantity) in zip(axes, panels):
        for j, name in enumerate(result.joint_names):
            colour = colours[j % len(colours)]
            ax.plot(result.t, replayed[:, j], color=colour, lw=1.2, label=f"{name} [{result.unit(j, quantity)}]")
            if reference is not None:
                ax.plot(result.t, reference[:, j], color=colour, lw=1.0, ls="--", alpha=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=len(result.joint_names))
    for j, limit in enumerate(result.effort_limits):
        if not inverse and limit < float("inf"):
            for sign in (-1, 1):
                axes[1].axhline(sign * limit, color=colours[j % len(colours)], lw=0.6, ls=":", alpha=0.7)
    axes[0].set_title(f"{result.law_method} law replayed in MuJoCo ({what}): law dashed, MuJoCo solid")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return fig
