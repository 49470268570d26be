"""``plan``: a rest-to-rest motion between two configurations, inside (or outside) the zone.

Modes (:mod:`zonetraj.zone_modes`): ``inside`` keeps g(q) ≤ −margin at every collocation point
(and checks it on 10× denser samples); ``free`` ignores the zone; ``outside`` pushes the motion
through the zone's complement; ``naive`` is the unoptimized baseline — the straight line in
joint space with the smooth rest-to-rest time law q(t) = q₀ + (q₁ − q₀)(3σ² − 2σ³), σ = t/T, of
the given duration (or, with a free final time, the shortest duration within the limits); its
q̈ is linear in t, so the planner's motion representation holds it exactly.
Objectives: :mod:`zonetraj.objectives`. Transcription: :mod:`zonetraj.transcription`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from zonetraj.errors import InputError, SolverError
from zonetraj.limits import Limits
from zonetraj.motion import mechanical_energy_J
from zonetraj.objectives import NEEDS_DURATION, Objective
from zonetraj.plan_checks import at_limit, continuity, most_violated, violations
from zonetraj.plan_result import Knots, Plan, TimeLaw
from zonetraj.projection import project_into_zone
from zonetraj.robot import Robot
from zonetraj.spline import check_fractions, collocation_fractions
from zonetraj.transcription import FREE_TIME_BOUNDS_S, NLPProblem, solve
from zonetraj.zone_modes import MODES, ZONE_MODES, ZoneConstraint

# Violations (fractions of each constraint's scale, see plan_checks) accepted at the collocation
# points, and on the dense samples between them, where the polynomial τ(q(t)) may bulge
# slightly past a bound that holds at the points.
POINT_TOLERANCE = 1e-6
DENSE_TOLERANCE = 0.02


def _configuration(robot: Robot, value, what: str) -> np.ndarray:
    q = np.asarray(value, dtype=float)
    if q.shape != (robot.n,):
        raise InputError(f"{what} must have {robot.n} values ({', '.join(robot.joint_names)}), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise InputError(f"{what} {q} contains NaN or inf: give finite joint values")
    lo, hi = robot.bounds.T
    outside = [f"{name} = {v:.6g} not in [{a:.6g}, {b:.6g}]"
               for name, v, a, b in zip(robot.joint_names, q, lo, hi) if not a - 1e-9 <= v <= b + 1e-9]
    if outside:
        raise InputError(f"{what} is outside the joint box: {'; '.join(outside)}; give a configuration within the ranges")
    return np.clip(q, lo, hi)


def straight_line_knots(start: np.ndarray, goal: np.ndarray, duration_s: float, intervals: int) -> Knots:
    """The straight line from start to goal (n,) with the cubic rest-to-rest time law, as Knots."""
    sigma = np.linspace(0.0, 1.0, 2 * intervals + 1)[:, None]
    delta = (goal - start)[None, :]
    q = start + delta * (3 * sigma**2 - 2 * sigma**3)
    qd = delta * (6 * sigma - 6 * sigma**2) / duration_s
    qdd = delta * (6 - 12 * sigma) / duration_s**2
    return Knots(duration_s=duration_s, q=q[::2], qd=qd[::2], qdd=qdd[::2], qdd_mid=qdd[1::2])


def _limit_excess(robot: Robot, limits: Limits, knots: Knots, per_interval: int) -> float:
    t, q, qd, qdd = knots.sample(per_interval)
    tau = robot.dynamics.inverse(q, qd, qdd)
    groups = violations(robot, limits, t / knots.duration_s, q, qd, qdd, tau, None, q[0], q[-1])
    return max(groups["velocity"], groups["acceleration"], groups["effort"])


def shortest_naive_duration(robot: Robot, start: np.ndarray, goal: np.ndarray, limits: Limits,
                            intervals: int, per_interval: int) -> float:
    """The shortest T (s) for which the straight line stays within the limits on the
    dense samples (bisection to 0.1 %); SolverError when no T up to the free-time bound does."""
    slow, fast = FREE_TIME_BOUNDS_S[1], FREE_TIME_BOUNDS_S[0]
    excess = lambda T: _limit_excess(robot, limits, straight_line_knots(start, goal, T, intervals), per_interval)
    if excess(slow) > 0:
        raise SolverError(f"the straight line stays beyond the limits even at T = {slow:g} s (gravity alone "
                          "exceeds an effort limit): raise the effort limits or move the endpoints")
    while slow / fast > 1.001:
        middle = np.sqrt(slow * fast)
        slow, fast = (middle, fast) if excess(middle) <= 0 else (slow, middle)
    return float(slow)


def _zone_constraint(robot: Robot, zone, mode: str, start: np.ndarray, goal: np.ndarray, margin: float,
                     exit_fraction: float, penalty: float, project_endpoints: bool,
                     notes: list[str]) -> tuple[ZoneConstraint | None, np.ndarray, np.ndarray]:
    """The zone constraint of ``mode`` (None for free/naive) and the endpoints, projected if asked."""
    if mode not in ZONE_MODES:
        return None, start, goal
    if zone is None:
        raise InputError(f"mode {mode!r} needs a zone: pass zone= (zonetraj.zones.load_zone('DIR/zone.json')) "
                         "or use mode 'free' or 'naive'")
    if mode == "inside":
        endpoints = {"start": start, "goal": goal}
        shallow = {name: q for name, q in endpoints.items() if float(zone.g(q)) > -margin}
        if shallow and not project_endpoints:
            described = "; ".join(f"{name} {np.round(q, 6).tolist()}: g = {float(zone.g(q)):.4g}, "
                                  f"{float(zone.distance_outside(q)):.4g} outside it" for name, q in shallow.items())
            raise InputError(f"not inside the zone (with margin {margin:g}): {described}; move the endpoint(s) into "
                             "the zone or pass project_endpoints=True (--project-endpoints) to use the nearest zone point")
        for name, q in shallow.items():
            endpoints[name] = projected = project_into_zone(robot, zone, q, margin)
            notes.append(f"{name} projected into the zone: {np.round(q, 6).tolist()} -> "
                         f"{np.round(projected, 6).tolist()}")
        start, goal = endpoints["start"], endpoints["goal"]
        if zone.part(start) != zone.part(goal):
            raise InputError(f"start {np.round(start, 6).tolist()} and goal {np.round(goal, 6).tolist()} lie in "
                             "different connected parts of the zone, so no motion can stay inside it: choose "
                             "endpoints in one part (see the zone figure), raise alpha, or use mode 'free'")
    constraint = ZoneConstraint(zone=zone, mode=mode, margin=margin, exit_fraction=exit_fraction, penalty=penalty,
                                g_start=float(zone.g(start)), g_goal=float(zone.g(goal)))
    return constraint, start, goal


def plan(robot: Robot, start: np.ndarray, goal: np.ndarray, zone=None, mode: str = "inside",
         objective: str = "energy", *, duration_s: float | None = None, intervals: int = 50,
         limits: Limits | None = None, effort_weights: np.ndarray | None = None, energy_weight: float = 1.0,
         zone_margin: float = 5e-3, exit_fraction: float = 0.25, outside_penalty: float = 1000.0,
         regularization: float | None = None, project_endpoints: bool = False, guess: Plan | None = None,
         dense_per_interval: int = 10,
         ipopt_options: dict | None = None) -> Plan:
    """Plan a rest-to-rest motion of ``robot`` from ``start`` to ``goal`` (each (n,), rad or m).

    Args:
        zone: a ``zonetraj.zones.Zone`` (needed for modes ``inside`` and ``outside``).
        mode: ``inside`` | ``free`` | ``outside`` | ``naive`` (module docstring).
        objective: ``energy`` | ``effort`` | ``time`` | ``time_energy`` (:mod:`zonetraj.objectives`).
        duration_s: the final time T in s; None for a free final time (objectives ``time``,
            ``time_energy``, and ``naive``, which then takes the shortest feasible T).
        intervals: N, the number of spline intervals (2N+1 collocation points).
        limits: velocity/acceleration/effort limits (default ``Limits.for_robot(robot)``).
        zone_margin: how far inside (``inside``) or outside (``outside``) the zone the
            collocation points must be, in the units of g.
        exit_fraction: ``outside`` mode's ramp length as a fraction of T (:mod:`zonetraj.zone_modes`).
        outside_penalty: ρ of ``outside`` mode's exact penalty (:mod:`zonetraj.zone_modes`).
        regularization: weight of ∫Σ(q̈ᵢ/q̈_max,i)² dt in the solver's objective (default per
            objective, :mod:`zonetraj.objectives`); not part of ``objective_value``.
        project_endpoints: in ``inside`` mode, replace an endpoint outside the zone by the
            nearest zone point (in range-normalized joint coordinates) instead of raising.
        guess: a Plan whose motion warm-starts the solver (default: the naive straight line).
        dense_per_interval: samples per interval of the dense check and of ``Plan.dense``.

    Raises:
        InputError: bad configurations (wrong length, NaN, outside the joint box), options, or
            endpoints outside the zone in ``inside`` mode.
        SolverError: IPOPT did not converge, the result breaks a constraint beyond tolerance, or
            the naive motion breaks a limit; the message gives IPOPT's status and the
            most violated constraint group.
    """
    if mode not in MODES:
        raise InputError(f"mode {mode!r} is not one of {', '.join(MODES)}")
    if not (isinstance(intervals, (int, np.integer)) and intervals >= 2):
        raise InputError(f"intervals = {intervals!r} must be an integer ≥ 2")
    if duration_s is not None and not (np.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"duration {duration_s} s must be a positive finite number (or None for a free final time)")
    limits = limits if limits is not None else Limits.for_robot(robot)
    goal_objective = Objective.for_limits(objective, limits.effort, effort_weights=effort_weights,
                                          energy_weight=energy_weight, regularization=regularization)
    if duration_s is None and objective in NEEDS_DURATION and mode != "naive":
        raise InputError(f"objective {objective!r} needs a fixed duration (it falls towards 0 as T grows): "
                         "pass duration_s (--duration), or use objective 'time' or 'time_energy' for a free final time")
    if duration_s is not None and objective == "time":
        raise InputError("objective 'time' optimizes the duration: drop duration_s (use --free-time)")
    start = _configuration(robot, start, "start")
    goal = _configuration(robot, goal, "goal")
    if zone is not None and zone.n != robot.n:
        raise InputError(f"the zone is of an arm with {zone.n} joints, {robot.name} has {robot.n}: "
                         f"analyze {robot.name} and use its zone")
    notes: list[str] = []
    constraint, start, goal = _zone_constraint(robot, zone, mode, start, goal, zone_margin, exit_fraction,
                                               outside_penalty, project_endpoints, notes)
    settings = {"intervals": intervals, "free_time": duration_s is None, "limits": limits.to_dict(),
                "zone_margin": zone_margin, "exit_fraction": exit_fraction, "outside_penalty": outside_penalty,
                "effort_weights": goal_objective.effort_weights.tolist(), "energy_weight": energy_weight,
                "regularization": goal_objective.regularization,
                "transcription": "Hermite-Simpson collocation, piecewise-quadratic qdd integrated exactly (C2)"}

    naive_T = duration_s or shortest_naive_duration(robot, start, goal, limits, intervals, dense_per_interval)
    line = straight_line_knots(start, goal, naive_T, intervals)
    if mode == "naive":
        tau = _points_tau(robot, line)
        return _finish(robot, mode, goal_objective, start, goal, line, tau, zone, None, limits, dense_per_interval,
                       "not optimized", 0, 0.0, settings, notes)
    initial = _resample(guess.knots, intervals, duration_s) if guess is not None else line
    problem = NLPProblem(robot=robot, start=start, goal=goal, intervals=intervals, duration_s=duration_s,
                         limits=limits, objective=goal_objective, zone_constraint=constraint, guess=initial,
                         ipopt_options=ipopt_options or {})
    solution = solve(problem)
    if not solution.success:
        q, qd, qdd = _points(solution.knots)
        groups = violations(robot, limits, collocation_fractions(intervals), q, qd, qdd, solution.tau, constraint,
                            start, goal)
        groups["continuity"] = continuity(solution.knots)
        group, amount = most_violated(groups)
        active = at_limit(robot, limits, qd, qdd, solution.tau)
        raise SolverError(f"IPOPT failed ({solution.status}) after {solution.iterations} iterations; most violated "
                          f"constraint group: {group} ({amount:.3g}); at their limits: {', '.join(active) or 'none'}; "
                          "relax those limits, lengthen the duration or choose other endpoints")
    return _finish(robot, mode, goal_objective, start, goal, solution.knots, solution.tau, zone, constraint, limits,
                   dense_per_interval, solution.status, solution.iterations, solution.wall_time_s, settings, notes)


def _resample(knots: Knots, intervals: int, duration_s: float | None) -> Knots:
    """``knots``'s motion at ``intervals`` uniform intervals, stretched in time to ``duration_s`` if given."""
    T = duration_s or knots.duration_s
    _, q, qd, qdd = knots.evaluate(np.linspace(0, knots.duration_s, 2 * intervals + 1))
    ratio = knots.duration_s / T
    return Knots(duration_s=T, q=q[::2], qd=qd[::2] * ratio, qdd=qdd[::2] * ratio**2, qdd_mid=qdd[1::2] * ratio**2)


