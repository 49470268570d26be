"""The planner's NLP: Hermite–Simpson collocation with exact kinematics, solved by IPOPT.

Transcription. The arm is fully actuated, so the dynamics are algebraic in the motion:
τ = inverse(q, q̇, q̈). The motion (:mod:`zonetraj.spline`) has q̈ piecewise quadratic through
its values at the knots and interval midpoints — Hermite–Simpson's collocation points, 2N+1 of
them on N uniform intervals of h = T/N — and q̇, q its exact integrals. With each interval's two
quarter points they make the 4N+1 check points (:func:`zonetraj.spline.check_fractions`).

Decision variables, per knot: q, q̇, q̈, τ (with the power slacks, and outside mode's zone slack);
per interval: q̈ and τ at the midpoint (with the slacks of its three inner points); and T.
Constraints: continuity of q and q̇ at each knot (exact integrals of the quadratic q̈, so
Simpson's rule for q̇); τ = inverse(q, q̇, q̈) at the collocation points; effort bounds there (on
τ) and at the quarter points (on the inverse dynamics inline); joint range, velocity and
acceleration bounds on the Bernstein coefficients of each interval's polynomials
(:func:`zonetraj.spline.bernstein`), which make them hold on the whole motion, not only at
points; the zone bound at every check point. The objective's integral is composite Simpson
over the 4N+1 check points (:mod:`zonetraj.objectives`), so the solver sees the energy between
collocation points too. Start, goal, rest, limits, zone bounds and a fixed T enter as bounds,
objective weights as parameters: one NLP serves every problem of the same :class:`Structure`.

Why this form of Hermite–Simpson: q̈ as the control keeps the dynamics an explicit inverse-dynamics
evaluation (no mass-matrix solve in the NLP), and integrating the quadratic q̈ exactly (rather
than interpolating q by a cubic, as textbook Hermite–Simpson does) makes q, q̇, q̈ one consistent
C² motion: the dense check of the result between collocation points checks the very motion that
was optimized, τ is continuous, and the motion has no more freedom between points than the
three q̈ values the constraints see (a quintic spline with free knot accelerations was tried
first: IPOPT exploited its wiggle between the points, 35× over the acceleration limit there).

Speed. The NLP is two small SX functions — one knot, one interval — mapped over the knots and
intervals, so CasADi's derivatives of it stay maps of small functions (expanding the whole NLP
into one SX graph took seconds to build on every call, and its C code did not compile in 20 GB).
IPOPT's callbacks (objective, constraints, their Jacobian, the Hessian of the Lagrangian) are
generated as C, compiled once per structure into the cache of :mod:`zonetraj.compiled`, and
kept loaded for the process; with ``ZONETRAJ_NO_COMPILE=1`` or no C compiler the same NLP runs
in CasADi's virtual machine.
"""

from __future__ import annotations

import hashlib
import os
import time
from collections import OrderedDict
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from zonetraj import spline
from zonetraj.compiled import cached_library, generated_source
from zonetraj.limits import Limits
from zonetraj.objectives import Objective
from zonetraj.plan_result import Knots
from zonetraj.robot import Robot
from zonetraj.stage_nlp import StageGroup, stage_nlp
from zonetraj.zone_modes import ZoneConstraint

# Range of a free final time, s.
FREE_TIME_BOUNDS_S = (1e-2, 1e3)

IPOPT_OPTIONS = {"sb": "yes", "print_level": 0, "tol": 1e-8, "constr_viol_tol": 1e-8, "max_iter": 1000,
                 "mu_strategy": "adaptive"}
ACCEPTED_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")

# Part of the compiled NLP's cache key: change it whenever the formulation below changes.
FORMULATION = "hermite-simpson-c2/stage-derivatives/1"

# Stage code larger than this (SX instructions of the stage functions and their derivatives)
# runs in CasADi's VM instead of being compiled: a 7-joint arm's interval Hessian has 2.6
# million instructions, ~90 MB of C that gcc takes many minutes to compile (rpr3: 17 thousand).
COMPILE_LIMIT_INSTRUCTIONS = 500_000

