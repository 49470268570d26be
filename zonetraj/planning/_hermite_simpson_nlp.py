"""The planner's NLP: Hermite–Simpson collocation with exact kinematics, solved by IPOPT.

Transcription. The arm is fully actuated, so the dynamics are algebraic in the motion:
τ = inverse(q, q̇, q̈). The motion (:mod:`zonetraj.planning.hermite_simpson`) has q̈ piecewise quadratic through
its values at the knots and interval midpoints — Hermite–Simpson's collocation points, 2N+1 of
them on N uniform intervals of h = T/N — and q̇, q its exact integrals. With each interval's two
quarter points they make the 4N+1 check points (:func:`zonetraj.planning.hermite_simpson.check_fractions`).

Decision variables: q, q̇, q̈ per knot; q̈ per interval midpoint; per check point τ (and the
energy slacks p⁺, p⁻, and outside mode's zone slack σ); and T. Constraints: continuity of q and
q̇ at each knot (exact integrals of the quadratic q̈, so Simpson's rule for q̇); τ = inverse(q,
q̇, q̈) and the effort bounds (on τ) at every check point; joint range, velocity and acceleration
bounds on the Bernstein coefficients of each interval's polynomials
(:func:`zonetraj.planning.hermite_simpson.bernstein`), which make them hold on the whole motion, not only at
points; the zone bound at every check point. The objective's integral is composite Simpson
over the 4N+1 check points (:mod:`zonetraj.planning.objectives`), so the solver sees the energy between
collocation points too. Start, goal, rest, limits, zone bounds and a fixed T enter as bounds,
objective weights as parameters: one NLP serves every problem of the same :class:`Structure` and N.

Why this form of Hermite–Simpson: q̈ as the control keeps the dynamics an explicit inverse-dynamics
evaluation (no mass-matrix solve in the NLP), and integrating the quadratic q̈ exactly (rather
than interpolating q by a cubic, as textbook Hermite–Simpson does) makes q, q̇, q̈ one consistent
C² motion: the dense check of the result between collocation points checks the very motion that
was optimized, τ is continuous, and the motion has no more freedom between points than the
three q̈ values the constraints see (a quintic spline with free knot accelerations was tried
first: IPOPT exploited its wiggle between the points, 35× over the acceleration limit there).

Speed. The NLP is two small SX functions — one check point (its inverse dynamics, energy and
zone residuals and its share of the integral; the point's place s in its interval is an input)
and one interval (continuity and Bernstein coefficients, linear) — mapped over the 4N+1 points
and N intervals, with exact stage derivatives assembled by :mod:`zonetraj.planning._stage_nlp`. The
stage functions depend on the arm, the zone, the mode and whether energy is integrated, not on
N: they are compiled once into the cache of :mod:`zonetraj._core.compiled`; the per-N assembly is
built in the process (~0.1 s) and kept for the process (:class:`zonetraj.planning._nlp.PlanningNLP`).
With ``ZONETRAJ_NO_COMPILE=1`` or no C compiler the stage functions run in CasADi's VM.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from zonetraj.planning import hermite_simpson as hs
from zonetraj.planning._nlp import (
    Blocks,
    NLPProblem,
    PlanningNLP,
    Structure,
    duration_bounds,
    ipopt_solver,
    parameter_count,
    point_guess,
    point_layout,
    point_terms,
    point_units,
    range_units,
    residual_bounds,
    residual_units,
    rows,
    units_of,
)
from zonetraj.planning._stage_nlp import StageGroup, stage_functions, stage_nlp
from zonetraj.planning.hermite_simpson import Knots


class Layout:
    """Rows of the variable matrices: a knot column holds q, qd, qdd (n each); an interval column
    the midpoint's qdd (n); a check-point column tau (n), then p_plus, p_minus (n each) with
    power, then sigma (1) outside."""

    def __init__(self, n: int, power: bool, slack: bool, bus: bool = False) -> None:
        self.n = n
        self.knot = rows([("q", n), ("qd", n), ("qdd", n)])
        self.point, self.point_rows = point_layout(n, power, slack, bus)


def _interval_data(z: ca.SX, n: int, h: ca.SX, right_offset: int, mid_offset: int) -> list[ca.SX]:
    """[q_k, h q̇_k, h² q̈_k, h² q̈_m, h² q̈_k+1] from a stage's z (left knot column first)."""
    q, qd, qdd = z[0:n], z[n:2 * n], z[2 * n:3 * n]
    return [q, h * qd, h**2 * qdd, h**2 * z[mid_offset:mid_offset + n], h**2 * z[right_offset:right_offset + n]]


