"""Motion laws in the form robot controllers' tooling reads: ROS's ``trajectory_msgs/JointTrajectory``
(ROS 2 field names), without ROS; :func:`zonetraj.laws.outputs.write_joint_trajectory` writes it as
YAML or JSON.

The document is the message: ``header`` {``stamp`` {sec, nanosec} zero — "start on receipt" —,
``frame_id`` empty}, ``joint_names``, and ``points``, each with ``positions``, ``velocities``,
``accelerations``, ``effort`` (n each) and ``time_from_start`` {``sec``, ``nanosec``}, integers
with nanosec in [0, 10⁹), counted from the law's first sample. The points are the law's samples,
or the law evaluated (:meth:`MotionLaw.eval`) every ``dt`` on a nanosecond grid, ending on the
law's last sample.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.laws.law import MotionLaw

FORMATS = ("joint-trajectory",)
# A controller period outside this range is a unit mistake (ms for s) or a file of 10⁹ points.
DT_RANGE_S = (1e-6, 1.0)
NS_PER_S = 10**9


def placeholder_joint_names(n: int) -> list[str]:
    """``joint1``..``jointn``: the names exported for a law without joint names (version-1 files)."""
    return [f"joint{i}" for i in range(1, n + 1)]


def _nanoseconds(law: MotionLaw, dt: float | None) -> np.ndarray:
    """The points' times from the law's start, integer ns (K,): the samples' (rounded to the
    nearest ns), or every ``dt`` plus the law's end."""
    if dt is None:
        ns = np.rint((law.t - law.t[0]) * NS_PER_S).astype(np.int64)
        if np.any(np.diff(ns) <= 0):
            raise InputError("the law has samples less than 1 ns apart, which JointTrajectory's times cannot tell "
                             "apart: export it with --dt (e.g. 0.001)")
        return ns
    low, high = DT_RANGE_S
    if not (np.isfinite(dt) and low <= dt <= high):
        raise InputError(f"controller period dt = {dt} s must be in [{low:g}, {high:g}] s (e.g. 0.001 for 1 kHz)")
    step, end = round(dt * NS_PER_S), round((law.t[-1] - law.t[0]) * NS_PER_S)
    ns = np.arange(0, end + 1, step, dtype=np.int64)
    return ns if ns[-1] == end else np.append(ns, end)


def joint_trajectory(law: MotionLaw, dt: float | None = None) -> dict[str, Any]:
    """The law as a JointTrajectory message (a JSON- and YAML-ready dict; see the module docstring).

    Args:
        law: the motion law; a law without joint names gets :func:`placeholder_joint_names`.
        dt: controller period, s, in ``DT_RANGE_S``: resample the law every ``dt`` (rounded to whole
            ns) with :meth:`MotionLaw.eval` (τ linear between samples); None: the law's own samples.

    Raises:
        InputError: ``dt`` out of range, or samples closer than 1 ns without ``dt``.
    """
    checks.instance(law, MotionLaw, "law", "read one with zonetraj.load_law(path)")
    ns = _nanoseconds(law, dt)
    if dt is None:
        q, qd, qdd, tau = law.q, law.qd, law.qdd, law.tau
    else:  # the end's ns, back in s, may pass the last sample by rounding
        state = law.eval(np.minimum(law.t[0] + ns / NS_PER_S, law.t[-1]))
        q, qd, qdd, tau = state.q, state.qd, state.qdd, state.tau
    points = [{"positions": p, "velocities": v, "accelerations": a, "effort": e,
               "time_from_start": {"sec": int(t // NS_PER_S), "nanosec": int(t % NS_PER_S)}}
              for p, v, a, e, t in zip(q.tolist(), qd.tolist(), qdd.tolist(), tau.tolist(), ns.tolist())]
    names = list(law.joint_names) if law.joint_names is not None else placeholder_joint_names(law.n)
    return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": names, "points": points}
