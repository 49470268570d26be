"""What the planner's two transcriptions share: the problem, its structure, its parameters, the
integrand of the objective, the bounds of residual groups, and a per-thread solver cache.

A transcription (:mod:`._hermite_simpson_nlp`, :mod:`._bspline_nlp`) is a :class:`PlanningNLP`
subclass that builds its stage groups (:mod:`._stage_nlp`) for one :class:`Structure` and size,
and maps a problem to IPOPT's bounds and initial point and IPOPT's solution back to a motion.
IPOPT sees the NLP in scaled form (:func:`scaled`): variables, residual rows and objective
divided by units from the limits (:meth:`PlanningNLP.scales`), all 1 unless the problem's
``scaling`` asks for them.

The parameter vector w (:func:`parameters`): [w_T, w_power, w_effort (n), ρ_reg, 1/q̈_scale (n),
ρ_out, ε, s, a⁺, a⁻, w_bus (n)]. The integrand (:func:`stage_cost`): (w_power/s) Σ(a⁺p⁺ + a⁻p⁻)
with exact energy slacks, or w_power Σ(√((τᵢq̇ᵢ)² + ε²) − ε) for a smoothed energy without
slacks; + Σ w_effort τ² + ρ_reg Σ(q̈/q̈_scale)² + ρ_out σ. The energy model
(:mod:`zonetraj.planning.objectives`) sets a± and w_effort (copper), and on the bus one slack
pair on Στᵢq̇ᵢ + Σ w_bus τ² replaces the pair per joint.

Long durations (:func:`duration_scale`). With s = max(1, T/REFERENCE_DURATION_S) the slacks are
s times the power (s τᵢq̇ᵢ = pᵢ⁺ − pᵢ⁻) and ρ_reg is ρ·s³. The power falls like 1/T and the q̈
term like T⁻³, so without s a long motion's slacks and power residuals vanish and its energy is
flat in every direction that does no work: IPOPT ran out of iterations at T = 100–1000 s on
rpr3. With s they keep their size at T_ref, and the q̈ term weighs the motion's acceleration in
normalized time u = t/T as it does at T_ref, ρ T_ref⁻³ ∫₀¹ Σ(d²qᵢ/du²/q̈_max,i)² du. Up to T_ref,
s = 1 exactly: the NLP is unchanged (docs/planning.md, "Long durations").
"""

from __future__ import annotations

import abc
import hashlib
import os
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.planning._interrupt import StopOnInterrupt, deferred_sigint
from zonetraj.planning.objectives import Objective
from zonetraj.planning.options import Mode, ScalingPart
from zonetraj.planning.zone_modes import ZoneConstraint
from zonetraj.zones.zone import Zone

# Range of a free final time, s.
FREE_TIME_BOUNDS_S = (1e-2, 1e3)
# Durations up to this one (s) are solved unscaled; longer ones are scaled to it (module docstring).
REFERENCE_DURATION_S = 10.0

# bound_relax_factor and constr_viol_tol are set (to IPOPT's default and below its 1e-4) because
# a "successful" solve may exceed each bound by that much: 1e-8, ten times below what the
# planner's whole-motion check accepts (planner.DENSE_TOLERANCE). The iteration and CPU-time
# caps come from SolverOptions.
IPOPT_OPTIONS = {"sb": "yes", "print_level": 0, "tol": 1e-8, "constr_viol_tol": 1e-8, "bound_relax_factor": 1e-8,
                 "mu_strategy": "adaptive"}
ACCEPTED_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class NLPProblem:
    """One planning NLP. Arrays: start, goal (n,); ``duration_s`` None for a free final time;
    ``intervals`` the transcription's size (Hermite–Simpson intervals, B-spline knot spans);
    ``guess`` any motion with ``duration_s`` and ``evaluate(t)``; ``smoothing_W`` ε (W) of a
    smoothed energy without slacks, None for the exact energy; ``on_line`` holds the path on the
    straight segment from start to goal (mode ``line``: only the timing is optimized); ``scaling``
    the parts of the NLP IPOPT sees scaled by the limits (:meth:`PlanningNLP.scales`)."""

    robot: Robot
    start: np.ndarray
    goal: np.ndarray
    intervals: int
    duration_s: float | None
    limits: Limits
    objective: Objective
    zone_constraint: ZoneConstraint | None
    guess: Any
    ipopt_options: dict = field(default_factory=dict)
    smoothing_W: float | None = None
    on_line: bool = False
    scaling: tuple[ScalingPart, ...] = ()


