"""The arm: its serial chain read from MJCF, the Lagrange–Euler dynamics, limits, kinematics,
energy, and the built-in arms (the paper's rpr3 and its generator, test and benchmark arms)."""

from zonetraj.model.builtin import builtin_model_path, builtin_models
from zonetraj.model.dynamics import Dynamics
from zonetraj.model.energy import (
    ENERGY_MODELS,
    EnergyModel,
    MotorData,
    bus_energy_J,
    copper_loss_J,
    electrical_energy_J,
    mechanical_energy_J,
    model_energy_J,
    model_power_W,
    motor_data_of,
    positive_work_J,
    require_motor_data,
    time_integral,
)
from zonetraj.model.kinematics import IKResult, point_function, solve_ik
from zonetraj.model.limits import DEFAULT_RATES, Limits
from zonetraj.model.loading import load_robot
from zonetraj.model.robot import Joint, JointType, Link, Robot
from zonetraj.model.rpr3_generator import RPR3Parameters, rpr3_mjcf

__all__ = ["DEFAULT_RATES", "ENERGY_MODELS", "Dynamics", "EnergyModel", "IKResult", "Joint", "JointType", "Limits",
           "Link", "MotorData", "RPR3Parameters", "Robot", "builtin_model_path", "builtin_models", "bus_energy_J",
           "copper_loss_J", "electrical_energy_J", "load_robot", "mechanical_energy_J", "model_energy_J",
           "model_power_W", "motor_data_of", "point_function", "positive_work_J", "require_motor_data", "rpr3_mjcf",
           "solve_ik", "time_integral"]
