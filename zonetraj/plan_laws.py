"""Motion laws for a planner's :class:`~zonetraj.plan_result.Plan`: its path retimed by TOPPRA
or Ruckig, or the NLP's own time law sampled at the controller's period."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from zonetraj.errors import InputError, SolverError
from zonetraj.limits import Limits
from zonetraj.motion import MotionLaw, ZoneLike, sample_times
from zonetraj.plan_result import Plan
from zonetraj.robot import Robot
from zonetraj.timing import DEFAULT_DEVIATION_TOLERANCE, ruckig_law, toppra_law

TIMINGS = ("toppra", "ruckig", "nlp")


def nlp_law(robot: Robot, plan: Plan, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3) -> MotionLaw:
    """The plan's own motion (its exact spline) sampled at period dt (s), its duration rounded
    up to whole periods by slowing it uniformly (:func:`~zonetraj.motion.sample_times`)."""
    duration = plan.duration_s
    t, slow = sample_times(duration, dt)
    _, q, qd, qdd = plan.knots.evaluate(np.minimum(t * slow, duration))
    return MotionLaw.from_samples(robot, t, q, qd * slow, qdd * slow ** 2, method="nlp", limits=limits, zone=zone,
                                  info={"objective": plan.objective, "mode": plan.mode, "unrounded_duration": duration,
                                        "solver_status": plan.solver_status})


def plan_law(robot: Robot, plan: Plan, timing: str, limits: Limits | None = None, zone: ZoneLike | None = None,
             dt: float = 1e-3, progress: Callable[[str], None] | None = None,
             ruckig_tolerance: float = DEFAULT_DEVIATION_TOLERANCE) -> MotionLaw:
    """The motion law of ``plan`` by ``timing`` ("toppra", "ruckig" or "nlp"), sampled at dt (s).

    ``ruckig_tolerance`` is the largest deviation (rad or m, joint space) a Ruckig law may keep
    from the path. ``limits`` default to the plan's own; ``zone`` (the plan's zone) constrains the interpolated
    path and is recorded in the law only for ``inside`` plans, the only mode that promises it.
    The law is checked (:meth:`MotionLaw.check`) before it is returned.

    Raises:
        InputError: unknown ``timing``.
        SolverError: the method failed, or its law fails its own check (the message names the finding).
    """
    if timing not in TIMINGS:
        raise InputError(f"timing {timing!r} is not one of {', '.join(TIMINGS)}")
    if limits is None:
        limits = Limits.from_dict(plan.settings["limits"]) if "limits" in plan.settings else Limits.for_robot(robot)
    kept = zone if plan.mode == "inside" else None
    if timing == "toppra":
        law = toppra_law(robot, plan.path, limits, zone=kept, dt=dt)
    elif timing == "ruckig":
        law = ruckig_law(robot, plan.path, limits, zone=kept, dt=dt, tolerance=ruckig_tolerance, progress=progress)
    else:
        law = nlp_law(robot, plan, limits, zone=kept, dt=dt)
    report = law.check(robot, zone=kept)
    if not report.ok:
        raise SolverError(f"the {timing} law of this plan fails its check: {report.failures()[0].line()}")
    return law


def write_plan_law(robot: Robot, plan: Plan, timing: str, zone: ZoneLike | None, out_dir: Path,
                   progress: Callable[[str], None] | None = None,
                   ruckig_tolerance: float = DEFAULT_DEVIATION_TOLERANCE) -> tuple[MotionLaw, list[Path]]:
    """Make ``plan``'s checked law by ``timing`` (:func:`plan_law`) and write OUT/law.csv,
    law.json and law.png."""
    from zonetraj.law_plot import plot_law  # matplotlib only when drawing

    law = plan_law(robot, plan, timing, zone=zone, progress=progress, ruckig_tolerance=ruckig_tolerance)
    written = list(law.to_csv(Path(out_dir) / "law.csv"))
    written.append(plot_law(law, robot, Path(out_dir) / "law.png"))
    return law, written