# An interval's inner check points as fractions s of it: quarter point, midpoint, quarter point.
INNER = (0.25, 0.5, 0.75)
# Composite Simpson weights ×(12/h) of the inner points (the knots weigh 2, the end knots 1).
INNER_WEIGHTS = (4.0, 2.0, 4.0)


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
    """The solver's values: ``knots``, ``tau`` (2N+1, n) at [knots, midpoints], and its report.

    ``compiled`` tells whether IPOPT's callbacks ran as compiled C (else CasADi's VM).
    """

    knots: Knots
    tau: np.ndarray
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    compiled: bool


@dataclass(frozen=True)
class Structure:
    """What fixes the NLP's symbolic form; everything else is a bound or a parameter."""

    robot: Robot
    intervals: int
    zone_mode: str | None  # "inside", "outside", or None without a zone bound
    zone: object | None
    power: bool  # the objective integrates |τᵢq̇ᵢ| (slack variables p⁺, p⁻)

    @classmethod
    def of(cls, problem: NLPProblem) -> Structure:
        constraint = problem.zone_constraint
        return cls(robot=problem.robot, intervals=problem.intervals,
                   zone_mode=None if constraint is None else constraint.mode,
                   zone=None if constraint is None else constraint.zone,
                   power=problem.objective.power_weight > 0)

    @property
    def slack(self) -> bool:
        """Outside mode's zone bound is soft: one slack σ ≥ 0 per check point."""
        return self.zone_mode == "outside"

    def zone_function(self) -> ca.Function:
        q = ca.SX.sym("q", self.robot.n)
        return ca.Function("zt_zone_g", [q], [self.zone.g_expr(q)])

    def key(self) -> str:
        """A digest of the structure: the name of its compiled NLP."""
        parts = [FORMULATION, ca.__version__, self.robot.dynamics.inverse_function.serialize(),
                 str(self.intervals), str(self.zone_mode), str(self.power)]
        if self.zone is not None:
            parts.append(self.zone_function().serialize())
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:20]


def _rows(sizes: list[tuple[str, int]]) -> dict[str, slice]:
    """Consecutive row slices of the named blocks, in order."""
    slices, start = {}, 0
    for name, size in sizes:
        slices[name] = slice(start, start + size)
        start += size
    return slices


class Layout:
    """Rows of the knot and interval variable matrices (one column per knot / interval).

    Knot column: q, qd, qdd, tau (n each), then p_plus, p_minus (n each) with power, then sigma
    (1) outside. Interval column: qdd, tau at the midpoint (n each), then p_plus, p_minus at the
    three inner points (3n each, point-major) with power, then sigma at the inner points (3).
    """

    def __init__(self, n: int, power: bool, slack: bool) -> None:
        self.n = n
        knot = [("q", n), ("qd", n), ("qdd", n), ("tau", n)] + [("p_plus", n), ("p_minus", n)] * power
        interval = [("qdd", n), ("tau", n)] + [("p_plus", 3 * n), ("p_minus", 3 * n)] * power
        self.knot = _rows(knot + [("sigma", 1)] * slack)
        self.interval = _rows(interval + [("sigma", 3)] * slack)
        self.knot_rows = sum(s.stop - s.start for s in self.knot.values())
        self.interval_rows = sum(s.stop - s.start for s in self.interval.values())


def parameter_count(n: int) -> int:
    """Size of the NLP's parameter vector: w_T, w_power, w_effort (n), ρ_reg, 1/q̈_scale (n), ρ_out."""
    return 2 * n + 4


def parameters(problem: NLPProblem) -> np.ndarray:
    """The parameter vector (see :func:`parameter_count`) of ``problem``."""
    p, objective = problem, problem.objective
    acc = np.where(np.isfinite(p.limits.acceleration), p.limits.acceleration, 1.0)
    penalty = p.zone_constraint.penalty if p.zone_constraint is not None else 0.0
    return np.concatenate([[objective.time_weight, objective.power_weight], objective.effort_weights,
                           [objective.regularization], 1 / acc, [penalty]])


