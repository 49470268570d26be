"""What a sampled motion costs, by the trapezoid rule: the actuators' mechanical energy and work,
and the energy models a designer budgets with (docs/study.md, "Energy models") — mechanical
∫Σ|τq̇|, positive work, a shared DC bus with regeneration, the windings' copper losses, and the
electrical sum of both through the bus — with the motor data per arm they need (MotorData, from
the table ``zonetraj/models/motors.toml`` or one beside the model file)."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.builtin import models_dir

if TYPE_CHECKING:
    from zonetraj.model.robot import Robot


def time_integral(t: np.ndarray, values: np.ndarray) -> float | np.ndarray:
    """∫ values dt by the trapezoid rule over samples t (K,) in s: values (K,) → float, (K, m) → (m,)."""
    values = np.asarray(values, dtype=float)
    steps = np.diff(np.asarray(t, dtype=float)).reshape(-1, *([1] * (values.ndim - 1)))
    total = np.sum((values[1:] + values[:-1]) * steps, axis=0) / 2
    return float(total) if values.ndim == 1 else total


def mechanical_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ |τᵢ q̇ᵢ| dt by the trapezoid rule over samples t (K,) in s, tau (K, n) in N·m or N
    and qd (K, n) in rad/s or m/s: the work the actuators do, motoring and braking alike (no
    regeneration), in J."""
    return float(time_integral(t, np.abs(np.asarray(tau) * np.asarray(qd)).sum(axis=1)))


def positive_work_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ max(τᵢ q̇ᵢ, 0) dt (shapes and units as :func:`mechanical_energy_J`): the work the
    actuators put in while motoring, in J (braking taken as free)."""
    return float(time_integral(t, np.maximum(np.asarray(tau) * np.asarray(qd), 0).sum(axis=1)))


# The energy models (docs/study.md, "Energy models"): what a motion costs, each in J.
EnergyModel = Literal["mechanical", "positive", "bus", "copper", "electrical"]
ENERGY_MODELS: tuple[EnergyModel, ...] = get_args(EnergyModel)
NEEDS_MOTORS: tuple[EnergyModel, ...] = ("copper", "electrical")  # they need the arm's MotorData
# The package's table of motor data by arm name, and the suffix of a table beside a model file.
MOTOR_TABLE = "motors.toml"
BESIDE_SUFFIX = ".motors.toml"


@dataclass(frozen=True)
class MotorData:
    """The drives of an arm's n joints and their shared DC bus.

    Attributes:
        torque_constant: (n,) k_t of each motor, N·m/A.
        gear_ratio: (n,) G, motor turns per joint turn (for a slide, rad of the motor per m).
        resistance: (n,) R of each winding, Ω (the phase resistance of the equivalent DC motor).
        regeneration: η ∈ [0, 1], the share of the power the motors return to the bus that it
            recovers (0: a braking resistor burns it all).
        source: where the values come from: the table and the arm's entry in it.
    """

    torque_constant: np.ndarray
    gear_ratio: np.ndarray
    resistance: np.ndarray
    regeneration: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        arrays = [np.asarray(getattr(self, name), dtype=float) for name in ("torque_constant", "gear_ratio",
                                                                              "resistance")]
        if any(a.ndim != 1 or a.shape != arrays[0].shape for a in arrays):
            raise InputError("motor data: torque_constant, gear_ratio and resistance must be one value per joint each")
        k, G, R = arrays
        if not (np.all(np.isfinite(arrays)) and (k > 0).all() and (G > 0).all() and (R >= 0).all()):
            raise InputError(f"motor data k_t {k}, G {G}, R {R}: give finite k_t > 0, G > 0 and R ≥ 0 per joint")
        if not 0 <= self.regeneration <= 1:
            raise InputError(f"motor data: regeneration η = {self.regeneration} must be in [0, 1]")
        object.__setattr__(self, "torque_constant", k)
        object.__setattr__(self, "gear_ratio", G)
        object.__setattr__(self, "resistance", R)

    @property
    def copper_weights(self) -> np.ndarray:
        """(n,) R/(k_t G)², W/(N·m)² (W/N² for a slide): the copper loss of τ is Σ wᵢ τᵢ²."""
        return self.resistance / (self.torque_constant * self.gear_ratio) ** 2


def _power(tau: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """P = Σᵢ τᵢ q̇ᵢ, (K,) W, of tau and qd (K, n)."""
    return (np.asarray(tau, dtype=float) * np.asarray(qd, dtype=float)).sum(axis=1)


def through_bus(power: np.ndarray, regeneration: float) -> np.ndarray:
    """What the bus supplies for the motors' net power (K,) W: max(P, 0) − η·max(−P, 0)."""
    return np.maximum(power, 0) - regeneration * np.maximum(-power, 0)


def bus_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray, regeneration: float = 0.0) -> float:
    """∫ max(P, 0) − η·max(−P, 0) dt with P = Σᵢ τᵢq̇ᵢ (shapes and units as
    :func:`mechanical_energy_J`): the energy a shared DC bus supplies, one joint's braking power
    feeding another's motoring and a share η of the net braking recovered, in J."""
    return float(time_integral(t, through_bus(_power(tau, qd), regeneration)))


