"""The checks of :func:`zonetraj.planning.plan`'s arguments that come before any work: each
one of its documented type and shape, or an InputError that names it."""

from __future__ import annotations

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning.options import (MODES, OBJECTIVES, ObjectiveOptions, SolverOptions, TranscriptionOptions,
                                       ZoneModeOptions)
from zonetraj.planning.result import Plan
from zonetraj.zones.zone import Zone


def check_plan_arguments(robot: object, zone: object, mode: object, objective: object, limits: object,
                         guess: object, objective_options: object, zone_options: object, transcription: object,
                         solver: object) -> None:
    """InputError naming the first argument of ``plan`` that is not of its documented type or
    shape (the configurations and the duration are checked where they are used)."""
    checks.instance(robot, Robot, "robot", "load one with zonetraj.load_robot(path_or_name)")
    checks.choice(mode, MODES, "mode")
    checks.choice(objective, OBJECTIVES, "objective")
    if zone is not None:
        checks.instance(zone, Zone, "zone", "read a zone.json with zonetraj.load_zone(path)")
    if limits is not None:
        checks.instance(limits, Limits, "limits", "make them with zonetraj.Limits.for_robot(robot, effort=…)")
        for kind in ("velocity", "acceleration", "jerk", "effort"):
            shape = np.shape(getattr(limits, kind))
            if shape != (robot.n,):
                raise InputError(f"limits.{kind} has shape {shape}, {robot.name} has {robot.n} joints: make the "
                                 "limits with zonetraj.Limits.for_robot(robot, …)")
    if guess is not None:
        checks.instance(guess, Plan, "guess", "pass a Plan from an earlier plan() call, or None")
    for value, kind, name in ((objective_options, ObjectiveOptions, "objective_options"),
                              (zone_options, ZoneModeOptions, "zone_options"),
                              (transcription, TranscriptionOptions, "transcription"),
                              (solver, SolverOptions, "solver")):
        checks.instance(value, kind, name)
    if objective_options.effort_weights is not None:
        checks.vector(objective_options.effort_weights, "objective_options.effort_weights", robot.n,
                      robot.joint_names)
