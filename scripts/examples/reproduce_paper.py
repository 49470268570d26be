"""Reproduce the figures of Krakhmalev & Petreshin (2014) for the RPR arm (Figs. 2–13) as PNGs.

    python scripts/examples/reproduce_paper.py [--out DIR] [--alpha A]

Prints the extrema table of the nonzero elements and the zone's fraction of the workspace for
each combination at the given α (default: zonetraj's default α), then writes DIR/fig02_m11.png …
DIR/fig13_zone.png (default DIR: paper_figures).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from zonetraj._core.files import save_png
from zonetraj.model import load_robot
from zonetraj.zones import COMBINATIONS, DEFAULT_ALPHA, analyze
from zonetraj.zones.plots import extremal_lines_figure, projection_figure, surface_figure, zone_figure

SURFACES = ["m11", "m23", "s21", "s23", "s31", "k11"]  # Figs. 2–7
PROJECTIONS = [("m11", 1), ("m11", 2), ("s31", 1), ("s31", 2)]  # Figs. 8–11: (element, joint index)


def combination_fractions(robot, alpha: float, grid: int) -> dict[str, float]:
    """Fraction of the workspace inside the zone for each combination at alpha (0 when empty)."""
    fractions = {}
    for combine in COMBINATIONS:
        zone = analyze(robot, alpha=1.0, combine=combine, grid=grid).zone  # α = 1: never empty
        q = np.tile(robot.bounds.mean(axis=1), (zone.grid.mask.size, 1))
        q[:, zone.joints] = zone.grid.points()
        score = zone.score(q)
        fractions[combine] = (float((score <= alpha).mean()), float(score.min()))
    return fractions


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("paper_figures"))
    parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA)
    parser.add_argument("--grid", type=int, default=201)
    args = parser.parse_args(argv)
    robot = load_robot("rpr3")
    analysis = analyze(robot, alpha=args.alpha, grid=args.grid)
    print(analysis.summary())
    print(f"\nzone fractions at alpha = {args.alpha:g} (grid {args.grid}×{args.grid} over q2, q3):")
    for combine, (fraction, smallest) in combination_fractions(robot, args.alpha, args.grid).items():
        note = "" if fraction else f"  (empty: smallest combined normalized modulus {smallest:.3f})"
        print(f"  {combine:<13}{100 * fraction:6.2f}%{note}")
    figures = {}
    for number, name in enumerate(SURFACES, start=2):
        figures[f"fig{number:02d}_{name}.png"] = surface_figure(analysis, name, title=f"Fig. {number}: {name}(q2, q3)")
    for number, (name, joint) in enumerate(PROJECTIONS, start=8):
        joint_name = robot.joint_names[joint]
        figures[f"fig{number:02d}_{name}_{joint_name}.png"] = projection_figure(
            analysis, name, joint, title=f"Fig. {number}: projection of {name} onto ({name}, {joint_name})")
    figures["fig12_extremal_lines.png"] = extremal_lines_figure(
        analysis, title="Fig. 12: extremal lines (max |e| dashed, min |e| solid)")
    figures["fig13_zone.png"] = zone_figure(
        analysis, title=f"Fig. 13: zone, union of the elements' near-minimum regions "
                        f"(α = {args.alpha:g}, {100 * analysis.zone.fraction:.1f}%)")
    written = [save_png(figure, args.out / name) for name, figure in figures.items()]
    print(f"\nwrote {len(written)} figures to {args.out}/", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
