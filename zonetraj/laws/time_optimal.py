"""Time-optimal motion laws along a joint-space path, by TOPPRA.

The path is given as waypoints (K, n) and interpolated (:mod:`zonetraj.laws.interpolation`: a
C² spline that stays in the joint ranges and the zone); the law is a :class:`MotionLaw` sampled
at dt with τ from the arm's own inverse dynamics.

Constraints: velocity and acceleration limits, and the effort limits through toppra's joint-torque
constraint evaluated by ``robot.dynamics.inverse`` (batched, compiled). Grid rule: N =
max(``gridpoints``, 2·(knot intervals) + 1) points uniform in s. TOPPRA enforces its
constraints at the gridpoints only and overshoots between them (up to ~0.8 % in velocity at
100 points), so the limits handed to it are shrunk by ``margin`` (1 %), the sampled law is
checked against the true limits, and if it still exceeds one the grid is doubled (up to
MAX_GRIDPOINTS). On fine grids TOPPRA's path acceleration chatters between neighbouring
intervals, so a law can keep a last percent of overshoot however fine the grid: then the margin
is doubled (from at least DEFAULT_MARGIN, up to MAX_MARGIN) and the grid starts again;
``law.info["margin"]`` records the one used. The grid is doubled too when the samples' q̈ is
inconsistent with their q̇ (:func:`zonetraj.laws.checks.check_law`): with u = s̈ constant on a
grid interval, q̈ = p′u + p″ṡ² drifts within it (where p″ṡ² changes fast along an active
acceleration limit) and jumps back at the next gridpoint, a sawtooth whose period is the
interval's duration; when that is about the sample period, the samples catch the teeth at a
slowly drifting phase and their q̈ lags Δq̇/Δt for many periods (docs/laws.md). The teeth's
height is proportional to the interval's duration, so halving it halves the lag. The refinement
is finite — at most 5 margins, each with the grid doubled until it would pass MAX_GRIDPOINTS
(from the default grid and margin: 28 TOPPRA solves, 50,800 gridpoints in all) — and a law that
still exceeds a limit, or whose q̈ is still inconsistent, after it is a SolverError.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint
from toppra.algorithm import ParameterizationReturnCode

from zonetraj._core import checks
from zonetraj._core.periods import sample_times
from zonetraj.errors import InputError, SolverError
from zonetraj.laws.checks import LawCheck
from zonetraj.laws.interpolation import JointPath, interpolate_path
from zonetraj.laws.law import MotionLaw, check_sample_period
from zonetraj.model.arguments import check_robot, robot_limits
from zonetraj.model.limits import Limits
from zonetraj.model.passive import coulomb_friction
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

DEFAULT_GRIDPOINTS = 100
MAX_GRIDPOINTS = 6400
DEFAULT_MARGIN = 0.01
MAX_MARGIN = 0.08
# toppra's LP solver misbehaves with infinite bounds; "unlimited" becomes this.
_UNLIMITED = 1e9


class BatchedJointTorqueConstraint(toppra.constraint.JointTorqueConstraint):
    """toppra's joint-torque constraint with the inverse dynamics evaluated as one batch per
    coefficient (a, b, c) instead of one Python call per gridpoint, and the joints' passive forces.

    Rigid arm and springs, as toppra's: τ = a u + b x + c with u = s̈, x = ṡ², c = ID(p, 0, 0),
    a = ID(p, 0, p′) − c, b = ID(p, p′, p″) − c, the velocity-dependent passive efforts taken out.
    Dry friction F sgn(q̇) is F sgn(p′) while the path moves (ṡ > 0), a constant in c; at the last
    gridpoint, where the arm comes to rest decelerating, it is F sgn(q̈) = −F sgn(p′)
    (:func:`zonetraj.model.passive.coulomb_friction`). Damping D q̇ = e √x with e = D p′ is not
    linear in x, so each side of |τ| ≤ τ_lim gets a linear bound that is never below what it
    bounds: the tangent of √x at ``tangent_x`` (x₀ per gridpoint, √x ≤ (x + x₀)/(2√x₀)) where the
    damping adds to |τ|, and the chord from 0 to the velocity limit's x_max (√x ≥ x/√x_max) where
    it subtracts. The constraint is then exact at x = x₀ and conservative elsewhere;
    ``toppra_timing`` takes x₀ from a previous solve.
    """

    def __init__(self, inverse_batch: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
                 tau_lim: np.ndarray, *, passive_batch: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
                 | None = None, frictionloss: np.ndarray | None = None, damping: np.ndarray | None = None,
                 velocity_limit: np.ndarray | None = None,
                 tangent_x: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
        super().__init__(inv_dyn=None, tau_lim=tau_lim, fs_coef=np.zeros(len(tau_lim)),
                         discretization_scheme=toppra.constraint.DiscretizationType.Interpolation)
        n = len(tau_lim)
        self.inverse_batch = inverse_batch
        self.passive_batch = passive_batch
        self.frictionloss = np.zeros(n) if frictionloss is None else np.asarray(frictionloss, dtype=float)
        self.damping = np.zeros(n) if damping is None or tangent_x is None else np.asarray(damping, dtype=float)
        self.velocity_limit = np.full(n, np.inf) if velocity_limit is None else np.asarray(velocity_limit, dtype=float)
        self.tangent_x = tangent_x

    def compute_constraint_params(self, path, gridpoints):
        if path.dof != self.get_dof():
            raise InputError(f"the effort constraint has {self.get_dof()} joints, the path {path.dof}: make the "
                             "constraint with one effort limit per joint of the path's arm")
        p, ps, pss = path(gridpoints), path(gridpoints, 1), path(gridpoints, 2)
        zero = np.zeros_like(p)
        c = self.inverse_batch(p, zero, zero)
        a = self.inverse_batch(p, zero, ps) - c
        b = self.inverse_batch(p, ps, pss) - c
        if self.passive_batch is not None:  # keep the rigid-arm terms only; friction and damping follow
            rest = self.passive_batch(p, zero, zero)
            a -= self.passive_batch(p, zero, ps) - rest
            b -= self.passive_batch(p, ps, pss) - rest
        friction = coulomb_friction(self.frictionloss, ps, pss)
        friction[-1] = -self.frictionloss * np.sign(ps[-1])
        c = c + friction
        e = self.damping * ps  # damping effort D q̇ = e ṡ
        upper_b, upper_c, lower_b, lower_c = b.copy(), c.copy(), b.copy(), c.copy()
        if self.tangent_x is not None and e.any():  # (without tangent_x the damping is zero)
            x0 = np.maximum(self.tangent_x(gridpoints), 1e-12)[:, None]
            with np.errstate(divide="ignore"):
                x_max = np.min((self.velocity_limit / np.abs(ps)) ** 2, axis=1, keepdims=True)
            tangent_b, tangent_c, chord_b = e / (2 * np.sqrt(x0)), e * np.sqrt(x0) / 2, e / np.sqrt(x_max)
            adds = e > 0  # damping raises τ: the upper side takes the tangent, the lower the chord
            upper_b += np.where(adds, tangent_b, chord_b)
            upper_c += np.where(adds, tangent_c, 0.0)
            lower_b += np.where(adds, chord_b, tangent_b)
            lower_c += np.where(adds, 0.0, tangent_c)
        dof = self.get_dof()
        g = np.concatenate([self.tau_lim[:, 1], -self.tau_lim[:, 0]])
        return toppra.constraint.canlinear_colloc_to_interpolate(
            np.hstack([a, -a]), np.hstack([upper_b, -lower_b]), np.hstack([upper_c, -lower_c]), np.eye(2 * dof), g,
            None, None, gridpoints, identical=True)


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
                              "cannot be traversed there under the limits", solver="toppra")
        t = np.concatenate([[0.0], np.cumsum(2 * ds / mean_speed)])
        return cls(path=path, s=s, sd=sd, t=t, u=(sd[1:] ** 2 - sd[:-1] ** 2) / (2 * ds))

    @property
    def duration_s(self) -> float:
        """The time at the last gridpoint, s."""
        return float(self.t[-1])

    def parameter(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """t, s, ṡ, s̈ (M,) at period dt, the duration rounded up to whole periods by slowing
        the whole motion uniformly (:func:`~zonetraj._core.periods.sample_times`)."""
        t, slow = sample_times(self.duration_s, dt)
        tau = np.minimum(t * slow, self.duration_s)  # time in the TOPPRA solution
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


def symmetric_bounds(values: np.ndarray) -> np.ndarray:
    """(n, 2) toppra bounds [−v, v] of limits ``values`` (n,), inf replaced by a large number."""
    finite = np.where(np.isinf(values), _UNLIMITED, values)
    return np.column_stack([-finite, finite])


def _constraints(robot: Robot, limits: Limits, scale: float, tangent_x: Callable[[np.ndarray], np.ndarray] | None = None
                 ) -> dict[str, toppra.constraint.Constraint]:
    """The limits (shrunk by ``scale``) as toppra constraints; damping enters the effort constraint
    only with ``tangent_x`` (see :class:`BatchedJointTorqueConstraint`)."""
    constraints = {
        "velocity": toppra.constraint.JointVelocityConstraint(symmetric_bounds(limits.velocity * scale)),
        "acceleration": toppra.constraint.JointAccelerationConstraint(symmetric_bounds(limits.acceleration * scale)),
    }
    if np.isfinite(limits.effort).any():
        dyn = robot.dynamics
        constraints["effort"] = BatchedJointTorqueConstraint(
            dyn.inverse, symmetric_bounds(limits.effort * scale), passive_batch=dyn.passive,
            frictionloss=dyn.frictionloss, damping=dyn.damping, velocity_limit=limits.velocity * scale,
            tangent_x=tangent_x)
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
            f"{static[i, j]:.4g} {_where(path, grid, int(i))}: no speed can hold it; raise the limit or move the path")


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
    n_grid = max(checks.integer(gridpoints, "gridpoints", minimum=2), 2 * (len(path.s_knots) - 1) + 1)
    grid = np.linspace(0.0, path.length, n_grid)
    if np.isfinite(limits.effort).any() and (problem := _static_effort_problem(robot, path, grid, limits)):
        raise SolverError(f"TOPPRA found no feasible timing: {problem}", solver="toppra", violated="effort")
    # Damping bounds need the path speeds they are tangent at: a first solve without them
    # (a guess only), then two with the bounds at the speeds of the solve before.
    damped = np.isfinite(limits.effort).any() and robot.dynamics.damping.any()
    tangent_x = None
    for _ in range(3 if damped else 1):
        constraints = _constraints(robot, limits, 1.0 - margin, tangent_x)
        timing = _solve(path, constraints, grid)
        # x₀(s) at the solve's gridpoints, an array of them → an array (np.interp's array overload)
        tangent_x = functools.partial[np.ndarray](np.interp, xp=timing.s, fp=timing.sd**2)
    return timing


def _solve(path: JointPath, constraints: dict, grid: np.ndarray) -> PathTiming:
    algorithm = _toppra(path, list(constraints.values()), grid)
    try:
        _, sd, _, controllable = algorithm.compute_parameterization(0.0, 0.0, return_data=True)
        status = algorithm.problem_data.return_code.name
    except ZeroDivisionError:  # toppra's seidel LP on a degenerate empty set
        sd, controllable, status = None, None, "LP division by zero"
    if status != ParameterizationReturnCode.Ok.name or sd is None or np.isnan(sd).any():
        raise SolverError("TOPPRA found no feasible timing: "
                          + _explain_uncontrollable(path, constraints, grid, controllable, status),
                          solver="toppra", status=status)
    return PathTiming.from_speeds(path, grid, sd)


KINEMATIC_AND_EFFORT = ("velocity limits", "acceleration limits", "effort limits")
# The findings a finer grid cures: TOPPRA's overshoot of the limits between gridpoints, and
# the q̈ sawtooth of its constant path acceleration per interval (module docstring).
REFINED = (*KINEMATIC_AND_EFFORT, "qdd consistent with qd")


def toppra_law(robot: Robot, path: np.ndarray, limits: Limits, zone: ZoneLike | None = None, dt: float = 1e-3, *,
               gridpoints: int = DEFAULT_GRIDPOINTS, margin: float = DEFAULT_MARGIN) -> MotionLaw:
    """The time-optimal motion law along the waypoints ``path`` (K, n), rest to rest: optimal on the
    interpolated path, which drops waypoints closer than 1 % of its length (docs/laws.md), so it
    may pass a dropped waypoint at ``law.info["waypoint_distance"]`` (rad and m mixed).

    Args:
        limits: velocity, acceleration and effort limits (jerk is not limited by TOPPRA).
        zone: if given, the interpolated path is kept inside it (and the law is checked).
        dt: sample period, s.
        gridpoints: the smallest TOPPRA grid (see the module docstring for the rule).
        margin: share by which the limits given to TOPPRA are shrunk.

    Raises:
        InputError: bad path or options, or the path cannot be interpolated inside the zone.
        SolverError: TOPPRA infeasible (which limit, where), or a limit still exceeded between
            gridpoints (or q̈ still inconsistent with q̇) when the refinement (module docstring)
            is used up.
    """
    check_sample_period(dt)
    robot_limits(check_robot(robot), limits)
    joint_path = interpolate_path(robot, path, zone)
    solves = total_gridpoints = 0
    for used_margin in refinement_margins(margin):
        n_grid = gridpoints
        while True:
            timing = toppra_timing(robot, joint_path, limits, gridpoints=n_grid, margin=used_margin)
            solves, total_gridpoints = solves + 1, total_gridpoints + len(timing.s)
            law = MotionLaw.from_samples(robot, timing.sample(dt), method="toppra", limits=limits, zone=zone,
                                         info={"gridpoints": len(timing.s), "margin": used_margin,
                                               "attempts": solves, "knots_inserted": joint_path.inserted,
                                               "waypoint_distance": joint_path.waypoint_distance(path),
                                               "unrounded_duration": timing.duration_s})
            report = law.check(robot, limits, zone)
            over = [f for f in report.findings if f.name in REFINED and not f.ok]
            if not over:
                _raise_on_geometry(report)
                return law
            n_grid = 2 * len(timing.s)
            if n_grid > MAX_GRIDPOINTS:
                break
    limit = over[0].name in KINEMATIC_AND_EFFORT
    raise SolverError(f"TOPPRA's law still {'exceeds a limit' if limit else 'has q̈ inconsistent with q̇'} between "
                      f"gridpoints after {solves} solves ({total_gridpoints} gridpoints in all, up to "
                      f"{len(timing.s)} per solve, margins up to {used_margin:g}): {over[0].line()}; smooth the path "
                      f"or {'relax that limit' if limit else 'sample it at a shorter dt'}", solver="toppra",
                      iterations=solves, violated=over[0].name)


def refinement_margins(margin: float) -> list[float]:
    """The margins :func:`toppra_law` tries in turn: ``margin``, then doubled, from at least
    DEFAULT_MARGIN (so that a margin of 0 also grows), while ≤ MAX_MARGIN. TOPPRA's path
    acceleration chatters on fine grids, so refining alone may never clear the last percent of
    overshoot between gridpoints: shrinking the limits it sees does."""
    margins, larger = [margin], max(2 * margin, DEFAULT_MARGIN)
    while larger <= MAX_MARGIN:
        margins.append(larger)
        larger *= 2
    return margins


def _raise_on_geometry(report: LawCheck) -> None:
    for name in ("joint ranges", "zone"):
        if name in [f.name for f in report.findings] and not report[name].ok:
            raise SolverError(f"the sampled law leaves {name} between the interpolation's check points: "
                              f"{report[name].line()}; give a denser path", solver="toppra", violated=name)