def _point_functions(structure: Structure, layout: Layout) -> tuple[ca.Function, ca.Function, Blocks]:
    """One check point, as a lift and a core (:class:`zonetraj.planning._stage_nlp.StageGroup`).

    Stage variables z = [left knot q, q̇, q̈; right knot q̈; midpoint q̈; the point's column; T],
    constants c = [s, Simpson weight, 1/N]. The lift gives y = [q, q̇, q̈ at the point; the
    point's column; T]; the core its residuals and its share weight·(h/12)·L of the integral.
    """
    n, point_rows = structure.robot.n, layout.point_rows
    z, c = ca.SX.sym("z", 5 * n + point_rows + 1), ca.SX.sym("c", 3)
    s, weight, inverse_N = c[0], c[1], c[2]
    h = z[-1] * inverse_N
    data = _interval_data(z, n, h, right_offset=3 * n, mid_offset=4 * n)
    motion = [sum(sum(float(a) * s**k for k, a in enumerate(coefficients)) * d
                  for coefficients, d in zip(hs.basis_polynomials(r), data)) / h**r for r in range(3)]
    lift = ca.Function("zt_point_lift", [z, c], [ca.vertcat(*motion, z[5 * n:])])
    y, w = ca.SX.sym("y", 3 * n + point_rows + 1), ca.SX.sym("w", parameter_count(n))
    residual, integrand = point_terms(structure, y, layout.point, w)
    cost = weight * y[-1] * inverse_N / 12 * integrand
    core = ca.Function("zt_point", [y, w, c], [ca.vertcat(*(r for _, r in residual)), cost])
    return lift, core, [(kind, r.numel()) for kind, r in residual]


def _interval_function(structure: Structure) -> tuple[ca.Function, Blocks]:
    """One interval: continuity and interior Bernstein coefficients (the end ones are knot
    values, bounded as variables), and w_T·h (its share of w_T·T), of
    z = [left knot column; right knot column; midpoint q̈; T] and c = [1/N]."""
    n = structure.robot.n
    z, w, c = ca.SX.sym("z", 7 * n + 1), ca.SX.sym("w", parameter_count(n)), ca.SX.sym("c")
    h = z[-1] * c
    data = _interval_data(z, n, h, right_offset=5 * n, mid_offset=6 * n)

    def combine(weights: np.ndarray, derivative: int) -> ca.SX:
        return sum(float(a) * d for a, d in zip(weights, data)) / h**derivative

    residual = [("continuity", z[3 * n:4 * n] - combine(hs.basis(1.0, 0), 0)),
                ("continuity", z[4 * n:5 * n] - combine(hs.basis(1.0, 1), 1))]
    for derivative, kind in enumerate(("joint_range", "velocity", "acceleration")):
        residual += [(kind, combine(row, derivative)) for row in hs.bernstein(derivative)[1:-1]]
    function = ca.Function("zt_interval", [z, w, c], [ca.vertcat(*(r for _, r in residual)), w[0] * h])
    return function, [(kind, r.numel()) for kind, r in residual]


def _point_places(intervals: int) -> tuple[np.ndarray, np.ndarray]:
    """For each check point (order of :func:`zonetraj.planning.hermite_simpson.check_fractions`):
    its interval and its fraction s in it (the last knot is s = 1 of the last interval)."""
    N = intervals
    interval = np.concatenate([np.minimum(np.arange(N + 1), N - 1), np.arange(N), np.arange(N), np.arange(N)])
    s = np.concatenate([np.zeros(N), [1.0], np.full(N, 0.5), np.full(N, 0.25), np.full(N, 0.75)])
    return interval, s


