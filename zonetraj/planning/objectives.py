"""The planner's objectives J = w_T·T + ∫ L(τ, q̇) dt.

- ``energy``: mechanical energy of the actuators, ∫ Σᵢ |τᵢ q̇ᵢ| dt (J): motoring and braking both
  cost (no regeneration). Not smoothed: the NLP writes τᵢq̇ᵢ = pᵢ⁺ − pᵢ⁻ with slacks pᵢ^± ≥ 0
  and integrates Σ(pᵢ⁺ + pᵢ⁻), which equals Σ|τᵢq̇ᵢ| at the optimum (the standard exact
  reformulation of |x|; IPOPT sees only smooth functions). With another ``energy_model``
  (:mod:`zonetraj.model.energy`) it integrates that model: ``positive`` the same slacks with
  only Σpᵢ⁺ counted (= Σmax(τᵢq̇ᵢ, 0) at the optimum); ``bus`` one slack pair on the bus power,
  Στᵢq̇ᵢ = P⁺ − P⁻, counting P⁺ − ηP⁻ (= b(P) at the optimum for η < 1); ``copper`` the smooth
  quadratic ΣRᵢ(τᵢ/(k_t,ᵢGᵢ))², no slacks; ``electrical`` the bus pair on P_cu + P.
- ``effort``: ∫ τᵀ W τ dt with W = diag(``effort_weights``); the default weights are 1/τ_max,i²,
  so each joint's effort counts relative to its actuator (the value is in s), or 1 where
  τ_max is inf.
- ``time``: the final time T (s); needs a free final time.
- ``time_energy``: T + w·∫ Σ|τᵢ q̇ᵢ| dt with w = ``energy_weight`` (s/J), fixed or free T.

Integrals are composite Simpson over the NLP's check points (the motion's ``quadrature()``:
4N+1 points for Hermite–Simpson, two steps a knot span for the B-spline); the NLP integrates on
the same points.

The solver minimizes J + ρ ∫ Σᵢ (q̈ᵢ/q̈_max,i)² dt. The energy is flat wherever a joint does no
work (q̇ᵢ ≈ 0: its q̈ may chatter at no cost), so ``energy`` and ``time_energy`` use ρ = 0.01
(in J), which smooths τ and, on rpr3, costs under 0.2 % of the energy; ``effort`` and ``time``
are not flat and use ρ = 1e-4. ρ is left out of the reported objective value. Beyond 10 s the NLP
scales ρ by (T/10 s)³ (:mod:`._nlp`, long durations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError
from zonetraj.model.energy import ENERGY_MODELS, NEEDS_MOTORS, EnergyModel, MotorData, model_power_W
from zonetraj.planning.options import OBJECTIVES, ObjectiveName, ObjectiveOptions

DEFAULT_REGULARIZATION: dict[ObjectiveName, float] = {"energy": 1e-2, "time_energy": 1e-2, "effort": 1e-4,
                                                      "time": 1e-4}


@dataclass(frozen=True)
class Objective:
    """One objective of the list above, with its parameters (see module docstring)."""

    name: ObjectiveName
    effort_weights: np.ndarray
    energy_weight: float = 1.0
    regularization: float | None = None
    energy_model: EnergyModel = "mechanical"
    motors: MotorData | None = None

    def __post_init__(self) -> None:
        if self.name not in OBJECTIVES:
            raise InputError(f"objective {self.name!r} is not one of {', '.join(OBJECTIVES)}")
        w = np.asarray(self.effort_weights, dtype=float)
        if w.ndim != 1 or not np.all(np.isfinite(w)) or (w < 0).any():
            raise InputError(f"effort weights {w} must be finite and ≥ 0, one per joint")
        if not (np.isfinite(self.energy_weight) and self.energy_weight > 0):
            raise InputError(f"energy_weight = {self.energy_weight} must be a positive finite number (s/J)")
        object.__setattr__(self, "effort_weights", w)
        checks.choice(self.energy_model, ENERGY_MODELS, "energy model")
        if self.energy_model in NEEDS_MOTORS and self.motors is None:
            raise InputError(f"the {self.energy_model} energy needs the arm's motor data: give "
                             "ObjectiveOptions(motors=zonetraj.model.motor_data_of(robot))")
        if self.motors is not None and self.motors.torque_constant.shape != w.shape:
            raise InputError(f"motor data of {self.motors.torque_constant.size} joints for an arm of {w.size}")
        regularization = DEFAULT_REGULARIZATION[self.name] if self.regularization is None else self.regularization
        if not (np.isfinite(regularization) and regularization >= 0):
            raise InputError(f"regularization = {regularization} must be a finite number ≥ 0")
        object.__setattr__(self, "regularization", regularization)

    @classmethod
    def for_limits(cls, name: ObjectiveName, effort_limits: np.ndarray,
                   options: ObjectiveOptions = ObjectiveOptions()) -> Objective:
        """The objective ``name`` with ``options``; effort weights default to 1/τ_max² from the
        (n,) ``effort_limits`` (1 where unlimited)."""
        effort_weights = options.effort_weights
        if effort_weights is None:
            limits = np.asarray(effort_limits, dtype=float)
            effort_weights = np.where(np.isfinite(limits), 1 / limits**2, 1.0)
        return cls(name=name, effort_weights=effort_weights, energy_weight=options.energy_weight,
                   regularization=options.regularization, energy_model=options.energy_model, motors=options.motors)

    @property
    def time_weight(self) -> float:
        """w_T: 1 for ``time`` and ``time_energy``, else 0."""
        return 1.0 if self.name in ("time", "time_energy") else 0.0

    @property
    def power_weight(self) -> float:
        """The weight of ∫Σ|τᵢq̇ᵢ| dt: 1 for ``energy``, w for ``time_energy``, else 0 (s/J or 1)."""
        return {"energy": 1.0, "time_energy": self.energy_weight}.get(self.name, 0.0)

    @property
    def uses_effort(self) -> bool:
        return self.name == "effort"

    @property
    def slacked(self) -> bool:
        """The energy is integrated through slacks p⁺, p⁻ (every model but ``copper``)."""
        return self.power_weight > 0 and self.energy_model != "copper"

    @property
    def on_bus(self) -> bool:
        """One slack pair on the bus's power rather than a pair per joint (``bus``, ``electrical``)."""
        return self.energy_model in ("bus", "electrical")

    @property
    def slack_weights(self) -> tuple[float, float]:
        """(a⁺, a⁻) of the integrand a⁺p⁺ + a⁻p⁻: (1, 1) mechanical, (1, 0) positive, (1, −η) on the bus."""
        if self.on_bus:
            return 1.0, -(0.0 if self.motors is None else self.motors.regeneration)
        return 1.0, 0.0 if self.energy_model == "positive" else 1.0

    @property
    def quadratic_weights(self) -> np.ndarray:
        """(n,) w of the integrand's Σwᵢτᵢ²: the effort weights of ``effort``, w_power·R/(k_t G)²
        of the ``copper`` energy, else 0."""
        if self.uses_effort:
            return self.effort_weights
        if self.energy_model == "copper":
            assert self.motors is not None  # __post_init__ refuses the copper energy without motor data
            return self.power_weight * self.motors.copper_weights
        return np.zeros_like(self.effort_weights)

    @property
    def bus_copper_weights(self) -> np.ndarray:
        """(n,) R/(k_t G)² inside the bus's power of the ``electrical`` energy (P_cu + P), else 0."""
        if self.energy_model == "electrical":
            assert self.motors is not None  # __post_init__ refuses the electrical energy without motor data
            return self.motors.copper_weights
        return np.zeros_like(self.effort_weights)

    def value(self, duration_s: float, tau: np.ndarray, qd: np.ndarray, weights: np.ndarray) -> float:
        """J of a motion of ``duration_s`` (s) from τ and q̇ (P, n) at P points with quadrature
        ``weights`` (P,): ∫₀ᵀ f dt ≈ T Σ wⱼ f(tⱼ) (the motion's ``quadrature()``)."""
        stage = self.power_weight * model_power_W(self.energy_model, tau, qd, self.motors)
        if self.uses_effort:
            stage = stage + (self.effort_weights * tau**2).sum(axis=1)
        return float(self.time_weight * duration_s + duration_s * stage @ weights)
