"""Argument parsing shared by the subcommands."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from zonetraj.errors import InputError
from zonetraj.model import Robot
from zonetraj.planning import TranscriptionOptions


def parse_vector(text: str, what: str) -> np.ndarray:
    """'0.1,0.2,0.3' → array; InputError naming ``what`` if it is not a list of finite numbers."""
    try:
        values = np.array([float(v) for v in text.replace(" ", "").split(",") if v != ""])
    except ValueError:
        raise InputError(f"{what} {text!r} is not a comma-separated list of numbers (e.g. 0.1,0.2,0.3)") from None
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise InputError(f"{what} {text!r} must be finite numbers separated by commas")
    return values


def parse_configuration(text: str, robot: Robot, what: str = "configuration") -> np.ndarray:
    """A configuration of ``robot`` from 'q1,…,qn', checked for length (not for range)."""
    q = parse_vector(text, what)
    if q.size != robot.n:
        raise InputError(f"{what} has {q.size} values but {robot.name} has {robot.n} joints "
                         f"({', '.join(robot.joint_names)})")
    return q


def positive_float(text: str) -> float:
    """argparse type: a positive finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text} must be a positive number")
    return value


def add_ruckig_tolerance(parser: argparse.ArgumentParser) -> None:
    """--ruckig-tolerance: how far (rad or m) a Ruckig law may deviate from the planned path."""
    from zonetraj.laws import DEFAULT_DEVIATION_TOLERANCE

    parser.add_argument("--ruckig-tolerance", type=positive_float, default=DEFAULT_DEVIATION_TOLERANCE,
                        help="largest deviation of a ruckig law from the path, rad or m (default "
                             f"{DEFAULT_DEVIATION_TOLERANCE:g}; paths with sharp turns need more, e.g. 0.01)")


def add_transcription(parser: argparse.ArgumentParser) -> None:
    """--representation and --intervals: the planner's motion (TranscriptionOptions)."""
    from zonetraj.planning import REPRESENTATIONS

    parser.add_argument("--representation", choices=REPRESENTATIONS, default="bspline",
                        help="the planner's motion: bspline (default) or hermite_simpson")
    parser.add_argument("--intervals", type=int,
                        help="the motion's intervals: B-spline knot spans (default 80) or "
                             "Hermite-Simpson intervals N (default 50)")


def transcription_of(args: argparse.Namespace) -> TranscriptionOptions:
    """The TranscriptionOptions of --representation and --intervals."""
    return TranscriptionOptions(representation=args.representation, intervals=args.intervals)


def add_law_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL, law.csv and --meta: a motion law file and the arm it is for."""
    parser.add_argument("model", help="MJCF file or built-in name (rpr3)")
    parser.add_argument("law", type=Path, help="the law's CSV (t,q1..qn,qd1..qdn,qdd1..qddn,tau1..taun)")
    parser.add_argument("--meta", type=Path, help="its JSON sidecar (default: the CSV's name with .json)")
