"""Checks of the arguments that go with a robot, for the public functions of every stage: the
robot itself, a file path, a configuration (n finite joint values within the joint box) and
limits of the robot's joint count; each returns the value or raises an InputError naming the
argument."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot


def check_robot(robot: Robot, what: str = "robot") -> Robot:
    """``robot`` itself if it is a Robot, else an InputError naming ``what``."""
    checked: Robot = checks.instance(robot, Robot, what, "load one with zonetraj.load_robot(path_or_name)")
    return checked


def check_path(path: str | Path, what: str = "path") -> Path:
    """``path`` (a str or a Path) as a Path, else an InputError naming ``what``."""
    return Path(checks.instance(path, (str, Path), what, "a file path"))


def robot_limits(robot: Robot, limits: Limits, what: str = "limits") -> Limits:
    """``limits`` itself if it is a Limits of ``robot``'s joint count, else an InputError
    naming ``what``."""
    checked: Limits = checks.instance(limits, Limits, what, "make them with zonetraj.Limits.for_robot(robot, …)")
    for kind in ("velocity", "acceleration", "jerk", "effort"):
        shape = np.shape(getattr(checked, kind))
        if shape != (robot.n,):
            raise InputError(f"{what}.{kind} has shape {shape}, {robot.name} has {robot.n} joints: make the "
                             "limits with zonetraj.Limits.for_robot(robot, …)")
    return checked


def configuration(robot: Robot, value: np.ndarray, what: str) -> np.ndarray:
    """``value`` as (n,) finite joint values within the joint box (clipped onto it from within
    1e-9), else an InputError naming ``what``."""
    q = checks.vector(value, what, robot.n, robot.joint_names)
    lo, hi = robot.bounds.T
    outside = [f"{name} = {v:.6g} not in [{a:.6g}, {b:.6g}]"
               for name, v, a, b in zip(robot.joint_names, q, lo, hi) if not a - 1e-9 <= v <= b + 1e-9]
    if outside:
        raise InputError(f"{what} is outside the joint box: {'; '.join(outside)}; "
                         "give a configuration within the ranges")
    return np.clip(q, lo, hi)
