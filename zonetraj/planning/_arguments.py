"""The check step of :func:`zonetraj.planning.plan`: each argument of its documented type and
shape, the configurations within the joint box, the mode, objective, duration and options
consistent, before any work — or an InputError that names the first that is not. Its result, a
:class:`Task`, is what the build step starts from."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.arguments import configuration, robot_limits
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.objectives import Objective
from zonetraj.planning.options import MODES, NEEDS_DURATION, OBJECTIVES, ZONE_MODES, Mode, ObjectiveName, PlanOptions
from zonetraj.zones.zone import Zone


@dataclass(frozen=True)
class Task:
    """A checked :func:`~zonetraj.planning.plan` call.

    Attributes:
        robot, zone, mode: as given.
        objective: the objective with its weights (``Objective.for_limits``).
        start, goal: (n,) the configurations, clipped onto the joint box (rad or m).
        duration_s: the final time T, s; None for a free final time.
        limits: ``options.limits``, or the robot's own.
        options: as given.
    """

    robot: Robot
    zone: Zone | None
    mode: Mode
    objective: Objective
    start: np.ndarray
    goal: np.ndarray
    duration_s: float | None
    limits: Limits
    options: PlanOptions


def _check_types(robot: Robot, zone: Zone | None, mode: Mode, objective: ObjectiveName, options: PlanOptions) -> None:
    """InputError naming the first argument that is not of its documented type or shape (the
    options' own fields are checked when the options are made). The annotations are the documented
    types; the checks are for callers of the public API who pass something else."""
    checks.instance(robot, Robot, "robot", "load one with zonetraj.load_robot(path_or_name)")
    checks.choice(mode, MODES, "mode")
    checks.choice(objective, OBJECTIVES, "objective")
    if zone is not None:
        checks.instance(zone, Zone, "zone", "read a zone.json with zonetraj.load_zone(path)")
    checks.instance(options, PlanOptions, "options", "make them with zonetraj.planning.PlanOptions(…)")
    if options.limits is not None:
        robot_limits(robot, options.limits)
    if options.objective_options.effort_weights is not None:
        checks.vector(options.objective_options.effort_weights, "objective_options.effort_weights", robot.n,
                      robot.joint_names)


def check_task(robot: Robot, start: np.ndarray, goal: np.ndarray, zone: Zone | None, mode: Mode,
               objective: ObjectiveName, duration_s: float | None, options: PlanOptions) -> Task:
    """The arguments of :func:`~zonetraj.planning.plan` as a :class:`Task`, or an InputError
    naming the first one that is wrong."""
    _check_types(robot, zone, mode, objective, options)
    if duration_s is not None:
        duration_s = checks.duration(duration_s)
    if mode == "line" and options.transcription.representation != "bspline":
        raise InputError("mode 'line' holds the B-spline's control points on the straight segment: use "
                         "representation 'bspline' (the default)")
    limits = options.limits if options.limits is not None else Limits.for_robot(robot)
    goal_objective = Objective.for_limits(objective, limits.effort, options.objective_options)
    if duration_s is None and objective in NEEDS_DURATION and mode != "naive":
        raise InputError(f"objective {objective!r} needs a fixed duration (it falls towards 0 as T grows): "
                         "pass duration_s (--duration), or use objective 'time' or 'time_energy' for a free final time")
    if duration_s is not None and objective == "time":
        raise InputError("objective 'time' optimizes the duration: drop duration_s (use --free-time)")
    start = configuration(robot, start, "start")
    goal = configuration(robot, goal, "goal")
    if zone is not None and zone.n != robot.n:
        raise InputError(f"the zone is of an arm with {zone.n} joints, {robot.name} has {robot.n}: "
                         f"analyze {robot.name} and use its zone")
    if mode in ZONE_MODES and zone is None:
        raise InputError(f"mode {mode!r} needs a zone: pass zone= (zonetraj.load_zone('DIR/zone.json')) "
                         "or use mode 'free' or 'naive'")
    return Task(robot=robot, zone=zone, mode=mode, objective=goal_objective, start=start, goal=goal,
                duration_s=duration_s, limits=limits, options=options)