@dataclass(frozen=True)
class NLPSolution:
    """The solver's values: the ``motion``, ``tau`` (P, n) at the NLP's own points (the
    transcription's ``law_fractions``), the NLP's ``objective`` (with its regularization), and
    its report. ``compiled`` tells whether the stage functions ran as compiled C (else CasADi's VM)."""

    motion: Any
    tau: np.ndarray
    objective: float
    status: str
    success: bool
    iterations: int
    wall_time_s: float
    compiled: bool


@dataclass(frozen=True)
class Structure:
    """What fixes the stage functions; everything else is the size, a bound or a parameter."""

    robot: Robot
    zone_mode: Mode | None  # "inside", "outside", or None without a zone bound
    zone: Zone | None
    power: bool  # the objective integrates |τᵢq̇ᵢ| exactly (slack variables p⁺, p⁻)
    smooth: bool  # the objective integrates the smoothed |τᵢq̇ᵢ| (no slacks)
    on_line: bool = False  # the path is held on the straight segment from start to goal
    bus: bool = False  # with power: one slack pair on the bus's power instead of one per joint

    @classmethod
    def of(cls, problem: NLPProblem) -> Structure:
        constraint = problem.zone_constraint
        energy = problem.objective.slacked
        power = energy and problem.smoothing_W is None
        return cls(robot=problem.robot, zone_mode=None if constraint is None else constraint.mode,
                   zone=None if constraint is None else constraint.zone,
                   power=power, smooth=energy and problem.smoothing_W is not None,
                   on_line=problem.on_line, bus=power and problem.objective.on_bus)

    @property
    def slack(self) -> bool:
        """Outside mode's zone bound is soft: one slack σ ≥ 0 per check point."""
        return self.zone_mode == "outside"

    def key(self) -> str:
        """A digest of the structure (of the arm's dynamics and the zone's g, not their names)."""
        parts = [self.robot.dynamics.digest, str(self.zone_mode), str(self.power), str(self.smooth), str(self.on_line),
                 *["bus"] * self.bus]
        if self.zone is not None:
            parts.append(self.zone.digest)
        return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:20]


def rows(sizes: list[tuple[str, int]]) -> dict[str, slice]:
    """Consecutive row slices of the named blocks, in order."""
    slices, start = {}, 0
    for name, size in sizes:
        slices[name] = slice(start, start + size)
        start += size
    return slices


def parameter_count(n: int) -> int:
    """Size of the parameter vector (module docstring)."""
    return 3 * n + 8


def duration_scale(problem: NLPProblem) -> float:
    """s = max(1, T/REFERENCE_DURATION_S) of a fixed duration T; 1 for a free final time, whose
    objective must not depend on where T starts (module docstring)."""
    T = problem.duration_s
    return 1.0 if T is None else max(1.0, T / REFERENCE_DURATION_S)


def parameters(problem: NLPProblem) -> np.ndarray:
    """The parameter vector (module docstring) of ``problem``."""
    p, objective = problem, problem.objective
    acc = np.where(np.isfinite(p.limits.acceleration), p.limits.acceleration, 1.0)
    penalty = p.zone_constraint.penalty if p.zone_constraint is not None else 0.0
    smoothing = p.smoothing_W if p.smoothing_W is not None else 0.0
    scale = duration_scale(problem)
    assert objective.regularization is not None  # Objective.__post_init__ puts the default in place of None
    return np.concatenate([[objective.time_weight, objective.power_weight], objective.quadratic_weights,
                           [objective.regularization * scale**3], 1 / acc, [penalty, smoothing, scale],
                           objective.slack_weights, objective.bus_copper_weights])


