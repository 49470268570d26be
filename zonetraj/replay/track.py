"""Track replay: MuJoCo simulates the arm following a motion law under feedback.

At the model's timestep h (``option/timestep``, or ``timestep_s``) the law is resampled
(:func:`~zonetraj.replay.resample.resample_law`) and each step runs ``mj_step1`` (positions,
velocities, the mass matrix at the current state), sets the controls, and ``mj_step2``
(actuation, constraints, integration with the model's integrator). The effort commanded is the
law's τ as feed-forward plus feedback on the error e = q_law − q (:class:`TrackingGains`); it
reaches the joints through the model's actuators (:class:`~zonetraj.replay.engine.Actuation`), so
MuJoCo clamps it to their force and control ranges, and what they applied is ``qfrc_actuator``.

MuJoCo's step is semi-implicit: q advances with the velocity at the step's end, so the velocity
in the state at t_k is the mean over the step before, the law's q̇ at t_k − h/2. The feedback
compares it with that (and the law's τ at t_k is the feed-forward): measured on a TOPPRA law of
rpr3 at h = 1 ms, the largest tracking error is 3.7e-5 rad against 2.0e-4 with q̇ at t_k, and the
arm ends 1.7e-6 rad from the goal against 2.0e-4. Its last velocity is then about |q̈|·h/2
(0.006 rad/s for a law braking at 4π rad/s²), which ``rest_tolerance`` allows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

import mujoco
import numpy as np

from zonetraj._core import checks
from zonetraj.errors import InputError, SolverError
from zonetraj.laws.law import MotionLaw
from zonetraj.model.robot import Robot
from zonetraj.replay.engine import Actuation, ReplayFriction, replay_model
from zonetraj.replay.inverse import check_law_fits
from zonetraj.replay.metrics import ReplayMetrics
from zonetraj.replay.resample import resample_law
from zonetraj.replay.results import DEFAULT_GOAL_TOLERANCE, DEFAULT_REST_TOLERANCE, TrackReplay
from zonetraj.zones.zone import ZoneLike

Controller = Literal["computed_torque", "pd"]
CONTROLLERS: tuple[str, ...] = get_args(Controller)
# The most steps a track replay simulates: 10⁶ (1000 s at MuJoCo's default 1 ms) take about 9 s
# on rpr3 (9 µs a step: track_replay of a 1.185 s TOPPRA law at timestep_s=1e-4, 0.10 s of CPU,
# on the idle 2-core machine of README) and about 0.7 GB of arrays for 7 joints; a timestep of
# 1e-9 s would ask for 10⁹ steps.
MAX_TRACK_STEPS = 10**6
_DIVERGED = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
             mujoco.mjtWarning.mjWARN_BADCTRL)


@dataclass(frozen=True)
class TrackingGains:
    """The feedback added to the law's feed-forward τ, with e = q_law − q and ė = q̇_law − q̇.

    - ``pd``: τ = τ_law + Kp e + Kd ė, Kp in N·m/rad (N/m), Kd in N·m·s/rad (N·s/m). Default
      Kp = m ω², Kd = 2ζω m per joint, m = M_ii (MuJoCo's, with armature) at the law's start:
      each joint alone is a critically damped oscillator of angular frequency ω.
    - ``computed_torque``: τ = τ_law + M(q)(Kp e + Kd ė), M MuJoCo's at the current state; Kp
      in 1/s², Kd in 1/s. Default Kp = ω², Kd = 2ζω: the error decays alike on every joint.

    ω = 2π·``bandwidth_hz`` (10 Hz) and ζ = ``damping_ratio`` (1); ``kp`` and ``kd`` (a scalar
    or (n,), in the controller's units) override them. The explicit feedback is stable while
    ω·h stays well below 1 (0.06 at 10 Hz and h = 1 ms). Computed torque is the default: on a
    coupled arm independent PD loops see M⁻¹'s coupling, and on chain7 the default PD loop
    fought itself into the force limits (saturated 67 % of a TOPPRA law), computed torque not.
    """

    controller: Controller = "computed_torque"
    bandwidth_hz: float = 10.0
    damping_ratio: float = 1.0
    kp: np.ndarray | float | None = None
    kd: np.ndarray | float | None = None

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise InputError(f"controller {self.controller!r} is not one of {', '.join(CONTROLLERS)}")
        for name in ("bandwidth_hz", "damping_ratio"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise InputError(f"{name} = {value} must be a positive number")
        for name in ("kp", "kd"):
            value = getattr(self, name)
            if value is not None and not (np.asarray(value).dtype.kind in "iuf" and np.all(np.isfinite(value))
                                          and np.all(np.asarray(value) >= 0)):
                raise InputError(f"{name} = {value} (--{name}) must be finite and ≥ 0")

    def resolve(self, mass_diagonal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Kp, Kd), each (n,), for an arm whose M has ``mass_diagonal`` (n,) at the law's start."""
        omega = 2 * np.pi * self.bandwidth_hz
        scale = mass_diagonal if self.controller == "pd" else np.ones_like(mass_diagonal)
        pick = lambda given, default: np.broadcast_to(np.asarray(default if given is None else given, float),
                                                      mass_diagonal.shape).copy()
        return pick(self.kp, scale * omega**2), pick(self.kd, scale * 2 * self.damping_ratio * omega)


def track_steps(law: MotionLaw, timestep_s: float) -> int:
    """The steps of a track replay of ``law`` at ``timestep_s`` (s): its duration rounded to
    whole steps, at least 1.

    Raises:
        InputError: more than MAX_TRACK_STEPS (the message gives the count and the smallest
            timestep allowed).
    """
    steps = max(1, round(law.duration_s / timestep_s))
    if steps > MAX_TRACK_STEPS:
        smallest = law.duration_s / MAX_TRACK_STEPS
        scale = 10.0 ** (math.floor(math.log10(smallest)) - 2)
        shown = math.ceil(smallest / scale) * scale  # 3 digits, rounded up: it gives at most the bound
        raise InputError(f"a timestep of {timestep_s:g} s gives {steps} steps over the law's {law.duration_s:g} s, "
                         f"more than MAX_TRACK_STEPS = {MAX_TRACK_STEPS}: give a timestep ≥ {shown:.3g} s "
                         "(--timestep, Python timestep_s)")
    return steps


def track_replay(robot: Robot, law: MotionLaw, gains: TrackingGains = TrackingGains(), *,
                 timestep_s: float | None = None, zone: ZoneLike | None = None,
                 goal_tolerance: float = DEFAULT_GOAL_TOLERANCE, rest_tolerance: float = DEFAULT_REST_TOLERANCE,
                 friction: ReplayFriction = "coulomb") -> TrackReplay:
    """Simulate ``robot`` (its MJCF, contacts off) following ``law`` from the law's first state,
    for the law's duration rounded to whole timesteps.

    Args:
        gains: the feedback (:class:`TrackingGains`).
        timestep_s: the simulation's step, s (default: the model's).
        zone: for the metrics' time in the zone.
        goal_tolerance, rest_tolerance: ``TrackReplay.at_goal`` holds when the arm ends within
            goal_tolerance (rad or m) of the law's last q, slower than rest_tolerance (/s).
        friction: MuJoCo's friction loss matched to the dynamics' Coulomb term ("coulomb"), which
            the law's feed-forward compensates, or as the file sets it ("file";
            :func:`~zonetraj.replay.engine.replay_model`).

    Raises:
        InputError: the law does not fit the arm, a joint has no actuator that maps efforts to
            controls, the model integrates with RK4 (which mj_step1/mj_step2 do not support), or
            the timestep makes more than MAX_TRACK_STEPS steps (:func:`track_steps`).
        SolverError: MuJoCo's simulation diverged (``status`` names MuJoCo's warning).
    """
    check_law_fits(robot, law)
    checks.instance(gains, TrackingGains, "gains", "make them with zonetraj.TrackingGains(…)")
    model = replay_model(robot, timestep_s, friction=friction)
    if model.opt.integrator == int(mujoco.mjtIntegrator.mjINT_RK4):
        raise InputError(f"{robot.name} integrates with RK4, which MuJoCo's mj_step1/mj_step2 (the controller reads "
                         "the state between them) do not support: set <option integrator=\"implicitfast\"/>")
    actuation = Actuation.of(robot, model)
    h = float(model.opt.timestep)
    steps = track_steps(law, h)
    t = law.t[0] + np.arange(steps + 1) * h
    q_ref, qd_ref, _, tau_ref = resample_law(law, t)
    qd_mean = resample_law(law, t - h / 2)[1]  # what the state's velocity is comparable with

    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = law.q[0], law.qd[0]
    mujoco.mj_forward(model, data)
    mass = np.zeros((robot.n, robot.n))
    mujoco.mj_fullM(model, data, mass)
    kp, kd = gains.resolve(np.diag(mass).copy())
    q, qd, tau, feedback = (np.empty((steps + 1, robot.n)) for _ in range(4))
    _simulate(model, data, actuation, gains.controller, kp, kd, q_ref, qd_mean, tau_ref, q, qd, tau, feedback)
    diverged = [w for w in _DIVERGED if data.warning[w].number]
    if diverged:
        raise SolverError(f"MuJoCo's simulation of {robot.name} diverged ({diverged[0].name}, "
                          f"{data.warning[diverged[0]].number} times): lower the gains or the timestep",
                          solver="mujoco", status=diverged[0].name)
    if gains.controller == "pd":
        feedback = kp * (q_ref - q) + kd * (qd_mean - qd)
    metrics = ReplayMetrics.of(t, q, qd, tau, robot.effort_limits, q_ref - q, zone)
    return TrackReplay(robot_name=robot.name, model_hash=robot.model_hash, joint_names=robot.joint_names,
                       joint_types=list(robot.joint_types), law_method=law.method,
                       effort_limits=robot.effort_limits.copy(), t=t, q_ref=q_ref, qd_ref=qd_ref, tau_ref=tau_ref,
                       q=q, qd=qd, tau=tau, metrics=metrics, friction=friction, controller=gains.controller, kp=kp,
                       kd=kd, timestep_s=h, tau_command=tau_ref + feedback, goal=law.q[-1].copy(),
                       goal_tolerance=goal_tolerance, rest_tolerance=rest_tolerance)


def _simulate(model: mujoco.MjModel, data: mujoco.MjData, actuation: Actuation, controller: Controller,
              kp: np.ndarray, kd: np.ndarray, q_ref: np.ndarray, qd_ref: np.ndarray, tau_ref: np.ndarray,
              q: np.ndarray, qd: np.ndarray, tau: np.ndarray, feedback: np.ndarray) -> None:
    """The stepping loop, following q_ref, qd_ref (the velocity the state's is compared with) and
    the feed-forward tau_ref (K, n); fills q, qd (the state at each step), tau (qfrc_actuator
    applied from it; at the last state, what would be) and, for computed torque, feedback (K, n).

    The controls are affine in the state, ctrl = c_τ·τ + c₀ + c_q·q + c_q̇·q̇
    (:meth:`Actuation.affine`); the parts that do not depend on the state are computed for all
    steps at once, so a step costs a few small array operations besides MuJoCo's own work."""
    c_tau, c0, c_q, c_qd = actuation.affine()
    qpos, qvel, applied, ctrl = data.qpos, data.qvel, data.qfrc_actuator, data.ctrl
    drives = actuation.actuator
    whole = np.array_equal(drives, np.arange(model.nu))  # then assign ctrl without fancy indexing
    last = len(q) - 1
    step1, step2, actuate = mujoco.mj_step1, mujoco.mj_step2, mujoco.mj_fwdActuation
    if controller == "pd":
        offset = c_tau * (tau_ref + kp * q_ref + kd * qd_ref) + c0  # (K, n)
        gain_q, gain_qd = c_q - c_tau * kp, c_qd - c_tau * kd

        def command(k: int) -> np.ndarray:
            return offset[k] + gain_q * qpos + gain_qd * qvel
    else:
        # Computed torque: ctrl = c_τ·(τ_ref + M(q)·a) + c₀ + c_q·q + c_q̇·q̇ with the feedback
        # acceleration a = Kp·(q_ref − q) + Kd·(q̇_ref − q̇), M·a by mj_mulM at the current state.
        wanted, offset = kp * q_ref + kd * qd_ref, c_tau * tau_ref + c0
        biased = bool(c_q.any() or c_qd.any())
        inertial = np.empty(len(kp))

        def command(k: int) -> np.ndarray:
            mujoco.mj_mulM(model, data, inertial, wanted[k] - kp * qpos - kd * qvel)
            feedback[k] = inertial
            value = offset[k] + c_tau * inertial
            return value + c_q * qpos + c_qd * qvel if biased else value
    for k in range(last + 1):
        step1(model, data)
        q[k], qd[k] = qpos, qvel
        if whole:
            ctrl[:] = command(k)
        else:
            ctrl[drives] = command(k)
        (step2 if k < last else actuate)(model, data)
        tau[k] = applied
