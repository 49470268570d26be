"""Reproduce the figures of Krakhmalev & Petreshin (2014) for the RPR arm (Figs. 2–13) as PNGs.

    python scripts/examples/reproduce_paper.py [--out DIR] [--alpha A] [--grid N]

Shows the first stage of the pipeline, the zone analysis: load the paper's arm, find the extrema
of the nonzero elements of its M, S, K, and mark the zone where their moduli are near their
minima. Prints the extrema table and the zone's fraction of the workspace for each way of
combining the elements at level α (default: zonetraj's default α), then writes the paper's
figures DIR/fig02_m11.png … DIR/fig13_zone.png (default DIR: paper_figures). About 10 s.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from zonetraj import analyze, load_robot, save_png
from zonetraj.zones import COMBINATIONS, DEFAULT_ALPHA, DEFAULT_GRID, ZoneOptions
from zonetraj.zones.plots import extremal_lines_figure, projection_figure, surface_figure, zone_figure

SURFACES = ["m11", "m23", "s21", "s23", "s31", "k11"]  # Figs. 2–7: one element each
PROJECTIONS = [("m11", 1), ("m11", 2), ("s31", 1), ("s31", 2)]  # Figs. 8–11: (element, joint index)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("paper_figures"), help="folder for the figures")
    parser.add_argument("--alpha", type=float, default=DEFAULT_ALPHA, help="the zone's level α in (0, 1]")
    parser.add_argument("--grid", type=int, default=201,
                        help=f"grid points per zone joint (analyze's own default: {DEFAULT_GRID})")
    args = parser.parse_args(argv)

    # 1. The paper's arm (rotary, prismatic, rotary), built in as "rpr3".
    robot = load_robot("rpr3")

    # 2. The analysis: each nonzero element's extrema and the extrema of its modulus over the
    #    joint box, and the zone (by default the union of the elements' near-minimum regions).
    analysis = analyze(robot, ZoneOptions(alpha=args.alpha, grid=args.grid))
    print(analysis.summary())

    # 3. The other combinations may leave no point at this α, and analyze refuses an empty zone:
    #    build each at α = 1 (never empty), then score the grid's configurations (the joints the
    #    zone does not depend on mid-range) and count those with score ≤ α.
    print(f"\nzone fractions at alpha = {args.alpha:g} (grid {args.grid}×{args.grid} over q2, q3):")
    for combine in COMBINATIONS:
        zone = analyze(robot, ZoneOptions(alpha=1.0, combine=combine, grid=args.grid)).zone
        q = np.tile(robot.bounds.mean(axis=1), (zone.grid.mask.size, 1))
        q[:, zone.joints] = zone.grid.points()
        score = zone.score(q)
        fraction = float((score <= args.alpha).mean())
        note = "" if fraction else f"  (empty: smallest combined normalized modulus {score.min():.3f})"
        print(f"  {combine:<13}{100 * fraction:6.2f}%{note}")

    # 4. The figures, drawn from the analysis alone; save_png writes each atomically.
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
    for name, figure in figures.items():
        save_png(figure, args.out / name)
    print(f"\nwrote {len(figures)} figures to {args.out}/", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