def stage_cost(n: int, w: ca.SX, tau: ca.SX, qd: ca.SX, qdd: ca.SX, p_plus: ca.SX | None = None,
               p_minus: ca.SX | None = None, sigma: ca.SX | None = None, smooth: bool = False) -> ca.SX:
    """The integrand of the objective at one point (module docstring), in objective units per s."""
    effort, regularization, inverse_scale = w[2:2 + n], w[2 + n], w[3 + n:3 + 2 * n]
    penalty, smoothing, scale = w[3 + 2 * n], w[4 + 2 * n], w[5 + 2 * n]
    cost = ca.dot(effort, tau**2) + regularization * ca.sumsqr(qdd * inverse_scale)
    if p_plus is not None and p_minus is not None:  # the slacks come in pairs
        a_plus, a_minus = w[6 + 2 * n], w[7 + 2 * n]
        cost += w[1] / scale * ca.sum1(a_plus * p_plus + a_minus * p_minus)
    if smooth:
        cost += w[1] * ca.sum1(ca.sqrt((tau * qd) ** 2 + smoothing**2) - smoothing)
    if sigma is not None:
        cost += penalty * sigma
    return cost


Blocks = list[tuple[str, int]]  # residual blocks of a stage: (kind, size)


def point_terms(structure: Structure, y: ca.SX, point: dict[str, slice],
                w: ca.SX) -> tuple[list[tuple[str, ca.SX]], ca.SX]:
    """A check point's residuals, named in order — dynamics τ = inverse(q, q̇, q̈), the energy
    slacks' scaled power s τᵢq̇ᵢ = pᵢ⁺ − pᵢ⁻, the zone's g(q) (+ σ) — and its integrand (:func:`stage_cost`),
    from the lifted y = [q, q̇, q̈; the point's column (rows ``point``); T]."""
    n = structure.robot.n
    q, qd, qdd = y[0:n], y[n:2 * n], y[2 * n:3 * n]
    column = {name: y[3 * n + r.start:3 * n + r.stop] for name, r in point.items()}
    tau = column["tau"]
    residual = [("dynamics", structure.robot.dynamics.inverse_function(q, qd, qdd) - tau)]
    if structure.power:
        power = ca.sum1(tau * qd) + ca.dot(w[8 + 2 * n:8 + 3 * n], tau**2) if structure.bus else tau * qd
        residual.append(("power", w[5 + 2 * n] * power - (column["p_plus"] - column["p_minus"])))
    if structure.zone is not None:
        residual.append(("zone", structure.zone.g_function(q) + column.get("sigma", 0)))
    integrand = stage_cost(n, w, tau, qd, qdd, column.get("p_plus"), column.get("p_minus"), column.get("sigma"),
                           structure.smooth)
    return residual, integrand


def duration_bounds(problem: NLPProblem) -> tuple[float, float]:
    """Bounds of the variable T, s: the fixed duration, or FREE_TIME_BOUNDS_S."""
    T = problem.duration_s
    return FREE_TIME_BOUNDS_S if T is None else (T, T)


def point_layout(n: int, power: bool, slack: bool, bus: bool = False) -> tuple[dict[str, slice], int]:
    """The rows of a check point's column of variables and their count: τ (n), then p⁺, p⁻ (n
    each, 1 each on the ``bus``) with the energy's power slacks, then σ (1) with outside mode's slack."""
    pair = 1 if bus else n
    point = rows([("tau", n)] + [("p_plus", pair), ("p_minus", pair)] * power + [("sigma", 1)] * slack)
    return point, sum(s.stop - s.start for s in point.values())


