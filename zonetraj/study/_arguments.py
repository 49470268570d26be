"""Checks of the arguments of :mod:`zonetraj.study`'s public functions, before any work: each
argument of its documented type and shape, or an InputError naming it (those of
:mod:`zonetraj.model.arguments` for the endpoints and limits). The annotations are the
documented types; the checks are for callers of the public API who pass something else."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.arguments import check_robot, configuration, robot_limits
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import Zone

if TYPE_CHECKING:
    from zonetraj.study.options import StudyOptions


def arm(robot: Robot) -> None:
    """``robot`` a Robot."""
    check_robot(robot)


def robot_and_zone(robot: Robot, zone: Zone) -> None:
    """``robot`` a Robot and ``zone`` a Zone of as many joints."""
    arm(robot)
    checks.instance(zone, Zone, "zone", "read a zone.json with zonetraj.load_zone(path)")
    if zone.n != robot.n:
        raise InputError(f"the zone is of an arm with {zone.n} joints, {robot.name} has {robot.n}: "
                         f"analyze {robot.name} and use its zone")


def study_options(robot: Robot, options: StudyOptions) -> None:
    """``options`` a StudyOptions whose limits, if any, have ``robot``'s joint count."""
    from zonetraj.study.options import StudyOptions  # here: it imports the planner's options

    checks.instance(options, StudyOptions, "options", "make them with zonetraj.study.StudyOptions(…)")
    if options.limits is not None:
        robot_limits(robot, options.limits, "options.limits")


def pair_arguments(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, options: StudyOptions
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The arguments of a study function of one pair checked; the endpoints as (n,) finite
    configurations within the joint box."""
    robot_and_zone(robot, zone)
    study_options(robot, options)
    return configuration(robot, start, "start"), configuration(robot, goal, "goal")
