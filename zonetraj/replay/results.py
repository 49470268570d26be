"""The results of a replay: the reference and replayed series, the metrics, and the verdicts.

:class:`InverseReplay` (MuJoCo's ``mj_inverse`` at every law sample) and :class:`TrackReplay`
(``mj_step`` following the law under feedback) share the series and their CSV form; each says
what failed, naming the worst sample's time and the joint, in ``failures``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Literal, get_args

import numpy as np

from zonetraj.replay.metrics import ReplayMetrics

FORMAT = "zonetraj.replay/1"
ReplayMode = Literal["inverse", "track"]
REPLAY_MODES: tuple[str, ...] = get_args(ReplayMode)
DEFAULT_TORQUE_TOLERANCE = 1e-6  # |τ_MuJoCo − τ_law| allowed, a fraction of each joint's effort limit
DEFAULT_TRACK_TOLERANCE = 1e-2  # the tracking error allowed, rad or m
DEFAULT_GOAL_TOLERANCE = 1e-3
DEFAULT_REST_TOLERANCE = 5e-2  # a simulated stop ends at |q̈|·h/2 (zonetraj.replay.track)
# Saturated: MuJoCo applied less than commanded by more than this share (clamping, not rounding).
SATURATION_RTOL = 1e-9


def _limits_for_json(values: np.ndarray) -> list[float | None]:
    return [float(v) if np.isfinite(v) else None for v in values]


@dataclass(frozen=True)
class ReplaySeries:
    """What both replays hold. Series over the replay's samples t (K,), s; the others (K, n).

    Attributes:
        robot_name, model_hash, joint_names, joint_types: the arm replayed.
        law_method: how the law was made ("toppra", "nlp", …).
        effort_limits: (n,) the model's effort limits, N·m or N (inf: unlimited).
        t: sample times; q_ref, qd_ref, tau_ref: the law (its feed-forward τ).
        q, qd, tau: MuJoCo's: the state replayed and the effort MuJoCo says it took.
        metrics: :class:`ReplayMetrics` of (t, q, qd, tau).
        friction: how MuJoCo's friction loss was set: "coulomb" (matched to the dynamics) or
            "file" (:func:`zonetraj.replay.engine.replay_model`).
    """

    mode: ClassVar[ReplayMode]
    robot_name: str
    model_hash: str
    joint_names: list[str]
    joint_types: list[str]
    law_method: str
    effort_limits: np.ndarray
    t: np.ndarray
    q_ref: np.ndarray
    qd_ref: np.ndarray
    tau_ref: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    metrics: ReplayMetrics
    friction: str

    def unit(self, joint: int, quantity: str) -> str:
        """The unit of ``quantity`` ("q", "qd" or "tau") of joint ``joint``."""
        units = {"q": ("rad", "m"), "qd": ("rad/s", "m/s"), "tau": ("N·m", "N")}[quantity]
        return units[self.joint_types[joint] == "slide"]

    def table(self) -> tuple[list[str], np.ndarray]:
        """The CSV's header and rows (K, 1 + 6n): t, then per joint the reference and the replayed
        q, q̇ and τ (``q_ref1``, …, ``q1``, …, ``qd_ref1``, …, ``tau1``, …)."""
        names = ["q_ref", "q", "qd_ref", "qd", "tau_ref", "tau"]
        header = ["t"] + [f"{name}{i}" for name in names for i in range(1, len(self.joint_names) + 1)]
        return header, np.column_stack([self.t, self.q_ref, self.q, self.qd_ref, self.qd, self.tau_ref, self.tau])

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (replay.json): the summary; the series are the CSV's."""
        return {"format": FORMAT, "mode": self.mode, "robot": self.robot_name, "model_hash": self.model_hash,
                "joints": self.joint_names, "law_method": self.law_method, "samples": int(self.t.size),
                "effort_limits": _limits_for_json(self.effort_limits), "friction": self.friction,
                "metrics": self.metrics.to_dict()}

    def _where(self, k: int, j: int, what: str = "sample") -> str:
        return f"at t = {self.t[k]:.4f} s ({what} {k}) on joint {self.joint_names[j]!r}"