def point_guess(problem: NLPProblem, structure: Structure, point: dict[str, slice], point_rows: int,
                fractions: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """x₀ of the check points' variables, (point_rows, M), from the guess's q, q̇, q̈ (M, n) at
    time fractions (M,): τ by the inverse dynamics, p± the positive and negative parts of the
    scaled power s·τq̇, σ its smallest feasible value."""
    tau = problem.robot.dynamics.inverse(q, qd, qdd)
    column = np.zeros((point_rows, len(fractions)))
    column[point["tau"]] = tau.T
    if structure.power:
        objective = problem.objective
        power = ((tau * qd).sum(axis=1) + tau**2 @ objective.bus_copper_weights)[None, :] if structure.bus \
            else (tau * qd).T
        power = duration_scale(problem) * power
        column[point["p_plus"]], column[point["p_minus"]] = np.maximum(power, 0), np.maximum(-power, 0)
    if structure.slack:
        assert problem.zone_constraint is not None  # the structure's slack is that of the problem's outside mode
        lower, _ = problem.zone_constraint.bounds(fractions)
        column[point["sigma"]] = np.maximum(lower - problem.zone_constraint.zone.g(q), 0)
    return column


def residual_bounds(blocks: Blocks, fractions: np.ndarray, problem: NLPProblem) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of a group's residual rows, each (rows, M), for stages at time fractions
    ``fractions`` (M,). Kinds: zone (the zone constraint's bounds), joint_range, velocity,
    acceleration (the limits), anything else 0 (an equality)."""
    limits, (lo, hi) = problem.limits, problem.robot.bounds.T
    lower, upper = [], []
    for kind, size in blocks:
        if kind == "zone":
            assert problem.zone_constraint is not None  # the zone's rows are made for its constraint only
            low, high = problem.zone_constraint.bounds(fractions)
        else:
            low, high = {"joint_range": (lo, hi), "velocity": (-limits.velocity, limits.velocity),
                         "acceleration": (-limits.acceleration, limits.acceleration)}.get(
                             kind, (np.zeros(size), np.zeros(size)))
            low, high = np.repeat(low[:, None], len(fractions), 1), np.repeat(high[:, None], len(fractions), 1)
        lower.append(np.atleast_2d(low))
        upper.append(np.atleast_2d(high))
    return np.vstack(lower), np.vstack(upper)


def units_of(values: np.ndarray) -> np.ndarray:
    """The units of quantities limited by ``values``: the limits where finite and positive, else 1
    (an unlimited quantity is left unscaled)."""
    values = np.asarray(values, dtype=float)
    return np.where(np.isfinite(values) & (values > 0), values, 1.0)


def range_units(problem: NLPProblem) -> np.ndarray:
    """(n,) each joint's largest |q| in its range, rad or m: the unit of its positions."""
    return units_of(np.abs(problem.robot.bounds).max(axis=1))


def power_units(problem: NLPProblem, structure: Structure) -> np.ndarray:
    """The unit of the energy slacks and their power residuals, W: s·τ_max,i·q̇_max,i per joint
    ((n,)), or their sum on the bus ((1,))."""
    limits = problem.limits
    power = units_of(limits.effort) * units_of(limits.velocity) * duration_scale(problem)
    return np.array([power.sum()]) if structure.bus else power


def point_units(problem: NLPProblem, structure: Structure, point: dict[str, slice], point_rows: int) -> np.ndarray:
    """(point_rows,) the units of a check point's variables: τ_max for τ, :func:`power_units`
    for p±, 1 for σ."""
    units = np.ones(point_rows)
    units[point["tau"]] = units_of(problem.limits.effort)
    if structure.power:
        units[point["p_plus"]] = units[point["p_minus"]] = power_units(problem, structure)
    return units


def residual_units(blocks: Blocks, stages: int, problem: NLPProblem, structure: Structure) -> np.ndarray:
    """(rows, stages) the units of a group's residual rows (order of :func:`residual_bounds`):
    τ_max (dynamics), :func:`power_units` (power), the range's, velocity's and acceleration's
    limits (joint_range, velocity, acceleration), 1 for anything else (the zone's g, continuity,
    the line)."""
    limits = problem.limits
    units = {"dynamics": units_of(limits.effort), "power": power_units(problem, structure),
             "joint_range": range_units(problem), "velocity": units_of(limits.velocity),
             "acceleration": units_of(limits.acceleration)}
    return np.vstack([np.repeat(units.get(kind, np.ones(size))[:, None], stages, 1) for kind, size in blocks])


def scaled(nlp: dict, callbacks: dict[str, ca.Function]) -> tuple[dict, dict[str, ca.Function]]:
    """``nlp`` and its ``callbacks`` (:func:`._stage_nlp.stage_nlp`) in scaled form: the
    variables x̃ = x/d, the residuals e·g and the objective σ·f, with the parameters
    [w; d (n_x); e (n_g); σ].

    A diagonal change of variables and rows, applied to the assembled arrays: ∇f̃ = σ d∘∇f,
    ∂g̃/∂x̃ = diag(e) ∂g/∂x diag(d), ∇²L̃ = diag(d) ∇²(σλ̃_f f + (e∘λ̃)ᵀg) diag(d), all at x = d∘x̃.
    The stage functions are untouched (the compiled libraries serve both forms; this lives
    outside :mod:`._stage_nlp`, whose code names every stage library), and d = e = 1,
    σ = 1 give the unscaled values to the bit (IEEE products by 1 are exact)."""
    x, w = nlp["x"], nlp["p"]
    n_x, n_g, n_w = x.numel(), nlp["g"].numel(), w.numel()
    x_s, p_s = ca.MX.sym("x", n_x), ca.MX.sym("p", n_w + n_x + n_g + 1)
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", n_g)
    w_s, d, e, sigma = p_s[:n_w], p_s[n_w:n_w + n_x], p_s[n_w + n_x:n_w + n_x + n_g], p_s[-1]
    x_of = d * x_s
    f, g = ca.Function("nlp_fg", [x, w], [nlp["f"], nlp["g"]])(x_of, w_s)

    def rescale(matrix: ca.MX, sparsity: ca.Sparsity, left: ca.MX, right: ca.MX) -> ca.MX:
        rows, cols = sparsity.get_triplet()  # of each nonzero, in CasADi's nonzero order
        return ca.MX(sparsity, ca.vec(matrix.nz[:]) * left[rows] * right[cols])

    f_grad, gradient = callbacks["grad_f"](x_of, w_s)
    g_jac, jacobian = callbacks["jac_g"](x_of, w_s)
    hessian = callbacks["hess_lag"](x_of, w_s, sigma * lam_f, e * lam_g)
    jacobian = rescale(jacobian, callbacks["jac_g"].sparsity_out(1), e, d)
    hessian = rescale(hessian, callbacks["hess_lag"].sparsity_out(0), d, d)
    wrapped = {
        "grad_f": ca.Function("nlp_grad_f", [x_s, p_s], [sigma * f_grad, sigma * d * gradient],
                              ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [x_s, p_s], [e * g_jac, jacobian], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [x_s, p_s, lam_f, lam_g], [hessian],
                                ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
    }
    return {"x": x_s, "p": p_s, "f": sigma * f, "g": e * g}, wrapped


def ipopt_solver(nlp: dict, callbacks: dict, ipopt_options: dict) -> tuple[ca.Function, StopOnInterrupt]:
    """IPOPT on ``nlp`` with the assembled derivative ``callbacks`` (:func:`._stage_nlp.stage_nlp`)
    in their scaled form (:func:`scaled`) and the planner's options, and its
    iteration callback that stops it on Ctrl-C (which the solver's owner must keep alive)."""
    nlp, callbacks = scaled(nlp, callbacks)  # its parameters: PlanningNLP.solve's
    stop = StopOnInterrupt(nlp["x"].numel(), nlp["g"].numel(), nlp["p"].numel())
    options: dict[str, Any] = {"print_time": False, "ipopt": {**IPOPT_OPTIONS, **ipopt_options},
                               "iteration_callback": stop}
    return ca.nlpsol("zt_nlp", "ipopt", nlp, {**options, **callbacks}), stop


class PlanningNLP(abc.ABC):
    """The NLP of one :class:`Structure` at one size as an IPOPT solver: a subclass's
    ``__init__(structure, size, ipopt_options)`` sets ``nlp`` and ``callbacks``, ``solver``, its
    ``stop`` callback (:func:`ipopt_solver`) and ``compiled``, and it maps problems and solutions
    with ``bounds``, ``initial`` and ``unpack``, and gives the units of ``scales``."""

    # The most recently used solvers of each thread, by transcription, structure, size, options
    # and compile mode. Per thread: a CasADi solver's memory (IPOPT's iterates, its stats) must
    # not be shared by concurrent calls.
    _local = threading.local()
    CACHE_SIZE = 32
    solver: ca.Function
    stop: StopOnInterrupt
    compiled: bool
    nlp: dict  # the unscaled NLP and its derivative callbacks (._stage_nlp.stage_nlp)
    callbacks: dict[str, ca.Function]

    @abc.abstractmethod
    def __init__(self, structure: Structure, size: int, ipopt_options: dict) -> None:
        """Build the solver of ``structure`` at ``size`` with ``ipopt_options`` (class docstring)."""

    @classmethod
    def of(cls, structure: Structure, size: int, ipopt_options: dict) -> PlanningNLP:
        cache = PlanningNLP._local.__dict__.setdefault("cache", OrderedDict())
        key = (cls.__name__, structure.key(), size, repr(sorted(ipopt_options.items())),
               os.environ.get("ZONETRAJ_NO_COMPILE"))
        if key not in cache:
            cache[key] = cls(structure, size, ipopt_options)
            while len(cache) > cls.CACHE_SIZE:
                cache.popitem(last=False)
        cache.move_to_end(key)
        return cache[key]

    @abc.abstractmethod
    def bounds(self, problem: NLPProblem) -> dict[str, np.ndarray]:
        """lbx, ubx, lbg, ubg of ``problem`` in the NLP's variable and residual order."""

    @abc.abstractmethod
    def initial(self, problem: NLPProblem) -> np.ndarray:
        """x₀ from the problem's guess."""

    @abc.abstractmethod
    def unpack(self, x: np.ndarray) -> tuple[Any, np.ndarray]:
        """The motion of the NLP's variables x, and τ (P, n) at the NLP's own points."""

    @abc.abstractmethod
    def variable_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_x,) the unit of each variable (positions by :func:`range_units`, τ and the slacks by
        :func:`point_units`, the rest by their limits or 1)."""

    @abc.abstractmethod
    def row_units(self, problem: NLPProblem) -> np.ndarray:
        """(n_g,) the unit of each residual row (:func:`residual_units`, in the rows' order)."""

    def scales(self, problem: NLPProblem, x0: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """d, e, σ of the scaled NLP (:func:`scaled`) for ``problem``'s ``scaling``
        parts, 1 for the others: ``variables`` d = the variables' units, ``rows`` e = 1/the
        residuals' units, ``objective`` σ = 1/max(|f(x0)|, 1), so the start's objective (the
        straight line's energy, J) is O(1)."""
        parts = problem.scaling
        n_x, n_g = self.nlp["x"].numel(), self.nlp["g"].numel()
        d = self.variable_units(problem) if "variables" in parts else np.ones(n_x)
        e = 1 / self.row_units(problem) if "rows" in parts else np.ones(n_g)
        sigma = 1.0
        if "objective" in parts:
            f0, _ = self.callbacks["grad_f"](x0, w)
            sigma = 1 / max(abs(float(f0)), 1.0)
        return d, e, sigma

    def solve(self, problem: NLPProblem) -> NLPSolution:
        """Run IPOPT on ``problem`` from its guess; the values are the solution, or the last
        iterate on failure (``success`` tells). Ctrl-C during the solve stops IPOPT at its next
        iteration and raises KeyboardInterrupt (:mod:`._interrupt`)."""
        started = time.perf_counter()
        x0, w, bounds = self.initial(problem), parameters(problem), self.bounds(problem)
        d, e, sigma = self.scales(problem, x0, w)
        arguments = {"x0": x0 / d, "p": np.concatenate([w, d, e, [sigma]]), "lbx": bounds["lbx"] / d,
                     "ubx": bounds["ubx"] / d, "lbg": bounds["lbg"] * e, "ubg": bounds["ubg"] * e}
        with deferred_sigint():
            result = self.solver(**arguments)
        wall = time.perf_counter() - started
        stats = self.solver.stats()
        motion, tau = self.unpack(d * np.asarray(result["x"]).ravel())
        return NLPSolution(motion=motion, tau=tau, objective=float(result["f"]) / sigma,
                           status=str(stats["return_status"]),
                           success=stats["return_status"] in ACCEPTED_STATUSES, iterations=int(stats["iter_count"]),
                           wall_time_s=wall, compiled=self.compiled)
