"""``zonetraj info MODEL [--q Q]``: the arm's summary and its M, S, K, G at a configuration."""

from __future__ import annotations

import argparse

import numpy as np

from zonetraj.cli.args import add_model, parse_configuration, robot_of
from zonetraj.model import Robot


def configure(parser: argparse.ArgumentParser) -> None:
    """The arguments of this command."""
    add_model(parser, default='rpr3')
    parser.add_argument("--q", help="configuration q1,…,qn (default: the middle of the joint ranges)")
    parser.set_defaults(handler=handle)


def describe(robot: Robot, q: np.ndarray) -> str:
    """The summary plus M, S, K, G at q, as text."""
    dyn = robot.dynamics
    mass, centrifugal, coriolis, gravity = dyn.matrices(q)
    pairs = ", ".join(f"({j + 1},{l + 1})" for j, l in dyn.pairs)
    with np.printoptions(precision=5, suppress=True, linewidth=120):
        return "\n".join([
            robot.summary(),
            f"\nat q = {q}",
            f"M(q) (n×n):\n{mass}",
            f"S(q) (n×n, multiplies q̇²):\n{centrifugal}",
            f"K(q) (n×{len(dyn.pairs)}, columns {pairs}; multiplies 2 q̇ᵢq̇ⱼ):\n{coriolis}",
            f"G(q) (holds the arm against gravity):\n{gravity}",
        ])


def handle(args: argparse.Namespace) -> int:
    robot = robot_of(args)
    q = parse_configuration(args.q, robot, "--q", within_range=False) if args.q else robot.bounds.mean(axis=1)
    print(describe(robot, q))
    return 0
