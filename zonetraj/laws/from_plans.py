"""Motion laws for a planner's :class:`~zonetraj.planning.Plan`: its path retimed by TOPPRA
or Ruckig, or the NLP's own time law sampled at the controller's period."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from zonetraj._core import checks
from zonetraj._core.periods import sample_times
from zonetraj.errors import InputError, SolverError
from zonetraj.laws.jerk_limited import ruckig_law
from zonetraj.laws.law import MotionLaw
from zonetraj.laws.options import DEFAULT_DEVIATION_TOLERANCE, TIMINGS, Timing
from zonetraj.laws.time_optimal import toppra_law
from zonetraj.model.arguments import check_robot, robot_limits
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.planner import LAW_PERIOD_S
from zonetraj.planning.result import Plan
from zonetraj.zones.zone import ZoneLike


def nlp_law(robot: Robot, plan: Plan, limits: Limits, zone: ZoneLike | None = None,
            dt: float = LAW_PERIOD_S) -> MotionLaw:
    """The plan's own motion (its exact spline) sampled at period dt (s), its duration rounded
    up to whole periods by slowing it uniformly (:func:`~zonetraj._core.periods.sample_times`).
    Slowing lowers q̇ and q̈ but moves τ towards gravity's, which may be the larger: the planner
    checks its plans over their whole motion at their own speed and at this slowed one for the
    default dt (``zonetraj.planning.planner.LAW_PERIOD_S``), so their law keeps the limits."""
    duration = plan.duration_s
    t, slow = sample_times(duration, dt)
    _, q, qd, qdd = plan.motion.evaluate(np.minimum(t * slow, duration))
    return MotionLaw.from_samples(robot, (t, q, qd * slow, qdd * slow ** 2), method="nlp", limits=limits, zone=zone,
                                  info={"objective": plan.objective, "mode": plan.mode, "unrounded_duration": duration,
                                        "solver_status": plan.solver_status})


def hold_law(robot: Robot, q: np.ndarray, duration_s: float, timing: Timing, limits: Limits,
             zone: ZoneLike | None = None, dt: float = 1e-3) -> MotionLaw:
    """The configuration q (n,) held for ``duration_s`` (s, rounded up to whole periods dt) with
    τ = G(q): the law of a plan whose goal is its start, for which a retiming has no path to time."""
    t, _ = sample_times(duration_s, dt)
    q = np.tile(np.asarray(q, float), (len(t), 1))
    return MotionLaw.from_samples(robot, (t, q, np.zeros_like(q), np.zeros_like(q)), method=timing, limits=limits,
                                  zone=zone, info={"hold": True, "unrounded_duration": duration_s})


def plan_law(robot: Robot, plan: Plan, timing: Timing, limits: Limits | None = None, zone: ZoneLike | None = None,
             dt: float = 1e-3, progress: Callable[[str], None] | None = None,
             ruckig_tolerance: float = DEFAULT_DEVIATION_TOLERANCE) -> MotionLaw:
    """The motion law of ``plan`` by ``timing`` ("toppra", "ruckig" or "nlp"), sampled at dt (s).

    ``ruckig_tolerance`` is the largest deviation (rad or m, joint space) a Ruckig law may keep
    from the path. ``limits`` default to the plan's own; ``zone`` (the plan's zone) constrains the interpolated
    path and is recorded in the law only for ``inside`` plans, the only mode that promises it.
    A plan whose goal is its start gets, from toppra and ruckig, the hold of :func:`hold_law`
    for the plan's duration. The law is checked (:meth:`MotionLaw.check`) before it is returned.

    Raises:
        InputError: unknown ``timing``.
        SolverError: the method failed, or its law fails its own check (the message names the finding).
    """
    if timing not in TIMINGS:
        raise InputError(f"timing {timing!r} is not one of {', '.join(TIMINGS)}")
    check_robot(robot)
    checks.instance(plan, Plan, "plan", "plan one with zonetraj.plan(…), or read a plan.json with Plan.from_json")
    if limits is not None:
        robot_limits(robot, limits)
    if limits is None:
        limits = Limits.from_dict(plan.settings["limits"]) if "limits" in plan.settings else Limits.for_robot(robot)
    kept = zone if plan.mode == "inside" else None
    if timing != "nlp" and np.array_equal(plan.start, plan.goal):  # nothing to retime: hold for the plan's T
        law = hold_law(robot, plan.start, plan.duration_s, timing, limits, zone=kept, dt=dt)
    elif timing == "toppra":
        law = toppra_law(robot, plan.path, limits, zone=kept, dt=dt)
    elif timing == "ruckig":
        law = ruckig_law(robot, plan.path, limits, zone=kept, dt=dt, deviation_tolerance=ruckig_tolerance,
                         progress=progress)
    else:
        law = nlp_law(robot, plan, limits, zone=kept, dt=dt)
    report = law.check(robot, zone=kept)
    if not report.ok:
        failure = report.failures()[0]
        raise SolverError(f"the {timing} law of this plan fails its check: {failure.line()}", solver=timing,
                          violated=failure.name)
    return law