@dataclass(frozen=True)
class InverseReplay(ReplaySeries):
    """MuJoCo's inverse dynamics at every sample of a law: q, qd are the law's; ``tau`` is
    ``mj_inverse``'s ``qfrc_inverse``, the effort MuJoCo says the motion needs.

    Extra attributes, (K, n), N·m or N: ``coulomb`` the model's Coulomb friction F·sgn(q̇ + ε q̈)
    and ``friction_error`` MuJoCo's friction loss less it (zeros on an arm without friction).
    """

    mode: ClassVar[ReplayMode] = "inverse"
    coulomb: np.ndarray
    friction_error: np.ndarray

    @property
    def torque_error(self) -> np.ndarray:
        """(K, n) τ_MuJoCo − τ_law, N·m or N."""
        return self.tau - self.tau_ref

    @property
    def frictionless_error(self) -> np.ndarray:
        """(K, n) the part of ``torque_error`` that is not dry friction, N·m or N."""
        return self.torque_error - self.friction_error

    @property
    def torque_scale(self) -> np.ndarray:
        """(n,) what the relative error is relative to: the effort limit, 1 N·m or N where unlimited."""
        return np.where(np.isfinite(self.effort_limits), self.effort_limits, 1.0)

    @property
    def worst(self) -> tuple[int, int]:
        """(sample, joint) of the largest |τ_MuJoCo − τ_law| relative to ``torque_scale``."""
        relative = np.abs(self.torque_error) / self.torque_scale
        k, j = np.unravel_index(int(np.argmax(relative)), relative.shape)
        return int(k), int(j)

    @property
    def max_torque_error(self) -> np.ndarray:
        """(n,) max |τ_MuJoCo − τ_law| per joint, N·m or N."""
        return np.abs(self.torque_error).max(axis=0)

    @property
    def max_torque_error_fraction(self) -> float:
        """max over samples and joints of |τ_MuJoCo − τ_law| / ``torque_scale``."""
        k, j = self.worst
        return float(abs(self.torque_error[k, j]) / self.torque_scale[j])

    @property
    def friction_share(self) -> np.ndarray:
        """(n,) the share of the model's Coulomb friction that MuJoCo's friction loss applied,
        mean over the samples where the model's is not 0 (NaN for joints without friction)."""
        moving = self.coulomb != 0
        applied = (self.coulomb + self.friction_error) / np.where(moving, self.coulomb, 1.0)
        counts = moving.sum(axis=0)
        share = np.full(counts.shape, np.nan)
        share[counts > 0] = (applied * moving).sum(axis=0)[counts > 0] / counts[counts > 0]
        return share

    def failures(self, torque_tolerance: float = DEFAULT_TORQUE_TOLERANCE) -> list[str]:
        """[] when |τ_MuJoCo − τ_law| ≤ torque_tolerance·(effort limit) everywhere, else the one line
        that names the worst sample and joint, and the cause: dry friction when the rest of the
        difference is within the tolerance, the law's τ otherwise."""
        if self.max_torque_error_fraction <= torque_tolerance:
            return []
        k, j = self.worst
        unit, friction = self.unit(j, "tau"), self.friction_error[k, j]
        head = (f"inverse replay: MuJoCo's effort differs from the law's by {self.torque_error[k, j]:+.4g} {unit} "
                f"({self.max_torque_error_fraction:.3g} of the effort limit, tolerance {torque_tolerance:g}) "
                f"{self._where(k, j)}")
        if (np.abs(self.frictionless_error) / self.torque_scale).max() <= torque_tolerance:
            coulomb = self.coulomb[k, j]
            fix = ("a sample within ε = 1 µs of a stop or reversal, where MuJoCo's friction is not saturated yet "
                   "(docs/replay.md)"
                   if self.friction == "coulomb" else
                   "replay with friction 'coulomb', which matches MuJoCo's friction loss to the model's")
            return [f"{head}: the difference is dry friction: MuJoCo's soft friction loss gives "
                    f"{coulomb + friction:+.4g} {unit} there against the model's Coulomb {coulomb:+.4g} {unit} "
                    f"({self.friction_share[j]:.3g} of it on average on that joint, friction {self.friction!r}); {fix}"]
        significant = abs(friction) > torque_tolerance * self.torque_scale[j]
        of_which = f" ({friction:+.4g} {unit} of it dry friction)" if significant else ""
        return [f"{head}{of_which}: the law's τ is not this arm's inverse dynamics (made for another model file, "
                "or its samples edited)"]

    def to_dict(self) -> dict[str, Any]:
        k, j = self.worst
        return {**super().to_dict(), "max_torque_error": self.max_torque_error.tolist(),
                "max_torque_error_fraction": self.max_torque_error_fraction,
                "max_friction_error": np.abs(self.friction_error).max(axis=0).tolist(),
                "friction_share": [None if np.isnan(v) else float(v) for v in self.friction_share],
                "worst": {"t": float(self.t[k]), "sample": k, "joint": self.joint_names[j]}}


