"""Jerk-limited motion laws along a joint-space path, by Ruckig following a smoothed TOPPRA
reference (the community Ruckig has no intermediate waypoints offline: it tracks a moving
target instead). The scheme is :func:`ruckig_law`'s docstring; docs/laws.md has its reasons.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import ruckig

from zonetraj.errors import InputError, SolverError
from zonetraj.laws.interpolation import MIN_SPACING_FRACTION, JointPath, interpolate_path
from zonetraj.laws.law import MotionLaw, check_sample_period
from zonetraj.laws.options import DEFAULT_DEVIATION_TOLERANCE
from zonetraj.laws.time_optimal import DEFAULT_GRIDPOINTS, PathTiming, joint_motion, toppra_timing
from zonetraj.model.arguments import check_robot, robot_limits
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

RUCKIG_SLOWDOWN = 0.9
WINDOW_GROWTH = 1.5
MAX_WIDENINGS = 2
RUCKIG_MAX_ATTEMPTS = 30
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
                              "and positive", solver="ruckig", status=result.name, iterations=k)
        states.append((np.array(out.new_position), np.array(out.new_velocity), np.array(out.new_acceleration)))
        out.pass_to_input(inp)
        if j == last and result == ruckig.Result.Finished:
            q, qd, qdd = (np.array(x) for x in zip(*states))
            return q, qd, qdd, fallbacks
    raise SolverError(f"Ruckig did not reach the path's end within {100 * len(q_ref)} steps", solver="ruckig",
                      iterations=100 * len(q_ref))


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


def _check_finite_rates(limits: Limits) -> None:
    """InputError unless the velocity, acceleration and jerk limits are finite (Ruckig needs them)."""
    for name in ("velocity", "acceleration", "jerk"):
        if not np.all(np.isfinite(getattr(limits, name))):
            raise InputError(f"Ruckig needs finite {name} limits, got {getattr(limits, name)}: set them in Limits")


def _problems(law: MotionLaw, robot: Robot, limits: Limits, zone: ZoneLike | None, deviation: float,
              deviation_tolerance: float | None) -> tuple[list[str], bool]:
    """What keeps ``law`` from being returned — an effort limit, a joint range, the zone, or a
    ``deviation`` from the path over ``deviation_tolerance`` — and whether an effort limit is one."""
    report = law.check(robot, limits, zone)
    problems = [f.line() for f in report.failures() if f.name in ("effort limits", "joint ranges", "zone")]
    if deviation_tolerance is not None and deviation > deviation_tolerance:
        problems.append(f"deviation from the path {deviation:.4g} > tolerance {deviation_tolerance:.4g}")
    return problems, not report["effort limits"].ok


def _next_knobs(speed: float, widen: int, overloaded: bool, jerk_ratio: float) -> tuple[float, int]:
    """The reference speed and window widenings of the next attempt. A longer window lowers the
    reference's jumps in jerk and its peak accelerations (so efforts); past MAX_WIDENINGS the
    speed drops: efforts fall with it, and the path-curvature jerk p‴ṡ³ + 3p″ṡs̈ as speed³."""
    if widen < MAX_WIDENINGS:
        return speed, widen + 1
    if overloaded:
        return speed * RUCKIG_SLOWDOWN, 0
    return speed * min(RUCKIG_SLOWDOWN, 0.99 * max(jerk_ratio, 1.0) ** (-1 / 3)), 0


def ruckig_law(robot: Robot, path: np.ndarray, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3, *,
               gridpoints: int = DEFAULT_GRIDPOINTS, deviation_tolerance: float | None = DEFAULT_DEVIATION_TOLERANCE,
               progress: Callable[[str], None] | None = None) -> MotionLaw:
    """A jerk-limited motion law following the waypoints ``path`` (K, n), rest to rest.

    Scheme: a TOPPRA reference along the path (thinned by :func:`smoothest_path`) under
    :func:`reference_limits` (and the effort limits) is smoothed by a moving average of its path
    motion (:func:`smoothed_reference`; window max(a_ref/j_max), the time a joint needs to ramp
    up to the reference's acceleration) and then tracked by Ruckig (:func:`follow_reference`)
    under the true velocity, acceleration and jerk limits, so those hold exactly. A reference
    whose jerk is within the limits is followed to ~1e-6; one that is not makes the follower lag
    and cut corners, so the reference's jerk is checked before it is followed. Each failure — a
    reference jerk above the limit; a law over an effort limit, outside a joint range or the
    zone, or farther than ``deviation_tolerance`` (rad and m mixed; None: any) from the path —
    changes one knob and the law is made again: the window lengthens (× WINDOW_GROWTH, up to
    MAX_WIDENINGS times), then the reference slows (speed × RUCKIG_SLOWDOWN, or by the cube root
    of a jerk excess if that is more: path-curvature jerk scales as speed³) and the window
    restarts. ``deviation_tolerance`` also bounds the path smoothing (:func:`smoothest_path`,
    half of it). The law's largest joint-space distance from the faithful path is
    ``info["max_deviation"]``.

    Raises:
        InputError: bad path or options, or non-finite velocity/acceleration/jerk limits.
        SolverError: still violating after RUCKIG_MAX_ATTEMPTS slowdowns (the message names
            what), or the reference itself is infeasible (e.g. gravity alone exceeds an effort limit).
    """
    check_sample_period(dt)
    robot_limits(check_robot(robot), limits)
    _check_finite_rates(limits)
    faithful = interpolate_path(robot, path, zone)
    joint_path = smoothest_path(robot, path, zone, faithful,
                                0.5 * deviation_tolerance if deviation_tolerance is not None else 0.0)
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
            info = {"max_deviation": deviation, "reference_speed": speed, "reference_duration": reference.duration_s,
                    "smoothing_window": window, "attempts": attempt, "unsynchronized_steps": fallbacks,
                    "gridpoints": len(reference.s), "knots_inserted": joint_path.inserted,
                    "knots": len(joint_path.knots), "waypoint_distance": joint_path.waypoint_distance(path)}
            law = MotionLaw.from_samples(robot, (np.arange(len(q)) * dt, q, qd, qdd), method="ruckig", limits=limits,
                                         zone=zone, info=info)
            problems, overloaded = _problems(law, robot, limits, zone, deviation, deviation_tolerance)
            if not problems:
                return law
            problem = problems[0]
        speed, widen = _next_knobs(speed, widen, overloaded, jerk_ratio)
        if progress is not None:
            progress(f"ruckig: attempt {attempt}: {problem}; next: reference speed {speed:.3f}, "
                     f"window × {WINDOW_GROWTH ** widen:.3g}")
    raise SolverError(f"the Ruckig law still fails after {RUCKIG_MAX_ATTEMPTS} attempts (reference speed down to "
                      f"{speed / RUCKIG_SLOWDOWN:.3f}): {problem}; loosen the limits or the tolerance, or give a "
                      "smoother path or one farther from the boundary", solver="ruckig", iterations=RUCKIG_MAX_ATTEMPTS)
