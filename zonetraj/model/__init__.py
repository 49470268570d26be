"""The arm: its serial chain read from MJCF, the Lagrange–Euler dynamics, limits, kinematics,
energy, and the built-in arms (the paper's rpr3 and its generator, test and benchmark arms)."""

from zonetraj.model.builtin import builtin_model_path, builtin_models
from zonetraj.model.dynamics import Dynamics
from zonetraj.model.energy import mechanical_energy_J, positive_work_J, time_integral
from zonetraj.model.kinematics import IKResult, point_function, solve_ik
from zonetraj.model.limits import DEFAULT_RATES, Limits
from zonetraj.model.loading import load_robot
from zonetraj.model.robot import Joint, JointType, Link, Robot
from zonetraj.model.rpr3_generator import RPR3Parameters, rpr3_mjcf

__all__ = ["DEFAULT_RATES", "Dynamics", "IKResult", "Joint", "JointType", "Limits", "Link", "RPR3Parameters", "Robot",
           "builtin_model_path", "builtin_models", "load_robot", "mechanical_energy_J", "point_function",
           "positive_work_J", "rpr3_mjcf", "solve_ik", "time_integral"]
