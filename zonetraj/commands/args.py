"""Argument parsing shared by the subcommands."""

from __future__ import annotations

import numpy as np

from zonetraj.errors import InputError
from zonetraj.robot import Robot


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
