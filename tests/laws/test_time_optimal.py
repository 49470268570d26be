"""TOPPRA motion laws: limits between gridpoints, time-optimality, infeasible paths named."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import toppra

from tests.laws.ellipse_zone import CURVED, EllipseZone
from zonetraj.errors import InputError, SolverError
from zonetraj.laws import MotionLaw, checks, time_optimal, toppra_law, toppra_timing
from zonetraj.laws.interpolation import interpolate_path
from zonetraj.laws.time_optimal import BatchedJointTorqueConstraint
from zonetraj.model import Limits
from zonetraj.planning import PlanOptions, SolverOptions, plan
from zonetraj.study import draw_pairs, pair_duration

STRAIGHT = np.linspace([0.5, -0.2, -1.0], [2.5, 0.2, 1.0], 4)


def limit_ratios(law, limits):
    """(N,) the largest of |q̇|/v, |q̈|/a, |τ|/effort over the joints at each sample."""
    return np.column_stack([np.abs(law.qd) / limits.velocity, np.abs(law.qdd) / limits.acceleration,
                            np.abs(law.tau) / limits.effort]).max(axis=1)


def test_batched_torque_constraint_equals_toppras_per_point_one(rpr3, limits):
    spline = interpolate_path(rpr3, CURVED).spline
    grid = np.linspace(0, spline.path_interval[1], 50)
    tau_lim = np.column_stack([-limits.effort, limits.effort])
    reference = toppra.constraint.JointTorqueConstraint(
        rpr3.dynamics.inverse, tau_lim, np.zeros(3),
        discretization_scheme=toppra.constraint.DiscretizationType.Interpolation)
    ours = BatchedJointTorqueConstraint(rpr3.dynamics.inverse, tau_lim, passive_batch=rpr3.dynamics.passive)
    rng = np.random.default_rng(0)
    u, x = rng.normal(size=(len(grid), 1)) * 3, rng.random((len(grid), 1)) * 4
    rows = [F @ (a * u + b * x + c).T - g[:, None]
            for a, b, c, F, g, *_ in (ours.compute_constraint_params(spline, grid),
                                      reference.compute_constraint_params(spline, grid))]
    np.testing.assert_allclose(rows[0], rows[1], rtol=1e-12, atol=1e-12)  # the same rows F(a u + b x + c) ≤ g


def test_a_torque_constraint_of_another_arm_than_the_path_is_an_input_error(rpr3, limits):
    spline = interpolate_path(rpr3, CURVED).spline
    bounds = np.column_stack([-limits.effort, limits.effort])[:2]
    two_joints = BatchedJointTorqueConstraint(rpr3.dynamics.inverse, bounds)
    with pytest.raises(InputError, match="the effort constraint has 2 joints, the path 3"):
        two_joints.compute_constraint_params(spline, np.linspace(0, spline.path_interval[1], 5))


def test_toppra_matches_the_closed_form_trapezoid_on_a_one_joint_move(rpr3):
    limits = Limits.for_robot(rpr3, effort=np.inf)
    path = np.array([[0.5, 0.1, 0.3], [2.5, 0.1, 0.3]])
    law = toppra_law(rpr3, path, limits, gridpoints=1000, margin=0.01)
    v, a = 0.99 * limits.velocity[0], 0.99 * limits.acceleration[0]
    distance = 2.0
    assert distance > v ** 2 / a  # the velocity limit is reached: a trapezoid
    assert law.info["unrounded_duration"] == pytest.approx(distance / v + v / a, rel=2e-3)
    assert law.duration_s == pytest.approx(np.ceil(law.info["unrounded_duration"] / 1e-3) * 1e-3, abs=1e-12)


@pytest.mark.parametrize("path", [STRAIGHT, CURVED], ids=["straight", "curved"])
def test_toppra_law_respects_every_limit_and_rides_one_almost_always(rpr3, limits, path):
    law = toppra_law(rpr3, path, limits, zone=EllipseZone(), gridpoints=800)
    report = law.check(rpr3, limits, EllipseZone())
    assert report.ok, report.summary()
    ratios = limit_ratios(law, limits)
    assert ratios.max() <= 1.0
    assert np.mean(ratios >= 0.97) >= 0.95  # time-optimal: some limit is active at almost every instant


def test_toppra_grid_is_doubled_until_the_law_keeps_the_limits(rpr3, limits):
    swinging = np.array([[0.5, -0.3, -1.0], [1.2, 0.3, 0.8], [1.8, -0.2, -0.5], [2.5, 0.3, 1.0]])
    coarse = toppra_timing(rpr3, interpolate_path(rpr3, swinging), limits, gridpoints=3, margin=0.0)
    assert len(coarse.s) == 7  # the grid rule: 2 points per knot interval
    overshoot = MotionLaw.from_samples(rpr3, coarse.sample(1e-3), method="toppra").check(rpr3, limits)
    assert not overshoot["velocity limits"].ok  # between 7 gridpoints TOPPRA overshoots (by ~20 %)
    law = toppra_law(rpr3, swinging, limits, gridpoints=3, margin=0.0)
    assert law.info["gridpoints"] in {7 * 2 ** k for k in range(1, 10)}
    assert law.check(rpr3, limits).ok


@pytest.fixture(scope="module")
def seed5_p12(rpr3, rpr3_zone, limits):
    """The waypoints of the inside plan (energy, at the pair's T) of pair p12 of ``zonetraj run --seed 5``,
    planned with both starts as it was then (the direct start alone, the default since, ends elsewhere)."""
    pair = next(p for p in draw_pairs(rpr3, rpr3_zone, 15, seed=5) if p.name == "p12")
    duration_s = pair_duration(rpr3, pair.start, pair.goal, limits)
    return plan(rpr3, pair.start, pair.goal, zone=rpr3_zone, mode="inside", objective="energy", duration_s=duration_s,
                options=PlanOptions(limits=limits, solver=SolverOptions(starts=("direct", "coarse")))).path


def test_toppra_grid_is_doubled_until_qdd_is_consistent_with_qd(rpr3, rpr3_zone, limits, seed5_p12):
    """On seed 5's p12 the grid that keeps the limits has intervals of ~1 ms, the sample period:
    q̈'s sawtooth (constant s̈ per interval) is aliased and the 1 ms samples' q̈ lags Δq̇/Δt past
    the check's allowance, while the same motion sampled at 0.1 ms is consistent. The law
    comes from the doubled grid and passes its check."""
    law = toppra_law(rpr3, seed5_p12, limits, zone=rpr3_zone)
    assert law.check(rpr3, limits, rpr3_zone).ok, law.check(rpr3, limits, rpr3_zone).summary()
    coarse = toppra_timing(rpr3, interpolate_path(rpr3, seed5_p12, rpr3_zone), limits,
                           gridpoints=law.info["gridpoints"] // 2, margin=law.info["margin"])
    aliased = MotionLaw.from_samples(rpr3, coarse.sample(1e-3), method="toppra").check(rpr3, limits)
    assert all(aliased[name].ok for name in time_optimal.KINEMATIC_AND_EFFORT)  # the limits did not refine it
    assert not aliased["qdd consistent with qd"].ok
    assert MotionLaw.from_samples(rpr3, coarse.sample(1e-4), method="toppra").check(rpr3, limits).ok


def test_a_qdd_inconsistency_the_refinement_does_not_cure_is_named(rpr3, limits, monkeypatch):
    """A law whose q̈ stays inconsistent with q̇ (planted: the finding always fails) ends the
    refinement with a SolverError naming that finding, after every margin and grid."""
    def inconsistent(*args):
        velocity, acceleration = real_consistency(*args)
        return [velocity, dataclasses.replace(acceleration, ok=False)]

    def counted(*args, **kwargs):
        grids.append(kwargs["gridpoints"])
        return real_timing(*args, **kwargs)

    real_consistency, real_timing, grids = checks._check_consistency, time_optimal.toppra_timing, []
    monkeypatch.setattr(checks, "_check_consistency", inconsistent)
    monkeypatch.setattr(time_optimal, "toppra_timing", counted)
    monkeypatch.setattr(time_optimal, "MAX_GRIDPOINTS", 400)  # keeps it quick
    with pytest.raises(SolverError, match=r"still has q̈ inconsistent with q̇ between gridpoints after \d+ solves "
                                          r".*qdd consistent with qd.*sample it at a shorter dt") as failure:
        toppra_law(rpr3, CURVED, limits)
    assert failure.value.violated == "qdd consistent with qd" and failure.value.iterations == len(grids)
    margins = time_optimal.refinement_margins(time_optimal.DEFAULT_MARGIN)
    assert grids.count(time_optimal.DEFAULT_GRIDPOINTS) == len(margins)  # every margin, each from the default grid


@pytest.mark.parametrize("path", [CURVED, np.linspace([0.5, -0.45, 0.0], [2.5, 0.45, 0.0], 5)],
                         ids=["curved", "q3 still"])  # q3 still: toppra's own LP divides by zero here
def test_toppra_names_the_effort_limit_gravity_breaks(rpr3, path):
    weak = Limits.for_robot(rpr3, effort=[20.0, 50.0, 1.0])
    static = rpr3.dynamics.inverse(path[0], np.zeros(3), np.zeros(3))[2]
    with pytest.raises(SolverError, match=rf"effort limit of joint 3 \(1\) is below the static \(gravity\) "
                                          rf"effort {abs(static):.4g} at s = 0 of"):
        toppra_law(rpr3, path, weak)


def test_toppra_is_deterministic(rpr3, limits):
    first, second = (toppra_law(rpr3, CURVED, limits) for _ in range(2))
    assert np.array_equal(first.q, second.q) and np.array_equal(first.tau, second.tau)


@pytest.mark.parametrize("dt", [0.0, -1e-3, 0.5, np.nan])
def test_bad_sample_period_is_rejected(rpr3, limits, dt):
    with pytest.raises(InputError, match="sample period"):
        toppra_law(rpr3, CURVED, limits, dt=dt)


def test_toppra_failure_reports_its_status_and_where_it_broke(rpr3, limits, monkeypatch):
    from toppra.algorithm import ParameterizationReturnCode

    def broken(self, sd_start, sd_end, return_data=False):
        controllable = np.zeros((self._N + 1, 2))
        controllable[:6] = np.nan  # the backward pass lost every velocity at gridpoint 5
        self.problem_data.return_code = ParameterizationReturnCode.FailUncontrollable
        return None, None, None, controllable

    monkeypatch.setattr(toppra.algorithm.TOPPRA, "compute_parameterization", broken)
    joint_path = interpolate_path(rpr3, CURVED)
    grid = np.linspace(0, joint_path.length, 100)
    with pytest.raises(SolverError, match=rf"status FailUncontrollable: no path speed at s = {grid[5]:.4g} of "
                                          r".* under the velocity \+ acceleration \+ effort limits"):
        toppra_law(rpr3, CURVED, limits)


@pytest.fixture(scope="module")
def tight_shoulder(rpr3):
    """rpr3's limits with joint 1's effort cut from 20 to 7 N·m."""
    return Limits.for_robot(rpr3, effort=[7.0, 50.0, 15.0])


def test_toppra_rides_a_tightened_effort_limit(rpr3, limits, tight_shoulder):
    """On CURVED the default limits leave joint 1 at 13.5 of its 20 N·m; at 7 N·m the effort
    limit binds: the law slows down, rides it (≥ 97 %) and never exceeds it."""
    fast = toppra_law(rpr3, CURVED, limits)
    assert np.abs(fast.tau[:, 0]).max() > 1.5 * tight_shoulder.effort[0]  # the problem is real
    law = toppra_law(rpr3, CURVED, tight_shoulder)
    assert law.check(rpr3, tight_shoulder).ok
    ratio = np.abs(law.tau[:, 0]) / tight_shoulder.effort[0]
    assert 0.97 <= ratio.max() <= 1.0
    assert law.duration_s > 1.1 * fast.duration_s
    assert law.info["attempts"] <= 2  # no refinement is needed: seconds, not minutes


@pytest.mark.parametrize("margin", [0.0, 0.01])
def test_a_limit_toppra_does_not_see_fails_after_bounded_work(rpr3, tight_shoulder, margin, monkeypatch):
    """With the effort constraint lost, refining the grid and the margin cannot help: the law
    fails with a SolverError after a bounded number of TOPPRA solves instead of hanging
    (at margin 0 the margin once never grew and the loop never ended)."""
    def without_effort(*args, **kwargs):
        kept = real_constraints(*args, **kwargs)
        kept.pop("effort")
        return kept

    def counted(*args, **kwargs):
        grids.append(kwargs["gridpoints"])
        assert len(grids) <= 35, "the refinement does not end"  # 5 margins × 7 grids of 100 … 6400
        assert grids[-1] <= 6400, "the grid grows past MAX_GRIDPOINTS"
        return real_timing(*args, **kwargs)

    real_constraints, real_timing, grids = time_optimal._constraints, time_optimal.toppra_timing, []
    monkeypatch.setattr(time_optimal, "_constraints", without_effort)
    monkeypatch.setattr(time_optimal, "toppra_timing", counted)
    with pytest.raises(SolverError, match=r"still exceeds a limit between gridpoints after \d+ solves .* effort "
                                          r"limits.*relax that limit") as failure:
        toppra_law(rpr3, CURVED, tight_shoulder, margin=margin)
    assert failure.value.solver == "toppra" and failure.value.violated == "effort limits"
    assert failure.value.iterations == len(grids)
    assert sum(grids) <= 5 * 2 * 6400


def test_passive_effort_bounds_hold_the_exact_effort_and_touch_it_at_their_speed(passive3):
    """On passive3 (damping, springs, friction): at every interior gridpoint and random (u, x)
    below the velocity limit, the upper rows are never below the exact τ = ID(p, p′√x, p′u + p″x)
    and the lower rows never above it; at the tangent's x₀ the side the damping loads is exact."""
    dyn, limits = passive3.dynamics, Limits.for_robot(passive3)
    spline = interpolate_path(passive3, CURVED).spline
    grid = np.linspace(0, spline.path_interval[1], 40)
    x0 = np.linspace(0.2, 1.0, len(grid))
    constraint = BatchedJointTorqueConstraint(
        dyn.inverse, np.column_stack([-limits.effort, limits.effort]), passive_batch=dyn.passive,
        frictionloss=dyn.frictionloss, damping=dyn.damping, velocity_limit=limits.velocity,
        tangent_x=lambda s: np.interp(s, grid, x0))
    a, b, c, *_ = constraint.compute_constraint_params(spline, grid)
    n = passive3.n
    p, ps, pss = spline(grid), spline(grid, 1), spline(grid, 2)
    x_max = np.min((limits.velocity / np.abs(ps)) ** 2, axis=1)
    rng = np.random.default_rng(1)
    for x in [x0, *(rng.random((6, len(grid))) * x_max)]:
        u = rng.normal(size=len(grid)) * 2
        exact = dyn.inverse(p, ps * np.sqrt(x)[:, None], ps * u[:, None] + pss * x[:, None])[:-1]
        rows = (a[:, :2 * n] * u[:, None] + b[:, :2 * n] * x[:, None] + c[:, :2 * n])[:-1]
        upper, lower = rows[:, :n], -rows[:, n:]
        assert (upper >= exact - 1e-9).all() and (lower <= exact + 1e-9).all()
    exact = dyn.inverse(p, ps * np.sqrt(x0)[:, None], ps + pss * x0[:, None])[:-1]
    rows = (a[:, :2 * n] + b[:, :2 * n] * x0[:, None] + c[:, :2 * n])[:-1]
    loaded = np.where(dyn.damping * ps[:-1] > 0, rows[:, :n], -rows[:, n:])
    np.testing.assert_allclose(loaded, exact, atol=1e-9)


def test_toppra_law_on_a_damped_arm_with_friction_rides_its_effort_limits(passive3):
    """Tight effort limits on passive3: the law keeps every limit with the exact passive forces
    (τ from inverse dynamics, Coulomb friction), and the effort limits bind."""
    limits = Limits.for_robot(passive3, effort=np.array([8.0, 20.0, 10.0]))
    law = toppra_law(passive3, CURVED, limits, gridpoints=400)
    report = law.check(passive3, limits)
    assert report.ok, report.summary()
    assert (np.abs(law.tau) / limits.effort).max(axis=0)[:2].min() >= 0.97
