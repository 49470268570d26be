"""Argument parsing shared by the subcommands: argparse types that refuse bad values while
parsing (before any work), the vectors of joint values, and the parser whose errors are one line.

This module imports no pipeline stage at module level, so ``zonetraj --help`` stays fast.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

import numpy as np

from zonetraj._core.checks import MAX_DURATION_S
from zonetraj.errors import InputError

if TYPE_CHECKING:
    from zonetraj.model import Limits, Robot
    from zonetraj.planning import SolverOptions, TranscriptionOptions

# A value that starts like a negative number ("-0.5,0", "-1e-3"): argparse would take it for an
# option unless it is joined to the option before it.
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d)")


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are InputErrors, printed as one line by ``main`` (argparse's
    own prints the usage, several lines)."""

    def error(self, message: str) -> NoReturn:
        raise InputError(f"{self.prog}: {message} (see `{self.prog} --help`)")


def join_negative_values(argv: list[str]) -> list[str]:
    """``argv`` with every value that starts like a negative number joined to the option before
    it (``--start -0.5,0`` → ``--start=-0.5,0``), so argparse reads it as that option's value."""
    joined: list[str] = []
    for arg in argv:
        previous = joined[-1] if joined else ""
        if (_NEGATIVE_VALUE.match(arg) and previous.startswith("--") and "=" not in previous
                and previous != "--"):
            joined[-1] = f"{previous}={arg}"
        else:
            joined.append(arg)
    return joined


def parse_vector(text: str, what: str) -> np.ndarray:
    """'0.1,0.2,0.3' → array (k,); InputError naming ``what`` if it is not a list of finite numbers."""
    try:
        values = np.array([float(v) for v in text.replace(" ", "").split(",") if v != ""])
    except ValueError:
        raise InputError(f"{what} {text!r} is not a comma-separated list of numbers (e.g. 0.1,0.2,0.3)") from None
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise InputError(f"{what} {text!r} must be finite numbers separated by commas")
    return values


def parse_configuration(text: str, robot: Robot, what: str = "configuration", *,
                        within_range: bool = True) -> np.ndarray:
    """A configuration (n,) of ``robot`` from 'q1,…,qn' (rad or m), checked for length and, with
    ``within_range``, for the joint ranges."""
    q = parse_vector(text, what)
    if q.size != robot.n:
        raise InputError(f"{what} has {q.size} values but {robot.name} has {robot.n} joints "
                         f"({', '.join(robot.joint_names)})")
    if within_range:
        outside = [f"{name} = {v:g} not in [{lo:g}, {hi:g}]"
                   for name, v, (lo, hi) in zip(robot.joint_names, q, robot.bounds) if not lo <= v <= hi]
        if outside:
            raise InputError(f"{what} is outside the joint box: {'; '.join(outside)}; give values within the ranges "
                             f"(`zonetraj info {robot.name}` lists them)")
    return q


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not np.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number")
    return value


def finite_float(text: str) -> float:
    """argparse type: a finite number."""
    return _number(text)


def positive_float(text: str) -> float:
    """argparse type: a positive finite number."""
    value = _number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text} must be a positive number")
    return value


def duration(text: str) -> float:
    """argparse type: a duration in s, positive and at most MAX_DURATION_S."""
    value = positive_float(text)
    if value > MAX_DURATION_S:
        raise argparse.ArgumentTypeError(f"{text} s is longer than {MAX_DURATION_S:g} s: give a shorter duration")
    return value


def integer_from(minimum: int):
    """argparse type: an integer ≥ ``minimum``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text} must be an integer ≥ {minimum}")
        return value
    parse.__name__ = f"integer ≥ {minimum}"
    return parse


def controls_list(text: str) -> tuple[str, ...]:
    """argparse type: a list of control regions (:func:`zonetraj.zones.controls.parse_controls`)."""
    from zonetraj.zones.controls import parse_controls  # the zone package only when the option is given

    try:
        return parse_controls(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


controls_list.__name__ = "control list"


def add_ruckig_tolerance(parser: argparse.ArgumentParser) -> None:
    """--ruckig-tolerance: how far (rad or m) a Ruckig law may deviate from the planned path."""
    from zonetraj.laws import DEFAULT_DEVIATION_TOLERANCE

    parser.add_argument("--ruckig-tolerance", type=positive_float, default=DEFAULT_DEVIATION_TOLERANCE,
                        help="largest deviation of a ruckig law from the path, rad or m (default "
                             f"{DEFAULT_DEVIATION_TOLERANCE:g}; paths with sharp turns need more, e.g. 0.01)")


def starts(text: str) -> tuple[str, ...]:
    """A comma-separated list of the B-spline's starts (``direct``, ``coarse``)."""
    from zonetraj.planning import STARTS

    chosen = tuple(part.strip() for part in text.split(","))
    unknown = [part for part in chosen if part not in STARTS]
    if unknown or not chosen:
        raise argparse.ArgumentTypeError(f"unknown start {unknown[0] if unknown else text!r}: give "
                                         f"{' or '.join(STARTS)}, or both comma-separated")
    return tuple(dict.fromkeys(chosen))


def add_solve_caps(parser: argparse.ArgumentParser) -> None:
    """--max-iterations, --max-cpu-time (the caps of one IPOPT solve) and --starts (SolverOptions)."""
    from zonetraj.planning import SolverOptions

    parser.add_argument("--max-iterations", type=integer_from(1), default=SolverOptions.max_iterations, metavar="N",
                        help=f"iteration cap of one IPOPT solve (default {SolverOptions.max_iterations}; a plan runs "
                             "up to three, and a few polish re-solves)")
    parser.add_argument("--max-cpu-time", type=positive_float, default=SolverOptions.max_cpu_time_s,
                        metavar="SECONDS", help="CPU-time cap of one IPOPT solve, s, a safety net (default "
                                                f"{SolverOptions.max_cpu_time_s:g})")
    parser.add_argument("--starts", type=starts, default=SolverOptions.starts, metavar="LIST",
                        help="the B-spline's starts from the straight line, the lower energy kept: direct (default) "
                             "or direct,coarse (about twice the time; docs/planning.md, \"Two starts\")")


