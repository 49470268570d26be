"""The planner's NLP: Hermite–Simpson collocation with exact kinematics, solved by IPOPT via CasADi Opti.

Transcription. The arm is fully actuated, so the dynamics are algebraic in the motion:
τ = inverse(q, q̇, q̈). The motion (:mod:`zonetraj.spline`) has q̈ piecewise quadratic through
its values at the knots and interval midpoints — Hermite–Simpson's collocation points, 2N+1 of
them on N uniform intervals of h = T/N — and q̇, q its exact integrals. Decision variables:
q_k, q̇_k, q̈_k at the knots, q̈ at the midpoints, τ at every collocation point, and T when the
final time is free. Constraints: continuity of q and q̇ at each knot (the collocation defects,
here exact integrals of the quadratic q̈, so Simpson's rule for q̇); the dynamics
τ = inverse(q, q̇, q̈) at every collocation point (SX-expanded); effort and zone bounds at the
collocation points and at the quarter points between them; joint range, velocity and
acceleration bounds on the Bernstein coefficients of each interval's polynomials
(:func:`zonetraj.spline.bernstein`), which are linear in the variables and make those bounds
hold on the whole motion, not only at points. The objective's integral is Simpson's rule over
the collocation points.

Why this form of Hermite–Simpson: q̈ as the control keeps the dynamics an explicit inverse-dynamics
evaluation (no mass-matrix solve in the NLP), and integrating the quadratic q̈ exactly (rather
than interpolating q by a cubic, as textbook Hermite–Simpson does) makes q, q̇, q̈ one consistent
C² motion: the dense check of the result between collocation points checks the very motion that
was optimized, τ is continuous, and the motion has no more freedom between points than the
three q̈ values the constraints see (a quintic spline with free knot accelerations was tried
first: IPOPT exploited its wiggle between the points, 35× over the acceleration limit there).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from zonetraj import spline
from zonetraj.limits import Limits
from zonetraj.objectives import Objective, simpson_weights
from zonetraj.plan_result import Knots
from zonetraj.robot import Robot
from zonetraj.zone_modes import ZoneConstraint

# Range of a free final time, s.
FREE_TIME_BOUNDS_S = (1e-2, 1e3)

IPOPT_OPTIONS = {"sb": "yes", "print_level": 0, "tol": 1e-8, "constr_viol_tol": 1e-8, "max_iter": 1000,
                 "mu_strategy": "adaptive"}
ACCEPTED_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class NLPProblem:
    """One planning NLP. Arrays: start, goal (n,); ``duration_s`` None for a free final time."""

    robot: Robot
    start: np.ndarray
    goal: np.ndarray
    intervals: int
    duration_s: float | None
    limits: Limits
    objective: Objective
    zone_constraint: ZoneConstraint | None
    guess: Knots
    ipopt_options: dict = field(default_factory=dict)


@dataclass(frozen=True)
class NLPSolution:
    """The solver's values: ``knots``, ``tau`` (2N+1, n) at [knots, midpoints], and its report."""

    knots: Knots
    tau: np.ndarray
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    objective_value: float


def collocation_fractions(intervals: int) -> np.ndarray:
    """(2N+1,) time fractions t/T of the points ordered [knots 0…N, midpoints 0…N−1]."""
    return np.concatenate([np.arange(intervals + 1), np.arange(intervals) + 0.5]) / intervals


def check_fractions(intervals: int) -> np.ndarray:
    """(4N+1,) time fractions of the zone's check points: the collocation points, then the
    quarter points (s = ¼ of every interval, then s = ¾ of every interval)."""
    quarter = np.arange(intervals)
    return np.concatenate([collocation_fractions(intervals), (quarter + 0.25) / intervals,
                           (quarter + 0.75) / intervals])


def quarter_simpson_weights(intervals: int) -> np.ndarray:
    """(4N+1,) composite Simpson weights ×(12/h) on step h/4 for the points of :func:`check_fractions`."""
    knots = np.full(intervals + 1, 2.0)
    knots[[0, -1]] = 1.0
    return np.concatenate([knots, np.full(intervals, 2.0), np.full(2 * intervals, 4.0)])


