"""Per-joint kinematic and actuator limits shared by the planner and the time parameterization.

MJCF carries joint ranges and actuator force ranges but no velocity, acceleration or jerk
limits; URDF adds the vendor's velocity limits. What the file does not give defaults to round
values per joint type that a user overrides for a real cell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zonetraj.errors import InputError
from zonetraj.model.robot import Robot

# Defaults per joint type: (velocity, acceleration, jerk) in rad/s, rad/s², rad/s³ for hinges
# and m/s, m/s², m/s³ for slides.
DEFAULT_RATES = {"hinge": (np.pi, 4 * np.pi, 40 * np.pi), "slide": (1.0, 4.0, 40.0)}


@dataclass(frozen=True)
class Limits:
    """Symmetric limits |x_i| ≤ limit_i, each an (n,) array (inf: unlimited).

    velocity: rad/s or m/s; acceleration: rad/s² or m/s²; jerk: rad/s³ or m/s³;
    effort: N·m or N.
    """

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    effort: np.ndarray

    def __post_init__(self) -> None:
        sizes = {name: np.shape(getattr(self, name)) for name in ("velocity", "acceleration", "jerk", "effort")}
        if len(set(sizes.values())) != 1 or len(next(iter(sizes.values()))) != 1:
            raise InputError(f"limits must be (n,) arrays of one length, got shapes {sizes}")
        for name in sizes:
            values = np.asarray(getattr(self, name), dtype=float)
            if np.isnan(values).any() or (values <= 0).any():
                raise InputError(f"{name} limits {values} must be positive (use inf for unlimited)")
            object.__setattr__(self, name, values)

    @classmethod
    def for_robot(cls, robot: Robot, *, velocity: np.ndarray | float | None = None,
                  acceleration: np.ndarray | float | None = None, jerk: np.ndarray | float | None = None,
                  effort: np.ndarray | float | None = None) -> Limits:
        """The robot's limits: effort from its actuators or URDF, velocity from its URDF, the rest
        of the rates from DEFAULT_RATES, each overridable by a scalar (all joints) or an (n,) array."""
        if not isinstance(robot, Robot):
            raise InputError(f"robot must be a Robot, got {type(robot).__name__}: load one with "
                             "zonetraj.load_robot(path_or_name)")
        defaults = np.array([DEFAULT_RATES[t] for t in robot.joint_types]).T  # (3, n)
        defaults[0] = np.where(np.isfinite(robot.velocity_limits), robot.velocity_limits, defaults[0])

        def pick(value, default, kind: str) -> np.ndarray:
            if value is None:
                return np.array(default, dtype=float)
            try:
                array = np.asarray(value, dtype=float) if not isinstance(value, (str, bytes)) else None
            except (TypeError, ValueError):
                array = None
            if array is None or array.shape not in ((), (robot.n,)):
                raise InputError(f"{kind} limits {value!r} must be one number or {robot.n} (one per joint of "
                                 f"{robot.name}; inf: unlimited)")
            return np.broadcast_to(array, (robot.n,)).copy()

        return cls(velocity=pick(velocity, defaults[0], "velocity"),
                   acceleration=pick(acceleration, defaults[1], "acceleration"),
                   jerk=pick(jerk, defaults[2], "jerk"), effort=pick(effort, robot.effort_limits, "effort"))

    def to_dict(self) -> dict[str, list[float | None]]:
        """JSON-ready form (inf is written as null)."""
        return {name: [None if np.isinf(v) else float(v) for v in getattr(self, name)]
                for name in ("velocity", "acceleration", "jerk", "effort")}

    @classmethod
    def from_dict(cls, data: dict[str, list[float | None]]) -> Limits:
        """Inverse of :meth:`to_dict`."""
        return cls(**{name: np.array([np.inf if v is None else v for v in data[name]], dtype=float)
                      for name in ("velocity", "acceleration", "jerk", "effort")})
