"""The planner's NLP on a B-spline motion, solved by IPOPT.

The motion is a clamped B-spline (:mod:`zonetraj.planning.bspline`) of degree p with K control
points per joint. Decision variables: the control points; per check point τ, the energy slacks
p⁺, p⁻ (exact energy) and outside mode's zone slack σ; and T.

Constraints: rest to rest between the endpoints by fixing c₀ = c₁ = start and
c_{K−2} = c_{K−1} = goal; in mode ``line``, every control point on the segment,
c_k = c₀ + α_k (c_{K−1} − c₀) with α_k ∈ [0, 1] a variable (the convex-hull property keeps the
whole path on the segment, so only its timing is optimized); the joint ranges on the control points and the velocity and
acceleration limits on the control points of q̇ and q̈ (the convex-hull property makes them
hold over the whole motion); at the 2(K−p)+1 check points (span ends and midpoints)
τ = inverse(q, q̇, q̈), the effort limits on τ (variable bounds), s τᵢq̇ᵢ = pᵢ⁺ − pᵢ⁻ for the exact
energy (s scales long durations, :mod:`._nlp`), and the zone bound. The objective is
w_T·T + ∫ L dt by composite Simpson over the check points, span by span.

Why τ variables: with τ evaluated inline instead, in the effort bounds, the energy residuals
and the objective, the inverse dynamics' derivatives enter each use: chain7's point Hessian
took 176 k instructions against 77 k, and a chain7 energy plan (40 spans) 3.4 s against 1.0 s;
on rpr3 the two forms cost the same time (docs/planning.md).

As for Hermite–Simpson (:mod:`._hermite_simpson_nlp`), the NLP is small stage functions mapped
over the motion with exact stage derivatives (:mod:`._stage_nlp`): one check point (a lift
from its span's p+1 control points and T to q, q̇, q̈, and a core with the dynamics, energy
and zone), one segment (three consecutive control points: one velocity and one
acceleration control point) and, in mode ``line``, one control point's place on the segment.
They depend on the structure and p, not on K.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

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
)
from zonetraj.planning._stage_nlp import StageGroup, stage_functions, stage_nlp
from zonetraj.planning.bspline import BSplineMotion, basis_matrix, clamped_knots, derivative_matrix, span_of

DEGREE = 3


def _point_functions(structure: Structure, point: dict[str, slice], point_rows: int,
                     degree: int) -> tuple[ca.Function, ca.Function, Blocks]:
    """One check point, as a lift and a core (:class:`._stage_nlp.StageGroup`).

    Stage variables z = [the span's p+1 control points (n each, in order); the point's column;
    T], constants c = [the p+1 basis values of q, of dq/du and of d²q/du² at the point; its
    quadrature weight]. The lift gives y = [q, q̇, q̈ at the point; the point's column; T]; the
    core its residuals (dynamics, power, zone) and its share weight·T·(w_T + L) of the objective.
    """
    n, width = structure.robot.n, degree + 1
    z, c = ca.SX.sym("z", width * n + point_rows + 1), ca.SX.sym("c", 3 * width + 1)
    control = ca.reshape(z[:width * n], n, width)  # column k: control point k of the span
    T = z[-1]
    motion = [control @ c[r * width:(r + 1) * width] / T**r for r in range(3)]
    lift = ca.Function("zt_bspline_point_lift", [z, c], [ca.vertcat(*motion, z[width * n:])])
    y, w = ca.SX.sym("y", 3 * n + point_rows + 1), ca.SX.sym("w", parameter_count(n))
    residual, integrand = point_terms(structure, y, point, w)
    core = ca.Function("zt_bspline_point", [y, w, c],
                       [ca.vertcat(*(r for _, r in residual)), c[-1] * y[-1] * (w[0] + integrand)])
    return lift, core, [(kind, r.numel()) for kind, r in residual]


def _segment_function(structure: Structure) -> tuple[ca.Function, Blocks]:
    """Three consecutive control points c_i, c_{i+1}, c_{i+2} and T (z): the velocity control
    point (D1 c)_i / T and the acceleration control point (D2 c)_i / T², with constants
    c = [D1[i, i], D1[i, i+1], D2[i, i], D2[i, i+1], D2[i, i+2]]."""
    n = structure.robot.n
    z, w, c = ca.SX.sym("z", 3 * n + 1), ca.SX.sym("w", parameter_count(n)), ca.SX.sym("c", 5)
    first, second, third, T = z[:n], z[n:2 * n], z[2 * n:3 * n], z[-1]
    velocity = (c[0] * first + c[1] * second) / T
    acceleration = (c[2] * first + c[3] * second + c[4] * third) / T**2
    function = ca.Function("zt_bspline_segment", [z, w, c], [ca.vertcat(velocity, acceleration), ca.SX(0)])
    return function, [("velocity", n), ("acceleration", n)]


def _line_function(structure: Structure) -> tuple[ca.Function, Blocks]:
    """One interior control point c_k on the segment: z = [c₀, c_k, c_{K−1}, α_k] → the residual
    c_k − c₀ − α_k (c_{K−1} − c₀) (zero). The ends c₀, c_{K−1} are variables fixed by their
    bounds, so the residual is linear in the free variables and needs no parameters."""
    n = structure.robot.n
    z, w, c = ca.SX.sym("z", 3 * n + 1), ca.SX.sym("w", parameter_count(n)), ca.SX.sym("c", 0)
    first, point, last, alpha = z[:n], z[n:2 * n], z[2 * n:3 * n], z[-1]
    function = ca.Function("zt_bspline_line", [z, w, c], [point - first - alpha * (last - first), ca.SX(0)])
    return function, [("line", n)]


class BSplineNLP(PlanningNLP):
    """The B-spline NLP of one :class:`Structure` with K − p knot spans (``intervals``)."""

    def __init__(self, structure: Structure, intervals: int, ipopt_options: dict) -> None:
        self.structure, self.intervals, self.degree = structure, intervals, DEGREE
        n, p = structure.robot.n, DEGREE
        self.control_points = K = intervals + p
        self.point, self.point_rows = point_layout(n, structure.power, structure.slack, structure.bus)
        template = BSplineMotion(1.0, p, np.zeros((K, n)))
        self.fractions, weights = template.quadrature()
        self.points = points = len(self.fractions)
        control = np.arange(K * n).reshape(K, n)
        columns = K * n + np.arange(self.point_rows * points).reshape(self.point_rows, points, order="F")
        # Mode line: α_k of the interior control points 2 … K−3 (the two at each end are fixed).
        interior = np.arange(2, K - 2) if structure.on_line else np.arange(0)
        alphas = control.size + columns.size + np.arange(interior.size)
        n_x = control.size + columns.size + alphas.size + 1
        knots = clamped_knots(K, p)
        first = span_of(knots, p, self.fractions) - p  # each point's first control point
        span = first[:, None] + np.arange(p + 1)
        basis = [np.take_along_axis(basis_matrix(knots, p, self.fractions, r), span, axis=1) for r in range(3)]
        point_lift, point_core, self.point_blocks = _point_functions(structure, self.point, self.point_rows, p)
        point_z = np.vstack([control[span].reshape(points, -1).T, columns, np.full((1, points), n_x - 1)])
        point_c = np.vstack([*(b.T for b in basis), weights])
        D1 = derivative_matrix(knots, p)
        D2 = derivative_matrix(knots[1:-1], p - 1) @ D1
        i = np.arange(K - 2)
        segment, self.segment_blocks = _segment_function(structure)
        segment_z = np.vstack([control[i].T, control[i + 1].T, control[i + 2].T, np.full((1, K - 2), n_x - 1)])
        segment_c = np.vstack([D1[i, i], D1[i, i + 1], D2[i, i], D2[i, i + 1], D2[i, i + 2]])
        groups = [StageGroup(point_core, point_z, point_c, point_lift), StageGroup(segment, segment_z, segment_c)]
        self.line_blocks: Blocks = []
        if structure.on_line:
            line, self.line_blocks = _line_function(structure)
            line_z = np.vstack([np.repeat(control[:1].T, interior.size, 1), control[interior].T,
                                np.repeat(control[-1:].T, interior.size, 1), alphas[None, :]])
            groups.append(StageGroup(line, line_z, np.zeros((0, interior.size))))
        self.alphas = alphas.size
        stages, self.compiled = stage_functions(groups)
        self.nlp, self.callbacks = stage_nlp(groups, stages, n_x, parameter_count(n))
        self.solver, self.stop = ipopt_solver(self.nlp, self.callbacks, ipopt_options)

    def bounds(self, problem: NLPProblem) -> dict[str, np.ndarray]:
        """lbx, ubx, lbg, ubg of ``problem`` in the NLP's variable and residual order."""
        K = self.control_points
        lo, hi = problem.robot.bounds.T
        control_low, control_high = np.tile(lo, (K, 1)), np.tile(hi, (K, 1))
        control_low[:2] = control_high[:2] = problem.start  # at rest on the endpoints
        control_low[-2:] = control_high[-2:] = problem.goal
        column_low = np.zeros((self.point_rows, self.points))
        column_high = np.full_like(column_low, np.inf)
        effort = problem.limits.effort[:, None]
        column_low[self.point["tau"]], column_high[self.point["tau"]] = -effort, effort
        T_bounds = duration_bounds(problem)
        points_low, points_high = residual_bounds(self.point_blocks, self.fractions, problem)
        segments_low, segments_high = residual_bounds(self.segment_blocks, np.zeros(K - 2), problem)
        residuals = [(points_low, points_high), (segments_low, segments_high)]
        if self.line_blocks:
            residuals.append(residual_bounds(self.line_blocks, np.zeros(self.alphas), problem))
        flat = lambda matrices: np.concatenate([m.ravel(order="F") for m in matrices])
        return {"lbx": np.concatenate([control_low.ravel(), column_low.ravel(order="F"), np.zeros(self.alphas),
                                       [T_bounds[0]]]),
                "ubx": np.concatenate([control_high.ravel(), column_high.ravel(order="F"), np.ones(self.alphas),
                                       [T_bounds[1]]]),
                "lbg": flat(low for low, _ in residuals), "ubg": flat(high for _, high in residuals)}

    def initial(self, problem: NLPProblem) -> np.ndarray:
        """x₀ from the problem's guess (fitted to K control points, stretched to a fixed T): the
        control points, the slacks at their smallest feasible values, T."""
        guess = problem.guess
        T = problem.duration_s or guess.duration_s
        times = np.linspace(0.0, guess.duration_s, 8 * self.control_points)
        motion = BSplineMotion.fit(times * T / guess.duration_s, guess.evaluate(times)[1], T, self.control_points,
                                   self.degree)
        alpha = np.zeros(0)
        if self.structure.on_line:  # the guess's control points projected onto the segment
            motion, alpha = _onto_line(motion, problem.start, problem.goal)
        _, q, qd, qdd = motion.evaluate(self.fractions * T)
        column = point_guess(problem, self.structure, self.point, self.point_rows, self.fractions, q, qd, qdd)
        return np.concatenate([motion.control_points.ravel(), column.ravel(order="F"), alpha, [T]])

    def variable_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_x,) the variables' units: each joint's range (control points), :func:`point_units`
        (the check points' columns), 1 (α, T)."""
        column = point_units(problem, self.structure, self.point, self.point_rows)
        return np.concatenate([np.tile(range_units(problem), self.control_points), np.tile(column, self.points),
                               np.ones(self.alphas + 1)])

    def row_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_g,) the residual rows' units (:func:`residual_units`), in :meth:`bounds`' order."""
        groups = [(self.point_blocks, self.points), (self.segment_blocks, self.control_points - 2)]
        if self.line_blocks:
            groups.append((self.line_blocks, self.alphas))
        return np.concatenate([residual_units(blocks, stages, problem, self.structure).ravel(order="F")
                               for blocks, stages in groups])

    def unpack(self, x: np.ndarray) -> tuple[BSplineMotion, np.ndarray]:
        """The motion and τ (P, n) at the check points, the NLP's own τ variables."""
        n, K = self.structure.robot.n, self.control_points
        motion = BSplineMotion(float(x[-1]), self.degree, x[:K * n].reshape(K, n).copy())
        column = x[K * n:K * n + self.point_rows * self.points].reshape(self.point_rows, self.points, order="F")
        return motion, column[self.point["tau"]].T


def _onto_line(motion: BSplineMotion, start: np.ndarray, goal: np.ndarray) -> tuple[BSplineMotion, np.ndarray]:
    """``motion`` with its control points moved to their nearest points on the segment from
    ``start`` to ``goal``, and the interior α_k (K − 4,) of those points."""
    delta = goal - start
    length2 = max(float(delta @ delta), np.finfo(float).tiny)  # start = goal: every α is 0
    alpha = np.clip((motion.control_points - start) @ delta / length2, 0.0, 1.0)
    alpha[:2], alpha[-2:] = 0.0, 1.0
    control = start + alpha[:, None] * delta
    return BSplineMotion(motion.duration_s, motion.degree, control), alpha[2:-2]