def solver_options(args: argparse.Namespace) -> SolverOptions:
    """The SolverOptions of :func:`add_solve_caps`'s flags."""
    from zonetraj.planning import SolverOptions

    return SolverOptions(max_iterations=args.max_iterations, max_cpu_time_s=args.max_cpu_time, starts=args.starts)


def add_transcription(parser: argparse.ArgumentParser) -> None:
    """--representation and --intervals: the planner's motion (TranscriptionOptions)."""
    from zonetraj.planning import REPRESENTATIONS

    parser.add_argument("--representation", choices=REPRESENTATIONS, default="bspline",
                        help="the planner's motion: bspline (default) or hermite_simpson")
    parser.add_argument("--intervals", type=integer_from(2),
                        help="the motion's intervals: B-spline knot spans (default 80) or "
                             "Hermite-Simpson intervals N (default 50)")


def transcription_of(args: argparse.Namespace) -> TranscriptionOptions:
    """The TranscriptionOptions of --representation and --intervals."""
    from zonetraj.planning import TranscriptionOptions

    return TranscriptionOptions(representation=args.representation, intervals=args.intervals)


def parse_lock(text: str) -> dict[str, float | None]:
    """argparse type: 'j1,j2=0.5' → {"j1": None, "j2": 0.5} (values in rad or m; None: the default)."""
    lock: dict[str, float | None] = {}
    for item in filter(None, text.replace(" ", "").split(",")):
        name, _, value = item.partition("=")
        if not name:
            raise argparse.ArgumentTypeError(f"{item!r} has no joint name: give JOINT or JOINT=VALUE")
        if name in lock:
            raise argparse.ArgumentTypeError(f"{name} is given twice: give each joint once")
        lock[name] = _number(value) if value else None
    if not lock:
        raise argparse.ArgumentTypeError("give JOINT[=VALUE],… (e.g. finger1,finger2=0.02)")
    return lock


def parse_chain(text: str) -> tuple[str, str]:
    """argparse type: 'base:tip' → ("base", "tip"), two body names."""
    base, _, tip = text.partition(":")
    if not base or not tip:
        raise argparse.ArgumentTypeError(f"{text!r} is not BASE:TIP (two body names, e.g. link0:link7)")
    return base, tip


LIMIT_KINDS = ("velocity", "acceleration", "effort")


def add_limits(parser: argparse.ArgumentParser, what: str) -> None:
    """--velocity-limit, --acceleration-limit and --effort-limit: limits replacing the model's
    (``what``: what they are for, in the help)."""
    for kind in LIMIT_KINDS:
        parser.add_argument(f"--{kind}-limit", help=f"{kind} limit {what}, one value or one per joint (default: the "
                                                    "model's)")


def limits_of(args: argparse.Namespace, robot: Robot) -> Limits:
    """The robot's limits (:meth:`Limits.for_robot`) with those of --velocity-limit,
    --acceleration-limit and --effort-limit in their place."""
    from zonetraj.model import Limits

    values = {}
    for kind in LIMIT_KINDS:
        text = getattr(args, f"{kind}_limit")
        if text is not None:
            vector = parse_vector(text, f"--{kind}-limit")
            if vector.size not in (1, robot.n):
                raise InputError(f"--{kind}-limit needs 1 or {robot.n} values, got {vector.size}")
            if (vector <= 0).any():
                raise InputError(f"--{kind}-limit {text} must be positive (inf: unlimited)")
            values[kind] = vector
    return Limits.for_robot(robot, **values)


def add_model(parser: argparse.ArgumentParser, *, default: str | None = None) -> None:
    """MODEL (an MJCF or URDF file, a built-in name or a named real arm), --lock and --chain."""
    names = "rpr3, planar2r, skew5, chain7; with zonetraj[arms]: panda, ur5, ur10, xarm7, kinova"
    if default is None:
        parser.add_argument("model", help=f"MJCF or URDF file, or a model name ({names})")
    else:
        parser.add_argument("model", nargs="?", default=default,
                            help=f"MJCF or URDF file, or a model name ({names}; default: {default})")
    parser.add_argument("--lock", type=parse_lock, metavar="JOINT[=VALUE],…",
                        help="freeze these joints into the chain, at VALUE (rad or m; default 0, or the middle of "
                             "the range when 0 is outside it); a named arm's gripper is locked already")
    parser.add_argument("--chain", type=parse_chain, metavar="BASE:TIP",
                        help="move only the joints between bodies BASE and TIP; lock every other joint at its default")


def robot_of(args: argparse.Namespace) -> Robot:
    """The Robot of MODEL, --lock and --chain."""
    from zonetraj.model import load_robot

    return load_robot(args.model, lock=args.lock, chain=args.chain)


def add_law_arguments(parser: argparse.ArgumentParser) -> None:
    """MODEL (with --lock, --chain), law.csv and --meta: a motion law file and the arm it is for."""
    add_model(parser)
    parser.add_argument("law", type=Path, help="the law's CSV (t,q_<joint>…,qd_<joint>…,qdd_<joint>…,tau_<joint>…)")
    parser.add_argument("--meta", type=Path, help="its JSON sidecar (default: the CSV's name with .json)")
