"""Motion laws for a planner's :class:`~zonetraj.plan_result.Plan`: its path retimed by TOPPRA
or Ruckig, or the NLP's own time law sampled at the controller's period."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from zonetraj.errors import InputError
from zonetraj.limits import Limits
from zonetraj.motion import MotionLaw, ZoneLike
from zonetraj.plan_result import Plan
from zonetraj.robot import Robot
from zonetraj.timing import ruckig_law, toppra_law

TIMINGS = ("toppra", "ruckig", "nlp")


def nlp_law(robot: Robot, plan: Plan, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3) -> MotionLaw:
    """The plan's own motion (its exact spline) sampled at period dt (s). Its duration is rounded
    up to whole periods by slowing it uniformly (q̇ × λ, q̈ × λ², λ ≥ 1 − dt/T), which keeps
    the velocity and acceleration limits and moves efforts towards the static ones."""
    duration = plan.duration_s
    periods = max(1, math.ceil(duration / dt - 1e-9))
    slow = duration / (periods * dt)
    t = np.arange(periods + 1) * dt
    _, q, qd, qdd = plan.knots.evaluate(np.minimum(t * slow, duration))
    return MotionLaw.from_samples(robot, t, q, qd * slow, qdd * slow ** 2, method="nlp", limits=limits, zone=zone,
                                  info={"objective": plan.objective, "mode": plan.mode, "unrounded_duration": duration,
                                        "solver_status": plan.solver_status})


def plan_law(robot: Robot, plan: Plan, timing: str, limits: Limits | None = None, zone: ZoneLike | None = None,
             dt: float = 1e-3, progress: Callable[[str], None] | None = None) -> MotionLaw:
    """The motion law of ``plan`` by ``timing`` ("toppra", "ruckig" or "nlp"), sampled at dt (s).

    ``limits`` default to the plan's own; ``zone`` (the plan's zone) constrains the interpolated
    path and is recorded in the law only for ``inside`` plans, the only mode that promises it.
    """
    if timing not in TIMINGS:
        raise InputError(f"timing {timing!r} is not one of {', '.join(TIMINGS)}")
    if limits is None:
        limits = Limits.from_dict(plan.settings["limits"]) if "limits" in plan.settings else Limits.for_robot(robot)
    kept = zone if plan.mode == "inside" else None
    if timing == "toppra":
        return toppra_law(robot, plan.path, limits, zone=kept, dt=dt)
    if timing == "ruckig":
        return ruckig_law(robot, plan.path, limits, zone=kept, dt=dt, progress=progress)
    return nlp_law(robot, plan, limits, zone=kept, dt=dt)
