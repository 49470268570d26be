"""Time parameterization of a joint-space path: TOPPRA (time-optimal) and Ruckig (jerk-limited).

Both take the path as waypoints (K, n), interpolate it (:mod:`zonetraj.interpolation`: a C²
spline that stays in the joint ranges and the zone) and return a :class:`MotionLaw` sampled at
dt with τ from the arm's own inverse dynamics.

TOPPRA: velocity and acceleration limits, and the effort limits through toppra's joint-torque
constraint evaluated by ``robot.dynamics.inverse`` (batched, compiled). Grid rule: N =
max(``gridpoints``, 2·(knot intervals) + 1) points uniform in s. TOPPRA enforces its
constraints at the gridpoints only and overshoots between them (up to ~0.8 % in velocity at
100 points), so the limits handed to it are shrunk by ``margin`` (1 %), the sampled law is
checked against the true limits, and if it still exceeds one the grid is doubled (up to
MAX_GRIDPOINTS). On fine grids TOPPRA's path acceleration chatters between neighbouring
intervals, so a law can keep a last percent of overshoot however fine the grid: then the margin
is doubled (up to MAX_MARGIN) and the grid starts again; ``law.info["margin"]`` records the one used.

Ruckig: see :func:`ruckig_law`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np
import ruckig
import toppra
import toppra.algorithm
import toppra.constraint
from toppra.algorithm import ParameterizationReturnCode

from zonetraj.errors import InputError, SolverError
from zonetraj.interpolation import MIN_SPACING_FRACTION, JointPath, interpolate_path
from zonetraj.limits import Limits
from zonetraj.motion import MotionLaw, ZoneLike, sample_times
from zonetraj.robot import Robot

DEFAULT_GRIDPOINTS = 100
MAX_GRIDPOINTS = 6400
DEFAULT_MARGIN = 0.01
MAX_MARGIN = 0.08
# toppra's LP solver misbehaves with infinite bounds; "unlimited" becomes this.
_UNLIMITED = 1e9


class BatchedJointTorqueConstraint(toppra.constraint.JointTorqueConstraint):
    """toppra's joint-torque constraint with the inverse dynamics evaluated as one batch per
    coefficient (a, b, c) instead of one Python call per gridpoint; same equations:
    c = ID(p, 0, 0), a = ID(p, 0, p') − c, b = ID(p, p', p'') − c."""

    def __init__(self, inverse_batch: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
                 tau_lim: np.ndarray) -> None:
        super().__init__(inv_dyn=None, tau_lim=tau_lim, fs_coef=np.zeros(len(tau_lim)),
                         discretization_scheme=toppra.constraint.DiscretizationType.Interpolation)
        self.inverse_batch = inverse_batch

    def compute_constraint_params(self, path, gridpoints):
        if path.dof != self.get_dof():
            raise ValueError(f"constraint has {self.get_dof()} joints, the path {path.dof}")
        p, ps, pss = path(gridpoints), path(gridpoints, 1), path(gridpoints, 2)
        zero = np.zeros_like(p)
        c = self.inverse_batch(p, zero, zero)
        a = self.inverse_batch(p, zero, ps) - c
        b = self.inverse_batch(p, ps, pss) - c
        dof = self.get_dof()
        F = np.vstack([np.eye(dof), -np.eye(dof)])
        g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
        return toppra.constraint.canlinear_colloc_to_interpolate(a, b, c, F, g, None, None, gridpoints,
                                                                 identical=True)


@dataclass(frozen=True)
class PathTiming:
    """A parameterization s(t) of a path: gridpoints s_i with path speeds ṡ_i and constant
    path acceleration u_i on each grid interval (TOPPRA's solution)."""

    path: JointPath
    s: np.ndarray          # (N,)
    sd: np.ndarray         # (N,)
    t: np.ndarray          # (N,) time at each gridpoint, s
    u: np.ndarray          # (N-1,)

    @classmethod
    def from_speeds(cls, path: JointPath, s: np.ndarray, sd: np.ndarray) -> PathTiming:
        sd = np.maximum(sd, 0.0)
        ds = np.diff(s)
        mean_speed = sd[:-1] + sd[1:]
        if np.any(mean_speed <= 0):
            i = int(np.argmax(mean_speed <= 0))
            raise SolverError(f"TOPPRA stopped the motion between s = {s[i]:.4g} and {s[i + 1]:.4g}: the path "
                              "cannot be traversed there under the limits")
        t = np.concatenate([[0.0], np.cumsum(2 * ds / mean_speed)])
        return cls(path=path, s=s, sd=sd, t=t, u=(sd[1:] ** 2 - sd[:-1] ** 2) / (2 * ds))

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def parameter(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """t, s, ṡ, s̈ (M,) at period dt, the duration rounded up to whole periods by slowing
        the whole motion uniformly (:func:`~zonetraj.motion.sample_times`)."""
        t, slow = sample_times(self.duration, dt)
        tau = np.minimum(t * slow, self.duration)  # time in the TOPPRA solution
        i = np.clip(np.searchsorted(self.t, tau, side="right") - 1, 0, len(self.u) - 1)
        h = tau - self.t[i]
        s = np.clip(self.s[i] + self.sd[i] * h + 0.5 * self.u[i] * h ** 2, self.s[i], self.s[i + 1])
        sd = np.maximum(self.sd[i] + self.u[i] * h, 0.0) * slow
        s[-1], sd[-1] = self.s[-1], self.sd[-1] * slow
        return t, s, sd, self.u[i] * slow ** 2

    def sample(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """t (M,), q, q̇, q̈ (M, n) at period dt (see :meth:`parameter`)."""
        t, s, sd, sdd = self.parameter(dt)
        return (t, *joint_motion(self.path, s, sd, sdd))


def joint_motion(path: JointPath, s: np.ndarray, sd: np.ndarray,
                 sdd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇ = p′ṡ, q̈ = p′s̈ + p″ṡ² (M, n) along ``path`` for the path motion s, ṡ, s̈ (M,)."""
    ps, pss = path(s, 1), path(s, 2)
    return path(s), ps * sd[:, None], ps * sdd[:, None] + pss * (sd ** 2)[:, None]


def _bounds(values: np.ndarray) -> np.ndarray:
    finite = np.where(np.isinf(values), _UNLIMITED, values)
    return np.column_stack([-finite, finite])


def _constraints(robot: Robot, limits: Limits, scale: float) -> dict[str, toppra.constraint.Constraint]:
    constraints = {
        "velocity": toppra.constraint.JointVelocityConstraint(_bounds(limits.velocity * scale)),
        "acceleration": toppra.constraint.JointAccelerationConstraint(_bounds(limits.acceleration * scale)),
    }
    if np.isfinite(limits.effort).any():
        constraints["effort"] = BatchedJointTorqueConstraint(robot.dynamics.inverse, _bounds(limits.effort * scale))
    return constraints


def _toppra(path: JointPath, constraints: list, grid: np.ndarray) -> toppra.algorithm.TOPPRA:
    return toppra.algorithm.TOPPRA(constraints, path.spline, gridpoints=grid, solver_wrapper="seidel",
                                   parametrizer="ParametrizeConstAccel")


def _where(path: JointPath, grid: np.ndarray, i: int) -> str:
    q = np.array2string(path(grid[i:i + 1])[0], precision=4)
    return f"at s = {grid[i]:.4g} of {path.length:.4g} (q = {q})"


def _static_effort_problem(robot: Robot, path: JointPath, grid: np.ndarray, limits: Limits) -> str | None:
    """Why no speed can work if gravity alone exceeds an effort limit somewhere, else None."""
    zeros = np.zeros((len(grid), robot.n))
    static = np.abs(robot.dynamics.inverse(path(grid), zeros, zeros))
    over = static > limits.effort
    if not over.any():
        return None
    i, j = np.unravel_index(int(np.argmax(over)), over.shape)
    return (f"effort limit of joint {j + 1} ({limits.effort[j]:.4g}) is below the static (gravity) effort "
            f"{static[i, j]:.4g} {_where(path, grid, i)}: no speed can hold it; raise the limit or move the path")


def _explain_uncontrollable(path: JointPath, constraints: dict, grid: np.ndarray, controllable: np.ndarray | None,
                            status: str) -> str:
    """Where TOPPRA's backward pass lost every controllable velocity. (At rest every limit is
    met once the static efforts are — checked before — so a failure here is TOPPRA's own
    reachability pass, and the place it breaks is the useful fact.)"""
    limits = " + ".join(constraints)
    if controllable is None or not np.isnan(controllable).any():
        return f"TOPPRA status {status} with {len(grid)} gridpoints under the {limits} limits; try a smoother path"
    i = int(np.nonzero(np.isnan(controllable).any(axis=1))[0].max())
    return (f"TOPPRA status {status}: no path speed {_where(path, grid, i)} can be brought to rest at the end "
            f"under the {limits} limits; smooth the path there or relax those limits")


def toppra_timing(robot: Robot, path: JointPath, limits: Limits, *, gridpoints: int = DEFAULT_GRIDPOINTS,
                  margin: float = DEFAULT_MARGIN) -> PathTiming:
    """TOPPRA's time-optimal rest-to-rest timing of ``path`` under ``limits`` shrunk by ``margin``.

    Raises:
        SolverError: the path is infeasible; the message names the constraint and where.
    """
    if limits.velocity.shape != (robot.n,):
        raise InputError(f"limits are for {limits.velocity.size} joints, {robot.name} has {robot.n}")
    if not 0 <= margin < 1:
        raise InputError(f"margin {margin} must be in [0, 1): the share the limits given to TOPPRA are shrunk by")
    n_grid = max(int(gridpoints), 2 * (len(path.s_knots) - 1) + 1)
    grid = np.linspace(0.0, path.length, n_grid)
    if np.isfinite(limits.effort).any() and (problem := _static_effort_problem(robot, path, grid, limits)):
        raise SolverError(f"TOPPRA found no feasible timing: {problem}")
    constraints = _constraints(robot, limits, 1.0 - margin)
    algorithm = _toppra(path, list(constraints.values()), grid)
    try:
        _, sd, _, controllable = algorithm.compute_parameterization(0.0, 0.0, return_data=True)
        status = algorithm.problem_data.return_code.name
    except ZeroDivisionError:  # toppra's seidel LP on a degenerate empty set
        sd, controllable, status = None, None, "LP division by zero"
    if status != ParameterizationReturnCode.Ok.name or sd is None or np.isnan(sd).any():
        raise SolverError("TOPPRA found no feasible timing: "
                          + _explain_uncontrollable(path, constraints, grid, controllable, status))
    return PathTiming.from_speeds(path, grid, sd)


KINEMATIC_AND_EFFORT = ("velocity limits", "acceleration limits", "effort limits")


def toppra_law(robot: Robot, path: np.ndarray, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3, *,
               gridpoints: int = DEFAULT_GRIDPOINTS, margin: float = DEFAULT_MARGIN) -> MotionLaw:
    """The time-optimal motion law along the waypoints ``path`` (K, n), rest to rest.

    Args:
        limits: velocity, acceleration and effort limits (jerk is not limited by TOPPRA).
        zone: if given, the interpolated path is kept inside it (and the law is checked).
        dt: sample period, s.
        gridpoints: the smallest TOPPRA grid (see the module docstring for the rule).
        margin: share by which the limits given to TOPPRA are shrunk.

    Raises:
        InputError: bad path or options, or the path cannot be interpolated inside the zone.
        SolverError: TOPPRA infeasible (which limit, where), or the limits still exceeded
            between gridpoints at MAX_GRIDPOINTS.
    """
    _check_dt(dt)
    joint_path = interpolate_path(robot, path, zone)
    n_grid, used_margin = gridpoints, margin
    while True:
        timing = toppra_timing(robot, joint_path, limits, gridpoints=n_grid, margin=used_margin)
        law = MotionLaw.from_samples(robot, *timing.sample(dt), method="toppra", limits=limits, zone=zone,
                                     info={"gridpoints": len(timing.s), "margin": used_margin,
                                           "knots_inserted": joint_path.inserted,
                                           "waypoint_distance": joint_path.waypoint_distance(path),
                                           "unrounded_duration": timing.duration})
        report = law.check(robot, limits, zone)
        over = [f for f in report.findings if f.name in KINEMATIC_AND_EFFORT and not f.ok]
        if not over:
            _raise_on_geometry(report)
            return law
        if 2 * len(timing.s) <= MAX_GRIDPOINTS:
            n_grid = 2 * len(timing.s)
        elif 2 * used_margin <= MAX_MARGIN:
            # TOPPRA's path acceleration chatters on fine grids, so refining alone may never
            # clear the last percent between gridpoints: shrink the limits it sees instead.
            n_grid, used_margin = gridpoints, 2 * used_margin
        else:
            raise SolverError(f"TOPPRA's law exceeds a limit between gridpoints even with {len(timing.s)} "
                              f"gridpoints and a margin of {used_margin:g}: {over[0].line()}")


def _raise_on_geometry(report) -> None:
    for name in ("joint ranges", "zone"):
        if name in [f.name for f in report.findings] and not report[name].ok:
            raise SolverError(f"the sampled law leaves {name} between the interpolation's check points: "
                              f"{report[name].line()}; give a denser path")


def _check_dt(dt: float) -> None:
    if not (np.isfinite(dt) and 0 < dt <= 0.1):
        raise InputError(f"sample period dt = {dt} s must be in (0, 0.1] (controllers run at 1–10 ms)")


# ---------------------------------------------------------------------------------------- Ruckig
RUCKIG_SLOWDOWN = 0.9
WINDOW_GROWTH = 1.5
MAX_WIDENINGS = 2
RUCKIG_MAX_ATTEMPTS = 30
# Largest joint-space distance (rad and m mixed) the Ruckig law may keep from the path by default.
DEFAULT_DEVIATION_TOLERANCE = 1e-3
# How many times the waypoint spacing may double to smooth the path Ruckig follows.
SMOOTHING_DOUBLINGS = 4
_RUCKIG_OK = (ruckig.Result.Working, ruckig.Result.Finished)


def reference_limits(limits: Limits, speed: float) -> Limits:
    """Limits for the TOPPRA reference a jerk-limited follower can track at ``speed`` (0, 1]:
    accelerations speed²·a_max (at most √(j_max·v_max), so that braking fits), velocities
    speed·v_max but low enough that a state at the reference's (v, a) can still stop
    accelerating within v_max: v ≤ v_max − a²/(2 j_max), the condition Ruckig puts on targets."""
    acceleration = np.minimum(speed ** 2 * limits.acceleration, np.sqrt(limits.jerk * limits.velocity))
    velocity = np.minimum(speed * limits.velocity, limits.velocity - acceleration ** 2 / (2 * limits.jerk))
    return replace(limits, velocity=velocity * (1 - 1e-6), acceleration=acceleration)


def moving_average(values: np.ndarray, window: int, before: float, after: float) -> np.ndarray:
    """The moving average over ``window`` samples of ``values`` (M,) held at ``before`` before
    the start and ``after`` after the end: (M + window,), from the all-``before`` average to the
    all-``after`` one (so a smoothed motion starts and ends exactly at rest)."""
    padded = np.concatenate([np.full(window, before), values, np.full(window, after)])
    return np.convolve(padded, np.full(window, 1.0 / window), mode="valid")[:-1]


def smoothed_reference(path: JointPath, timing: PathTiming, window: float,
                       dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """TOPPRA's path motion s(t) averaged over a sliding ``window`` (s), as joint motion q, q̇,
    q̈ (M, n).

    TOPPRA's s̈ is bang-bang: its jumps would need infinite jerk. The moving average of s(t)
    keeps the motion on the path (only its timing changes, ``window`` seconds longer) and turns
    each jump Δs̈ into a ramp of slope Δs̈/window.
    """
    _, s, sd, sdd = timing.parameter(dt)
    samples = max(1, math.ceil(window / dt - 1e-9))
    return joint_motion(path, moving_average(s, samples, s[0], s[-1]), moving_average(sd, samples, 0.0, 0.0),
                        moving_average(sdd, samples, 0.0, 0.0))


def follow_reference(q_ref: np.ndarray, qd_ref: np.ndarray, qdd_ref: np.ndarray, limits: Limits,
                     dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Ruckig tracking a moving target: at every period the target is the reference's state at
    the next sample (position, velocity, acceleration; at rest once the reference ends) and one
    jerk-limited step is taken towards it, until the final state is reached. Target states are
    clipped to what Ruckig accepts (|a| ≤ a_max, |v| ≤ v_max − a²/(2 j_max)).

    q_ref, qd_ref, qdd_ref: (M, n) reference at period dt. Returns q, q̇, q̈ (N, n) starting at
    the reference's first position at rest, and how many steps needed Ruckig's unsynchronized
    fallback (time synchronization can fail numerically on the last micrometres).
    """
    n = q_ref.shape[1]
    otg = ruckig.Ruckig(n, dt)
    inp, out = ruckig.InputParameter(n), ruckig.OutputParameter(n)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (limits.velocity.tolist(), limits.acceleration.tolist(),
                                                            limits.jerk.tolist())
    inp.current_position, inp.current_velocity, inp.current_acceleration = q_ref[0].tolist(), [0.0] * n, [0.0] * n
    target_acc = np.clip(qdd_ref, -limits.acceleration, limits.acceleration) * (1 - 1e-9)
    target_acc[-1] = 0.0
    speed_room = (limits.velocity - target_acc ** 2 / (2 * limits.jerk)) * (1 - 1e-9)
    target_vel = np.clip(qd_ref, -speed_room, speed_room)
    states = [(q_ref[0], np.zeros(n), np.zeros(n))]
    last = len(q_ref) - 1
    fallbacks = 0
    for k in range(1, 100 * len(q_ref)):
        j = min(k, last)
        inp.target_position, inp.target_velocity = q_ref[j].tolist(), target_vel[j].tolist()
        inp.target_acceleration = target_acc[j].tolist()
        try:
            result = otg.update(inp, out)
        except ruckig.RuckigError:
            inp.synchronization = ruckig.Synchronization.No
            result = otg.update(inp, out)
            inp.synchronization = ruckig.Synchronization.Time
            fallbacks += 1
        if result not in _RUCKIG_OK:
            raise SolverError(f"Ruckig failed with status {result.name} at step {k}: check that the limits are finite "
                              "and positive")
        states.append((np.array(out.new_position), np.array(out.new_velocity), np.array(out.new_acceleration)))
        out.pass_to_input(inp)
        if j == last and result == ruckig.Result.Finished:
            q, qd, qdd = (np.array(x) for x in zip(*states))
            return q, qd, qdd, fallbacks
    raise SolverError(f"Ruckig did not reach the path's end within {100 * len(q_ref)} steps")


def smoothest_path(robot: Robot, path: np.ndarray, zone: ZoneLike | None, faithful: JointPath,
                   budget: float) -> JointPath:
    """The coarsest thinning of the waypoints (spacing MIN_SPACING_FRACTION × 2^k, k ≤
    SMOOTHING_DOUBLINGS) whose path stays within ``budget`` (joint-space distance) of the
    ``faithful`` path and inside the ranges and the zone. A spline through fewer knots has far
    smaller third derivatives, and the path-curvature jerk p‴ṡ³ is what slows a jerk-limited law."""
    best = faithful
    probe = faithful(np.linspace(0.0, faithful.length, 2001))
    for k in range(1, SMOOTHING_DOUBLINGS + 1):
        try:
            candidate = interpolate_path(robot, path, zone, spacing_fraction=MIN_SPACING_FRACTION * 2 ** k)
        except InputError:
            break  # too coarse to stay inside: keep the last that did
        dense = candidate(np.linspace(0.0, candidate.length, 2001))
        if max(candidate.deviation(probe).max(), faithful.deviation(dense).max()) > budget:
            break
        best = candidate
    return best


def ruckig_law(robot: Robot, path: np.ndarray, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3, *,
               gridpoints: int = DEFAULT_GRIDPOINTS, tolerance: float | None = DEFAULT_DEVIATION_TOLERANCE,
               progress: Callable[[str], None] | None = None) -> MotionLaw:
    """A jerk-limited motion law following the waypoints ``path`` (K, n), rest to rest.

    Scheme: a TOPPRA reference along the path (thinned by :func:`smoothest_path`) under
    :func:`reference_limits` (and the effort limits) is smoothed by a moving average of its path motion (:func:`smoothed_reference`;
    window max(a_ref/j_max), the time a joint needs to ramp up to the reference's acceleration)
    and then tracked by Ruckig (:func:`follow_reference`) under the true velocity,
    acceleration and jerk limits, so those hold exactly. A reference whose jerk is within the
    limits is followed to ~1e-6; one that is not makes the follower lag and cut corners, so
    the reference's jerk is checked before it is followed. Each failure — a reference jerk
    above the limit; a law over an effort limit, outside a joint range or the zone, or farther
    than ``tolerance`` (rad and m mixed; None: any) from the path — changes one knob and the law
    is made again: the window lengthens (× WINDOW_GROWTH, up to MAX_WIDENINGS times), then the
    reference slows (speed × RUCKIG_SLOWDOWN, or by the cube root of a jerk excess if that is
    more: path-curvature jerk scales as speed³) and the window restarts. ``tolerance`` also
    bounds the path smoothing (:func:`smoothest_path`, half of it). The law's largest
    joint-space distance from the faithful path is ``info["max_deviation"]``.

    Raises:
        InputError: bad path or options, or non-finite velocity/acceleration/jerk limits.
        SolverError: still violating after RUCKIG_MAX_ATTEMPTS slowdowns (the message names
            what), or the reference itself is infeasible (e.g. gravity alone exceeds an effort limit).
    """
    _check_dt(dt)
    for name in ("velocity", "acceleration", "jerk"):
        if not np.all(np.isfinite(getattr(limits, name))):
            raise InputError(f"Ruckig needs finite {name} limits, got {getattr(limits, name)}: set them in Limits")
    faithful = interpolate_path(robot, path, zone)
    joint_path = smoothest_path(robot, path, zone, faithful, 0.5 * tolerance if tolerance is not None else 0.0)
    speed, widen = 1.0, 0
    for attempt in range(1, RUCKIG_MAX_ATTEMPTS + 1):
        tracked = reference_limits(limits, speed)
        reference = toppra_timing(robot, joint_path, tracked, gridpoints=gridpoints)
        window = max(dt, float(np.max(tracked.acceleration / limits.jerk))) * WINDOW_GROWTH ** widen
        q_ref, qd_ref, qdd_ref = smoothed_reference(joint_path, reference, window, dt)
        jerk_ratio = float(np.max(np.abs(np.diff(qdd_ref, axis=0)) / dt / limits.jerk))
        if jerk_ratio > 1.0:
            problem, overloaded = f"the smoothed reference needs {jerk_ratio:.3g}× the jerk limit", False
        else:
            q, qd, qdd, fallbacks = follow_reference(q_ref, qd_ref, qdd_ref, limits, dt)
            deviation = float(faithful.deviation(q).max())
            law = MotionLaw.from_samples(robot, np.arange(len(q)) * dt, q, qd, qdd, method="ruckig", limits=limits,
                                         zone=zone, info={"max_deviation": deviation, "reference_speed": speed,
                                                          "reference_duration": reference.duration,
                                                          "smoothing_window": window, "attempts": attempt,
                                                          "unsynchronized_steps": fallbacks,
                                                          "gridpoints": len(reference.s),
                                                          "knots_inserted": joint_path.inserted,
                                                          "knots": len(joint_path.knots),
                                                          "waypoint_distance": joint_path.waypoint_distance(path)})
            report = law.check(robot, limits, zone)
            overloaded = not report["effort limits"].ok
            problems = [f.line() for f in report.failures() if f.name in ("effort limits", "joint ranges", "zone")]
            if tolerance is not None and deviation > tolerance:
                problems.append(f"deviation from the path {deviation:.4g} > tolerance {tolerance:.4g}")
            if not problems:
                return law
            problem = problems[0]
        # A longer window lowers the reference's jumps in jerk and its peak accelerations (so
        # efforts); past MAX_WIDENINGS the speed drops: efforts fall with it, and the
        # path-curvature jerk p‴ṡ³ + 3p″ṡs̈ as speed³.
        if widen < MAX_WIDENINGS:
            widen += 1
        elif overloaded:
            speed, widen = speed * RUCKIG_SLOWDOWN, 0
        else:
            speed *= min(RUCKIG_SLOWDOWN, 0.99 * max(jerk_ratio, 1.0) ** (-1 / 3))
            widen = 0
        if progress is not None:
            progress(f"ruckig: attempt {attempt}: {problem}; next: reference speed {speed:.3f}, "
                     f"window × {WINDOW_GROWTH ** widen:.3g}")
    raise SolverError(f"the Ruckig law still fails after {RUCKIG_MAX_ATTEMPTS} attempts (reference speed down to "
                      f"{speed / RUCKIG_SLOWDOWN:.3f}): {problem}; loosen the limits or the tolerance, or give a "
                      "smoother path or one farther from the boundary")
