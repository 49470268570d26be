"""zonetraj: motion laws for manipulators, planned inside the zones of their inertia parameters.

The method is Krakhmalev & Petreshin (2014): the Lagrange–Euler model built from 4×4 transforms
and pseudo-inertia matrices, the extrema of the moduli of its nonzero elements, and the zone of
joint space they mark.
"""

from zonetraj.errors import InputError, ModelError, SolverError, ZonetrajError
from zonetraj.robot import Robot, load_robot
from zonetraj.plan_result import Plan
from zonetraj.planning import plan

__all__ = ["InputError", "ModelError", "Plan", "Robot", "SolverError", "ZonetrajError", "load_robot", "plan"]