class HermiteSimpsonNLP(PlanningNLP):
    """The Hermite–Simpson NLP of one :class:`Structure` at N intervals, with its symbolic
    ``nlp`` and derivative ``callbacks``."""

    def __init__(self, structure: Structure, intervals: int, ipopt_options: dict) -> None:
        self.structure, self.intervals = structure, intervals
        N = intervals
        n = structure.robot.n
        self.layout = layout = Layout(n, structure.power, structure.slack, structure.bus)
        point_lift, point_core, self.point_blocks = _point_functions(structure, layout)
        interval_function, self.interval_blocks = _interval_function(structure)
        self.points = points = len(hs.check_fractions(N))
        knots = np.arange(3 * n * (N + 1)).reshape(3 * n, N + 1, order="F")
        mids = knots.size + np.arange(n * N).reshape(n, N, order="F")
        columns = knots.size + mids.size + np.arange(layout.point_rows * points).reshape(layout.point_rows, points,
                                                                                         order="F")
        n_x = knots.size + mids.size + columns.size + 1
        interval, s = _point_places(N)
        qdd = knots[layout.knot["qdd"]]
        point_z = np.vstack([knots[:, interval], qdd[:, interval + 1], mids[:, interval], columns,
                             np.full((1, points), n_x - 1)])
        weights = hs.check_weights(N)
        interval_z = np.vstack([knots[:, :-1], knots[:, 1:], mids, np.full((1, N), n_x - 1)])
        groups = [StageGroup(point_core, point_z, np.vstack([s, weights, np.full(points, 1 / N)]), point_lift),
                  StageGroup(interval_function, interval_z, np.full((1, N), 1 / N))]
        stages, self.compiled = stage_functions(groups)
        self.nlp, self.callbacks = stage_nlp(groups, stages, n_x, parameter_count(n))
        self.solver, self.stop = ipopt_solver(self.nlp, self.callbacks, ipopt_options)

    def bounds(self, problem: NLPProblem) -> dict[str, np.ndarray]:
        """lbx, ubx, lbg, ubg of ``problem`` in the NLP's variable and residual order."""
        n, N, limits, layout = problem.robot.n, self.intervals, problem.limits, self.layout
        lo, hi = problem.robot.bounds.T
        knot_low, knot_high = (np.tile(np.concatenate(v)[:, None], N + 1)
                               for v in ((lo, -limits.velocity, -limits.acceleration),
                                         (hi, limits.velocity, limits.acceleration)))
        for column, q in ((0, problem.start), (N, problem.goal)):  # rest to rest between the endpoints
            knot_low[:2 * n, column] = knot_high[:2 * n, column] = np.concatenate([q, np.zeros(n)])
        point_low = np.zeros((layout.point_rows, self.points))
        point_high = np.full_like(point_low, np.inf)
        point_low[layout.point["tau"]] = -limits.effort[:, None]
        point_high[layout.point["tau"]] = limits.effort[:, None]
        T_bounds = duration_bounds(problem)
        flat = lambda *matrices: np.concatenate([m.ravel(order="F") for m in matrices])
        free_mids = np.full(n * N, np.inf)
        points_low, points_high = residual_bounds(self.point_blocks, hs.check_fractions(N), problem)
        intervals_low, intervals_high = residual_bounds(self.interval_blocks, np.arange(N) / N, problem)
        return {"lbx": np.concatenate([flat(knot_low), -free_mids, flat(point_low), [T_bounds[0]]]),
                "ubx": np.concatenate([flat(knot_high), free_mids, flat(point_high), [T_bounds[1]]]),
                "lbg": flat(points_low, intervals_low), "ubg": flat(points_high, intervals_high)}

    def initial(self, problem: NLPProblem) -> np.ndarray:
        """x₀ from the problem's guess (resampled to N intervals): its motion, τ = inverse along
        it, the slacks at their smallest feasible values."""
        layout, N = self.layout, self.intervals
        guess = Knots.resampled(problem.guess, N, problem.duration_s)
        fractions = hs.check_fractions(N)
        _, q, qd, qdd = guess.evaluate(fractions * guess.duration_s)
        point = point_guess(problem, self.structure, layout.point, layout.point_rows, fractions, q, qd, qdd)
        knots = np.hstack([guess.q, guess.qd, guess.qdd])  # (N+1, 3n): row k is knot k's column
        return np.concatenate([knots.ravel(), guess.qdd_mid.ravel(), point.ravel(order="F"), [guess.duration_s]])

    def variable_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_x,) the variables' units: each joint's range and its velocity and acceleration
        limits (knots' q, q̇, q̈; midpoints' q̈), :func:`point_units` (the check points'
        columns), 1 (T)."""
        N, limits = self.intervals, problem.limits
        acceleration = units_of(limits.acceleration)
        knot = np.concatenate([range_units(problem), units_of(limits.velocity), acceleration])
        column = point_units(problem, self.structure, self.layout.point, self.layout.point_rows)
        return np.concatenate([np.tile(knot, N + 1), np.tile(acceleration, N), np.tile(column, self.points), [1.0]])

    def row_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_g,) the residual rows' units (:func:`residual_units`), in :meth:`bounds`' order."""
        return np.concatenate([residual_units(blocks, stages, problem, self.structure).ravel(order="F")
                               for blocks, stages in ((self.point_blocks, self.points),
                                                      (self.interval_blocks, self.intervals))])

    def unpack(self, x: np.ndarray) -> tuple[Knots, np.ndarray]:
        """The motion and τ (2N+1, n) at [knots, midpoints], the NLP's own τ variables."""
        n, N, layout = self.structure.robot.n, self.intervals, self.layout
        knots = x[:3 * n * (N + 1)].reshape(N + 1, 3 * n)
        mids = x[knots.size:knots.size + n * N].reshape(N, n)
        point = x[knots.size + mids.size:-1].reshape(layout.point_rows, self.points, order="F")
        motion = Knots(duration_s=float(x[-1]), q=knots[:, :n], qd=knots[:, n:2 * n], qdd=knots[:, 2 * n:],
                       qdd_mid=mids)
        return motion, point[layout.point["tau"], :2 * N + 1].T