def _stage_cost(n: int, w: ca.SX, tau, qd, qdd, p_plus=None, p_minus=None, sigma=None):
    """The integrand: w_power Σ(p⁺+p⁻) + Σ w_effort τ² + ρ_reg Σ(q̈/q̈_scale)² + ρ_out σ."""
    effort, regularization, inverse_scale, penalty = w[2:2 + n], w[2 + n], w[3 + n:3 + 2 * n], w[3 + 2 * n]
    cost = ca.dot(effort, tau**2) + regularization * ca.sumsqr(qdd * inverse_scale)
    if p_plus is not None:
        cost += w[1] * ca.sum1(p_plus + p_minus)
    if sigma is not None:
        cost += penalty * sigma
    return cost


Rows = list[tuple[str, int, float]]  # residual blocks: (kind, size, interval fraction s of its point)


def _knot_function(structure: Structure, layout: Layout) -> tuple[ca.Function, Rows]:
    """One knot's residuals and its share e·(h/12)·L of the integral (e: its Simpson weight),
    of z = [knot column; T]; and its residual blocks (s = 0)."""
    n = structure.robot.n
    z, w, e = ca.SX.sym("z", layout.knot_rows + 1), ca.SX.sym("w", parameter_count(n)), ca.SX.sym("e")
    part = {name: z[rows] for name, rows in layout.knot.items()}
    q, qd, qdd, tau = part["q"], part["qd"], part["qdd"], part["tau"]
    residual = [("dynamics", structure.robot.dynamics.inverse_function(q, qd, qdd) - tau)]
    if structure.power:
        residual.append(("power", tau * qd - (part["p_plus"] - part["p_minus"])))
    if structure.zone is not None:
        residual.append(("zone", structure.zone_function()(q) + part.get("sigma", 0)))
    h = z[-1] / structure.intervals
    cost = e * h / 12 * _stage_cost(n, w, tau, qd, qdd, part.get("p_plus"), part.get("p_minus"), part.get("sigma"))
    function = ca.Function("zt_knot", [z, w, e], [ca.vertcat(*(r for _, r in residual)), cost])
    return function, [(kind, r.numel(), 0.0) for kind, r in residual]


def _interval_function(structure: Structure, layout: Layout) -> tuple[ca.Function, Rows]:
    """One interval's residuals and its inner points' share of the integral plus w_T·T/N, of
    z = [left knot column; right knot column; interval column; T]; and its residual blocks with
    the fraction s of the point each belongs to."""
    robot, n, k, N = structure.robot, structure.robot.n, layout.knot_rows, structure.intervals
    z, w, e = ca.SX.sym("z", 2 * k + layout.interval_rows + 1), ca.SX.sym("w", parameter_count(n)), ca.SX.sym("e")
    a = {name: z[rows] for name, rows in layout.knot.items()}
    b = {name: z[k + rows.start:k + rows.stop] for name, rows in layout.knot.items()}
    mid = {name: z[2 * k + rows.start:2 * k + rows.stop] for name, rows in layout.interval.items()}
    T = z[-1]
    h = T / N
    data = [a["q"], h * a["qd"], h**2 * a["qdd"], h**2 * mid["qdd"], h**2 * b["qdd"]]

    def combine(weights: np.ndarray, derivative: int) -> ca.SX:
        return sum(float(c) * d for c, d in zip(weights, data)) / h**derivative

    residual = [("continuity", b["q"] - combine(spline.basis(1.0, 0), 0), 1.0),
                ("continuity", b["qd"] - combine(spline.basis(1.0, 1), 1), 1.0)]
    cost = 0
    for j, (s, weight) in enumerate(zip(INNER, INNER_WEIGHTS)):
        q, qd, qdd = (combine(spline.basis(s, r), r) for r in range(3))
        tau = robot.dynamics.inverse_function(q, qd, qdd)
        if s == 0.5:
            residual.append(("dynamics", tau - mid["tau"], s))
            tau = mid["tau"]
        else:
            residual.append(("effort", tau, s))
        p_plus = p_minus = sigma = None
        if structure.power:
            p_plus, p_minus = (mid[name][j * n:(j + 1) * n] for name in ("p_plus", "p_minus"))
            residual.append(("power", tau * qd - (p_plus - p_minus), s))
        if structure.slack:
            sigma = mid["sigma"][j]
        if structure.zone is not None:
            residual.append(("zone", structure.zone_function()(q) + (0 if sigma is None else sigma), s))
        cost += weight * _stage_cost(n, w, tau, qd, qdd, p_plus, p_minus, sigma)
    # Interior Bernstein coefficients (the end ones are knot values, bounded as variables).
    for derivative, kind in enumerate(("joint_range", "velocity", "acceleration")):
        residual += [(kind, combine(row, derivative), 0.5) for row in spline.bernstein(derivative)[1:-1]]
    cost = e * (h / 12 * cost + w[0] * h)  # Σ over the N intervals of w_T·h is w_T·T
    function = ca.Function("zt_interval", [z, w, e], [ca.vertcat(*(r for _, r, _ in residual)), cost])
    return function, [(kind, r.numel(), s) for kind, r, s in residual]