def _bounded(opti: ca.Opti, lower: np.ndarray, values: ca.MX, upper: np.ndarray) -> None:
    """lower ≤ values ≤ upper row by row ((n,) bounds on an (n, K) matrix), skipping unbounded rows."""
    for i in range(values.shape[0]):
        if np.isfinite(upper[i]) or np.isfinite(lower[i]):
            opti.subject_to(opti.bounded(lower[i], values[i, :], upper[i]))


class Transcription:
    """The NLP of one :class:`NLPProblem`, built once and solvable repeatedly (for benchmarks)."""

    def __init__(self, problem: NLPProblem) -> None:
        self.problem = p = problem
        n, N = p.robot.n, p.intervals
        dyn = p.robot.dynamics
        opti = self.opti = ca.Opti()
        self.Q, self.V, self.A = (opti.variable(n, N + 1) for _ in range(3))
        self.A_mid = opti.variable(n, N)
        self.Tau = opti.variable(n, 2 * N + 1)
        self.T = opti.variable() if p.duration_s is None else ca.MX(p.duration_s)
        h = self.T / N
        data = [self.Q[:, :-1], h * self.V[:, :-1], h**2 * self.A[:, :-1], h**2 * self.A_mid, h**2 * self.A[:, 1:]]
        combine = lambda s, r: sum(float(w) * d for w, d in zip(spline.basis(s, r), data)) / h**r
        opti.subject_to(self.Q[:, 1:] == combine(1.0, 0))
        opti.subject_to(self.V[:, 1:] == combine(1.0, 1))
        q = ca.horzcat(self.Q, combine(0.5, 0))
        qd = ca.horzcat(self.V, combine(0.5, 1))
        qdd = ca.horzcat(self.A, self.A_mid)
        points = 2 * N + 1

        opti.subject_to(dyn.inverse_function.map(points)(q, qd, qdd) - self.Tau == 0)
        opti.subject_to(self.Q[:, 0] == p.start)
        opti.subject_to(self.Q[:, N] == p.goal)
        opti.subject_to(self.V[:, 0] == 0)
        opti.subject_to(self.V[:, N] == 0)
        # Kinematic bounds on each interval's Bernstein coefficients hold on the whole interval.
        lo, hi = p.robot.bounds.T
        # The first and last coefficients are the knot values: simple bounds on the variables.
        for r, (knots, lower, upper) in enumerate([(self.Q, lo, hi), (self.V, -p.limits.velocity, p.limits.velocity),
                                                   (self.A, -p.limits.acceleration, p.limits.acceleration)]):
            _bounded(opti, lower, knots, upper)
            interior = ca.horzcat(*[sum(float(w) * d for w, d in zip(row, data)) / h**r
                                    for row in spline.bernstein(r)[1:-1]])
            _bounded(opti, lower, interior, upper)
        # Effort and zone are nonlinear: bounded at the collocation points and at the quarter
        # points between them, which keeps the motion from bulging past them in between.
        quarters = [ca.horzcat(combine(0.25, r), combine(0.75, r)) for r in range(3)]
        _bounded(opti, -p.limits.effort, self.Tau, p.limits.effort)
        _bounded(opti, -p.limits.effort, dyn.inverse_function.map(2 * N)(*quarters), p.limits.effort)
        if p.duration_s is None:
            opti.subject_to(opti.bounded(FREE_TIME_BOUNDS_S[0], self.T, FREE_TIME_BOUNDS_S[1]))
        penalty = 0
        if p.zone_constraint is not None:
            zone = p.zone_constraint
            lower, upper = zone.bounds(check_fractions(N))
            g = zone.g_function(n).map(4 * N + 1)(ca.horzcat(q, quarters[0])).T
            if zone.mode == "inside":
                opti.subject_to(g <= upper)
            else:
                # Soft: depth σ below the ramp costs ρ·∫σ dt (Simpson on the quarter points).
                self.Sigma = opti.variable(4 * N + 1)
                opti.subject_to(g >= lower - self.Sigma)
                opti.subject_to(self.Sigma >= 0)
                penalty = zone.penalty * h / 12 * ca.dot(ca.DM(quarter_simpson_weights(N)), self.Sigma)

        weights = simpson_weights(N)
        acc_scale = np.where(np.isfinite(p.limits.acceleration), p.limits.acceleration, 1.0)
        regularization = p.objective.regularization * h / 6 * ca.sum2(ca.sum1((qdd / acc_scale) ** 2) * weights[None, :])
        objective = p.objective
        stage = ca.MX.zeros(1, points)
        if objective.power_weight:
            # |τᵢq̇ᵢ| = pᵢ⁺ + pᵢ⁻ at the optimum, with τᵢq̇ᵢ = pᵢ⁺ − pᵢ⁻ and pᵢ^± ≥ 0.
            self.P_plus, self.P_minus = opti.variable(n, points), opti.variable(n, points)
            opti.subject_to(self.Tau * qd == self.P_plus - self.P_minus)
            opti.subject_to(ca.vec(self.P_plus) >= 0)
            opti.subject_to(ca.vec(self.P_minus) >= 0)
            stage = stage + objective.power_weight * ca.sum1(self.P_plus + self.P_minus)
        if objective.uses_effort:
            stage = stage + ca.sum1(ca.DM(objective.effort_weights) * self.Tau**2)
        self.cost = objective.time_weight * self.T + h / 6 * ca.mtimes(stage, ca.DM(weights))
        opti.minimize(self.cost + penalty + regularization)
        plugin = {"expand": True, "print_time": False, "detect_simple_bounds": True}
        opti.solver("ipopt", plugin, {**IPOPT_OPTIONS, **p.ipopt_options})
        self._set_guess(p.guess)

    def _set_guess(self, guess: Knots) -> None:
        p = self.problem
        self.opti.set_initial(self.Q, guess.q.T)
        self.opti.set_initial(self.V, guess.qd.T)
        self.opti.set_initial(self.A, guess.qdd.T)
        self.opti.set_initial(self.A_mid, guess.qdd_mid.T)
        if p.duration_s is None:
            self.opti.set_initial(self.T, guess.duration_s)
        fractions = collocation_fractions(p.intervals)
        _, q, qd, qdd = guess.evaluate(fractions * guess.duration_s)
        tau = p.robot.dynamics.inverse(q, qd, qdd)
        self.opti.set_initial(self.Tau, tau.T)
        if p.objective.power_weight:
            self.opti.set_initial(self.P_plus, np.maximum(tau * qd, 0).T)
            self.opti.set_initial(self.P_minus, np.maximum(-tau * qd, 0).T)

    def solve(self) -> NLPSolution:
        """Run IPOPT from the guess; the values are the solution, or the last iterate on failure."""
        started = time.perf_counter()
        try:
            self.opti.solve()
        except RuntimeError:
            pass  # the status below tells; the caller decides how to report it
        wall = time.perf_counter() - started
        stats = self.opti.stats()
        n = self.problem.robot.n
        value = lambda matrix: np.asarray(self.opti.debug.value(matrix)).reshape(n, -1, order="F").T  # (K, n)
        duration = float(self.opti.debug.value(self.T)) if self.problem.duration_s is None else self.problem.duration_s
        knots = Knots(duration_s=duration, q=value(self.Q), qd=value(self.V), qdd=value(self.A),
                      qdd_mid=value(self.A_mid))
        return NLPSolution(knots=knots, tau=value(self.Tau),
                           status=str(stats["return_status"]), success=stats["return_status"] in ACCEPTED_STATUSES,
                           iterations=int(stats["iter_count"]), wall_time_s=wall,
                           objective_value=float(self.opti.debug.value(self.cost)))