def copper_loss_J(t: np.ndarray, tau: np.ndarray, motors: MotorData) -> float:
    """∫ Σᵢ Rᵢ (τᵢ/(k_t,ᵢ Gᵢ))² dt over samples t (K,) s of tau (K, n) N·m or N: the heat of the
    windings' currents τ/(k_t G), in J (gear losses and friction left out)."""
    return float(time_integral(t, np.asarray(tau, dtype=float) ** 2 @ motors.copper_weights))


def electrical_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray, motors: MotorData) -> float:
    """∫ b(P_cu(t) + P(t)) dt with b(x) = max(x, 0) − η·max(−x, 0), P = Σᵢτᵢq̇ᵢ and P_cu = Σᵢ Rᵢ
    (τᵢ/(k_t,ᵢ Gᵢ))²: every motor's electrical power (its copper heat plus its mechanical power)
    summed on the shared bus, which supplies the net power and recovers η of a net return, in J."""
    return model_energy_J("electrical", t, tau, qd, motors)


def model_power_W(model: EnergyModel, tau: np.ndarray, qd: np.ndarray, motors: MotorData | None = None) -> np.ndarray:
    """The integrand of the energy model ``model`` (module's ENERGY_MODELS) at K samples of tau and
    qd (K, n), (K,) W: Σ|τᵢq̇ᵢ|, Σmax(τᵢq̇ᵢ, 0), b(P), P_cu or b(P_cu + P) (the functions above);
    the bus without ``motors`` has η = 0.

    Raises:
        InputError: ``model`` is not one of ENERGY_MODELS, or needs ``motors`` and has none.
    """
    checks.choice(model, ENERGY_MODELS, "energy model")
    tau, qd = np.asarray(tau, dtype=float), np.asarray(qd, dtype=float)
    if model == "mechanical":
        return np.abs(tau * qd).sum(axis=1)
    if model == "positive":
        return np.maximum(tau * qd, 0).sum(axis=1)
    if model == "bus":
        return through_bus(_power(tau, qd), 0.0 if motors is None else motors.regeneration)
    if motors is None:
        raise InputError(f"the {model} energy needs the arm's motor data: give MotorData (motor_data_of)")
    copper = tau**2 @ motors.copper_weights
    return copper if model == "copper" else through_bus(copper + _power(tau, qd), motors.regeneration)


def model_energy_J(model: EnergyModel, t: np.ndarray, tau: np.ndarray, qd: np.ndarray,
                   motors: MotorData | None = None) -> float:
    """∫ :func:`model_power_W` dt by the trapezoid rule over samples t (K,) s of tau and qd (K, n),
    in J (errors as that function's)."""
    return float(time_integral(t, model_power_W(model, tau, qd, motors)))


def _table_entry(path: Path, robot: Robot) -> dict[str, Any] | None:
    """The arm's entry (its name's table) of the TOML file ``path``, None when it has none."""
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"motor table {path}: {exc}") from None
    return table.get(robot.name)


def motor_data_of(robot: Robot) -> MotorData | None:
    """The motor data of ``robot``: its entry in ``<model>.motors.toml`` beside its model file
    if that file exists, else in the package's table ``zonetraj/models/motors.toml`` (by the
    arm's name, ``robot.name``); None when neither has the arm (or there is no package table).

    Raises:
        InputError: the entry lacks a joint or a value, or a value is out of range.
    """
    beside = robot.path.with_name(robot.path.stem + BESIDE_SUFFIX)
    path = beside if beside.is_file() else models_dir() / MOTOR_TABLE
    if not path.is_file():  # a source tree's package data seen from another checkout: no table
        return None
    entry = _table_entry(path, robot)
    if entry is None:
        return None
    missing = [name for name in robot.joint_names if not isinstance(entry.get(name), dict)]
    if missing:
        raise InputError(f"motor table {path} [{robot.name}] has no joint {', '.join(missing)}: add a "
                         f"[{robot.name}.<joint>] table with torque_constant, gear_ratio, resistance each")
    try:
        values = {key: np.array([float(entry[name][key]) for name in robot.joint_names])
                  for key in ("torque_constant", "gear_ratio", "resistance")}
        regeneration = float(entry.get("regeneration", 0.0))
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"motor table {path} [{robot.name}]: a joint lacks a number {exc}: give torque_constant "
                         "(N·m/A), gear_ratio and resistance (Ω) per joint") from None
    shown = path.name if path == beside else f"zonetraj/models/{MOTOR_TABLE}"  # no machine's folders in a study
    return MotorData(**values, regeneration=regeneration, source=f"{shown} [{robot.name}]")


def require_motor_data(robot: Robot, model: EnergyModel) -> MotorData | None:
    """``robot``'s motor data (:func:`motor_data_of`) where ``model`` needs it, else what there is.

    Raises:
        InputError: ``model`` needs motor data (NEEDS_MOTORS) and the arm has none.
    """
    motors = motor_data_of(robot)
    if motors is None and model in NEEDS_MOTORS:
        beside = robot.path.with_name(robot.path.stem + BESIDE_SUFFIX)
        raise InputError(f"the {model} energy needs motor data of the arm {robot.name!r}: write {beside} with a "
                         f"[{robot.name}.<joint>] table per joint (torque_constant, gear_ratio, resistance; the "
                         "format of zonetraj/models/motors.toml), or choose --energy mechanical, positive or bus")
    return motors