def _residual_bounds(blocks: Rows, fractions: np.ndarray, problem: NLPProblem,
                     interval_width: float) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of the residual rows, each (rows, len(fractions)), for columns starting at
    time fractions ``fractions`` (knots: interval_width = 0)."""
    limits, lo, hi = problem.limits, *problem.robot.bounds.T
    columns = len(fractions)
    lower, upper = [], []
    for kind, size, s in blocks:
        if kind == "zone":
            low, high = problem.zone_constraint.bounds(fractions + s * interval_width)
            lower.append(low[None, :])
            upper.append(high[None, :])
            continue
        bound_low, bound_high = {"joint_range": (lo, hi), "velocity": (-limits.velocity, limits.velocity),
                                 "acceleration": (-limits.acceleration, limits.acceleration),
                                 "effort": (-limits.effort, limits.effort)}.get(kind, (np.zeros(size), np.zeros(size)))
        lower.append(np.repeat(bound_low[:, None], columns, axis=1))
        upper.append(np.repeat(bound_high[:, None], columns, axis=1))
    return np.vstack(lower), np.vstack(upper)


class CompiledNLP:
    """The NLP of one :class:`Structure` as an IPOPT solver, with its symbolic ``nlp`` and
    derivative ``callbacks`` (:func:`zonetraj.stage_nlp.stage_nlp`)."""

    # The most recently used solvers of this process, by structure, options and compile mode.
    _cache: OrderedDict[tuple, CompiledNLP] = OrderedDict()
    CACHE_SIZE = 32

    @classmethod
    def of(cls, structure: Structure, ipopt_options: dict) -> CompiledNLP:
        digest = structure.key()
        key = (digest, repr(sorted(ipopt_options.items())), os.environ.get("ZONETRAJ_NO_COMPILE"))
        if key not in cls._cache:
            cls._cache[key] = cls(structure, ipopt_options, digest)
            while len(cls._cache) > cls.CACHE_SIZE:
                cls._cache.popitem(last=False)
        cls._cache.move_to_end(key)
        return cls._cache[key]

    def __init__(self, structure: Structure, ipopt_options: dict, digest: str | None = None) -> None:
        self.structure = structure
        n, N = structure.robot.n, structure.intervals
        self.layout = layout = Layout(n, structure.power, structure.slack)
        knot_function, self.knot_blocks = _knot_function(structure, layout)
        interval_function, self.interval_blocks = _interval_function(structure, layout)
        k, i = layout.knot_rows, layout.interval_rows
        n_x = k * (N + 1) + i * N + 1
        knots = np.arange(k * (N + 1)).reshape(k, N + 1, order="F")
        intervals = k * (N + 1) + np.arange(i * N).reshape(i, N, order="F")
        T = np.full((1, N + 1), n_x - 1)
        end_weights = np.full(N + 1, 2.0)
        end_weights[[0, -1]] = 1.0
        groups = [StageGroup(knot_function, np.vstack([knots, T]), end_weights),
                  StageGroup(interval_function, np.vstack([knots[:, :-1], knots[:, 1:], intervals, T[:, :-1]]),
                             np.ones(N))]
        nlp, callbacks, instructions = stage_nlp(groups, n_x, parameter_count(n))
        self.nlp, self.callbacks = nlp, callbacks
        options = {"print_time": False, "calc_lam_p": False, "ipopt": {**IPOPT_OPTIONS, **ipopt_options}}
        x, p = nlp["x"], nlp["p"]
        functions = [ca.Function("nlp", [x, p], [nlp["f"], nlp["g"]], ["x", "p"], ["f", "g"]),
                     ca.Function("nlp_f", [x, p], [nlp["f"]], ["x", "p"], ["f"]),
                     ca.Function("nlp_g", [x, p], [nlp["g"]], ["x", "p"], ["g"]), *callbacks.values()]
        library = None
        if instructions <= COMPILE_LIMIT_INSTRUCTIONS:
            library = cached_library(f"zt_nlp_{digest or structure.key()}", lambda: generated_source(functions, "zt_nlp"))
        self.compiled = library is not None
        if self.compiled:
            self.solver = ca.nlpsol("zt_nlp", "ipopt", str(library), options)
        else:
            derivatives = {"grad_f": callbacks["nlp_grad_f"], "jac_g": callbacks["nlp_jac_g"],
                           "hess_lag": callbacks["nlp_hess_l"]}
            self.solver = ca.nlpsol("zt_nlp", "ipopt", nlp, {**options, **derivatives})

    def bounds(self, problem: NLPProblem) -> dict[str, np.ndarray]:
        """lbx, ubx, lbg, ubg of ``problem`` in the NLP's variable and residual order."""
        n, N, limits, layout = problem.robot.n, problem.intervals, problem.limits, self.layout
        knot_fractions, interval_fractions = np.arange(N + 1) / N, np.arange(N) / N
        x_lower = {"knot": np.full((layout.knot_rows, N + 1), -np.inf), "interval": np.full((layout.interval_rows, N), -np.inf)}
        x_upper = {key: np.full_like(value, np.inf) for key, value in x_lower.items()}
        lo, hi = problem.robot.bounds.T
        for name, low, high in (("q", lo, hi), ("qd", -limits.velocity, limits.velocity),
                                ("qdd", -limits.acceleration, limits.acceleration),
                                ("tau", -limits.effort, limits.effort)):
            x_lower["knot"][layout.knot[name]], x_upper["knot"][layout.knot[name]] = low[:, None], high[:, None]
        x_lower["interval"][layout.interval["tau"]] = -limits.effort[:, None]
        x_upper["interval"][layout.interval["tau"]] = limits.effort[:, None]
        for block in ("knot", "interval"):
            for name in ("p_plus", "p_minus", "sigma"):
                rows = getattr(layout, block).get(name)
                if rows is not None:
                    x_lower[block][rows] = 0.0
        for column, q in ((0, problem.start), (N, problem.goal)):  # rest to rest between the endpoints
            for name, value in (("q", q), ("qd", np.zeros(n))):
                x_lower["knot"][layout.knot[name], column] = x_upper["knot"][layout.knot[name], column] = value
        T = problem.duration_s
        T_bounds = FREE_TIME_BOUNDS_S if T is None else (T, T)
        knot_low, knot_high = _residual_bounds(self.knot_blocks, knot_fractions, problem, 0.0)
        interval_low, interval_high = _residual_bounds(self.interval_blocks, interval_fractions, problem, 1 / N)
        flat = lambda *matrices: np.concatenate([m.ravel(order="F") for m in matrices])
        return {"lbx": np.concatenate([flat(x_lower["knot"], x_lower["interval"]), [T_bounds[0]]]),
                "ubx": np.concatenate([flat(x_upper["knot"], x_upper["interval"]), [T_bounds[1]]]),
                "lbg": flat(knot_low, interval_low), "ubg": flat(knot_high, interval_high)}

    def initial(self, problem: NLPProblem) -> np.ndarray:
        """x₀ from the problem's guess: its motion, τ = inverse along it, the slacks at their
        smallest feasible values."""
        robot, guess, layout, N = problem.robot, problem.guess, self.layout, problem.intervals
        n, T = robot.n, guess.duration_s
        knot = np.zeros((layout.knot_rows, N + 1))
        interval = np.zeros((layout.interval_rows, N))
        fractions = spline.check_fractions(N)
        _, q, qd, qdd = guess.evaluate(fractions * T)
        tau = robot.dynamics.inverse(q, qd, qdd)  # (4N+1, n) in check-point order
        power = tau * qd
        knots, mids, quarters = slice(0, N + 1), slice(N + 1, 2 * N + 1), slice(2 * N + 1, None)
        for name, values in (("q", guess.q), ("qd", guess.qd), ("qdd", guess.qdd), ("tau", tau[knots])):
            knot[layout.knot[name]] = values.T
        interval[layout.interval["qdd"]] = guess.qdd_mid.T
        interval[layout.interval["tau"]] = tau[mids].T
        inner = lambda values: np.concatenate([values[quarters][:N], values[mids], values[quarters][N:]], axis=1).T
        if self.structure.power:
            knot[layout.knot["p_plus"]], knot[layout.knot["p_minus"]] = np.maximum(power[knots], 0).T, np.maximum(-power[knots], 0).T
            interval[layout.interval["p_plus"]] = inner(np.maximum(power, 0))
            interval[layout.interval["p_minus"]] = inner(np.maximum(-power, 0))
        if self.structure.slack:
            lower, _ = problem.zone_constraint.bounds(fractions)
            sigma = np.maximum(lower - problem.zone_constraint.zone.g(q), 0)[:, None]
            knot[layout.knot["sigma"]] = sigma[knots].T
            interval[layout.interval["sigma"]] = inner(sigma)
        return np.concatenate([knot.ravel(order="F"), interval.ravel(order="F"), [T]])

    def solve(self, problem: NLPProblem) -> NLPSolution:
        """Run IPOPT on ``problem`` from its guess; the values are the solution, or the last
        iterate on failure (``success`` tells)."""
        started = time.perf_counter()
        result = self.solver(x0=self.initial(problem), p=parameters(problem), **self.bounds(problem))
        wall = time.perf_counter() - started
        stats = self.solver.stats()
        return NLPSolution(**self._unpack(np.asarray(result["x"]).ravel()), status=str(stats["return_status"]),
                           success=stats["return_status"] in ACCEPTED_STATUSES, iterations=int(stats["iter_count"]),
                           wall_time_s=wall, compiled=self.compiled)

    def _unpack(self, x: np.ndarray) -> dict:
        layout, N = self.layout, self.structure.intervals
        split = layout.knot_rows * (N + 1)
        knot = x[:split].reshape(layout.knot_rows, N + 1, order="F")
        interval = x[split:-1].reshape(layout.interval_rows, N, order="F")
        part = lambda name: knot[layout.knot[name]].T
        knots = Knots(duration_s=float(x[-1]), q=part("q"), qd=part("qd"), qdd=part("qdd"),
                      qdd_mid=interval[layout.interval["qdd"]].T)
        return {"knots": knots, "tau": np.vstack([part("tau"), interval[layout.interval["tau"]].T])}


def solve(problem: NLPProblem) -> NLPSolution:
    """Solve ``problem`` with the (cached) NLP of its structure."""
    return CompiledNLP.of(Structure.of(problem), problem.ipopt_options).solve(problem)