def _points(knots: Knots) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q̇, q̈) at the collocation points [knots, midpoints], each (2N+1, n)."""
    return knots.evaluate(collocation_fractions(knots.intervals) * knots.duration_s)[1:]


def _points_tau(robot: Robot, knots: Knots) -> np.ndarray:
    return robot.dynamics.inverse(*_points(knots))


def objective_value(robot: Robot, objective: Objective, knots: Knots) -> float:
    """The objective of the motion ``knots`` on its 4N+1 check points, τ from inverse dynamics."""
    _, q, qd, qdd = knots.evaluate(check_fractions(knots.intervals) * knots.duration_s)
    return objective.value(knots.duration_s, robot.dynamics.inverse(q, qd, qdd), qd)


def _finish(robot: Robot, mode: str, objective: Objective, start: np.ndarray, goal: np.ndarray, knots: Knots,
            tau: np.ndarray, zone, constraint: ZoneConstraint | None, limits: Limits, per_interval: int, status: str,
            iterations: int, wall_time_s: float, settings: dict, notes: list[str]) -> Plan:
    """Check the motion at its points and densely, and package it as a Plan (or raise SolverError)."""
    fractions = collocation_fractions(knots.intervals)
    q, qd, qdd = _points(knots)
    groups = violations(robot, limits, fractions, q, qd, qdd, tau, constraint, start, goal)
    groups["continuity"] = continuity(knots)
    t, dq, dqd, dqdd = knots.sample(per_interval)
    dtau = robot.dynamics.inverse(dq, dqd, dqdd)
    dense_groups = violations(robot, limits, t / knots.duration_s, dq, dqd, dqdd, dtau, constraint, start, goal)
    # The dense check of a hard zone bound is strict: g ≤ 0 without the margin.
    if constraint is not None and constraint.hard:
        strict = dataclasses.replace(constraint, margin=0.0)
        dense_groups["zone"] = float(strict.violation(t / knots.duration_s, dq).max())
    for label, checked, tolerance in (("collocation points", groups, POINT_TOLERANCE),
                                      ("dense samples", dense_groups, DENSE_TOLERANCE)):
        for group, amount in checked.items():
            allowed = POINT_TOLERANCE if group == "zone" else tolerance
            if amount > allowed:
                what = "the naive straight line" if mode == "naive" else f"the {mode} plan ({status})"
                fix = "lengthen the duration" if mode == "naive" else "raise intervals or zone_margin, or relax the limits"
                raise SolverError(f"{what} violates {group} by {amount:.3g} at the {label} "
                                  f"(tolerance {allowed:g}): {fix}")
    order = np.argsort(fractions, kind="stable")
    law = TimeLaw(t=fractions[order] * knots.duration_s, q=q[order], qd=qd[order], qdd=qdd[order], tau=tau[order])
    energy = mechanical_energy_J(t, dtau, dqd)
    return Plan(robot_name=robot.name, model_hash=robot.model_hash, joint_names=robot.joint_names, mode=mode,
                objective=objective.name, start=start, goal=goal, knots=knots, time_law=law,
                dense=TimeLaw(t=t, q=dq, qd=dqd, qdd=dqdd, tau=dtau), dense_per_interval=per_interval,
                objective_value=objective_value(robot, objective, knots), energy_J=energy, solver_status=status,
                iterations=iterations, wall_time_s=wall_time_s, max_violation=max(groups.values()),
                violations=groups, dense_violations=dense_groups,
                zone_time_fraction=None if zone is None else float(np.mean(zone.contains(dq))),
                settings=settings, notes=notes)