@dataclass(frozen=True)
class TrackReplay(ReplaySeries):
    """A forward simulation following the law: ``tau`` is what the actuators applied
    (``qfrc_actuator``, after MuJoCo's clamping), ``tau_command`` what the controller asked.

    Extra attributes: ``controller`` ("pd" or "computed_torque"), ``kp``, ``kd`` (n,) the gains
    used (units in :class:`zonetraj.replay.track.TrackingGains`), ``timestep_s``, ``tau_command``
    (K, n), ``goal`` (n,) the law's last q, ``goal_tolerance`` (rad or m) and ``rest_tolerance``
    (rad/s or m/s) for ``at_goal``.
    """

    mode: ClassVar[ReplayMode] = "track"
    controller: str
    kp: np.ndarray
    kd: np.ndarray
    timestep_s: float
    tau_command: np.ndarray
    goal: np.ndarray
    goal_tolerance: float
    rest_tolerance: float

    @property
    def tracking_error(self) -> np.ndarray:
        """(K, n) q_law − q, rad or m."""
        return self.q_ref - self.q

    @property
    def saturated(self) -> np.ndarray:
        """(K, n) True where MuJoCo applied less than the command (a force, control or joint range)."""
        return np.abs(self.tau - self.tau_command) > SATURATION_RTOL * np.maximum(1.0, np.abs(self.tau_command))

    @property
    def saturated_time_s(self) -> float:
        """Time during which some joint's actuator was saturated, s (steps × timestep)."""
        return float(self.saturated[:-1].any(axis=1).sum() * self.timestep_s)

    @property
    def saturation_fraction(self) -> float:
        """The share of the replay's duration with some actuator saturated."""
        return self.saturated_time_s / self.metrics.duration_s

    @property
    def final_position_error(self) -> np.ndarray:
        """(n,) |goal − q| at the end, rad or m."""
        return np.abs(self.goal - self.q[-1])

    @property
    def final_speed(self) -> np.ndarray:
        """(n,) |q̇| at the end, rad/s or m/s."""
        return np.abs(self.qd[-1])

    @property
    def at_goal(self) -> bool:
        """The arm ended within goal_tolerance of the goal and slower than rest_tolerance."""
        return bool((self.final_position_error <= self.goal_tolerance).all()
                    and (self.final_speed <= self.rest_tolerance).all())

    def failures(self, track_tolerance: float = DEFAULT_TRACK_TOLERANCE) -> list[str]:
        """What failed, one line each naming the time and joint: tracking beyond ``track_tolerance``
        (rad or m), saturated actuators, and not ending at the goal at rest."""
        found = []
        error = np.abs(self.tracking_error)
        k, j = (int(i) for i in np.unravel_index(int(np.argmax(error)), error.shape))
        if error[k, j] > track_tolerance:
            found.append(f"track replay: the arm ran {error[k, j]:.4g} {self.unit(j, 'q')} from the law (tolerance "
                         f"{track_tolerance:g}) {self._where(k, j, 'step')}")
        saturated = self.saturated[:-1]  # the last sample's effort is never applied
        if saturated.any():
            k, j = (int(i[0]) for i in np.nonzero(saturated))
            found.append(f"track replay: the actuators saturated for {self.saturated_time_s:.4g} s "
                         f"({100 * self.saturation_fraction:.3g} % of the motion), first {self._where(k, j, 'step')}: "
                         "the law needs more effort than the model's force or control ranges give")
        if not self.at_goal:
            j = int(np.argmax(np.maximum(self.final_position_error / self.goal_tolerance,
                                         self.final_speed / self.rest_tolerance)))
            found.append(f"track replay: the arm ended {self.final_position_error[j]:.4g} {self.unit(j, 'q')} from the "
                         f"goal moving at {self.final_speed[j]:.4g} {self.unit(j, 'qd')} on joint "
                         f"{self.joint_names[j]!r} (tolerances {self.goal_tolerance:g} and {self.rest_tolerance:g})")
        return found

    def to_dict(self) -> dict[str, Any]:
        return {**super().to_dict(), "controller": self.controller, "kp": self.kp.tolist(), "kd": self.kd.tolist(),
                "timestep_s": self.timestep_s, "steps": int(self.t.size - 1),
                "saturated_time_s": self.saturated_time_s, "saturation_fraction": self.saturation_fraction,
                "saturation_fraction_per_joint": (self.saturated[:-1].mean(axis=0)).tolist(),
                "at_goal": self.at_goal, "final_position_error": self.final_position_error.tolist(),
                "final_speed": self.final_speed.tolist(), "goal_tolerance": self.goal_tolerance,
                "rest_tolerance": self.rest_tolerance}
