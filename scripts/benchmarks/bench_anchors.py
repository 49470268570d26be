"""The anchors side by side: zonetraj's planner and Crocoddyl's BoxFDDP on the same UR5 and Panda problems.

    python scripts/benchmarks/bench_anchors.py [--arms ur5,panda] [--pairs 3] [--knots 100]
                                               [--max-iterations 200,1000] [--substeps 10]

Crocoddyl and the Pinocchio it runs on are the optional extra ``anchors`` (pyproject.toml), which
must not replace the Pinocchio other tools use; a venv that sees the system's packages holds it::

    python -m venv --system-site-packages /work/venv-anchors
    /work/venv-anchors/bin/pip install --ignore-installed crocoddyl==3.2.1 pin==4.0.0 numpy==<the system's>
    PYTHONPATH=$PWD /work/venv-anchors/bin/python scripts/benchmarks/bench_anchors.py

(the extra's pins, ``.[anchors]``. ``--ignore-installed``: Pinocchio's wheels find their shared
libraries by a path relative to themselves and the system's cmeel path comes first on sys.path,
so the whole cmeel stack (eigenpy, coal, boost, …) must sit in the venv, not half in the
system's; numpy pinned to the system's so that the system's compiled packages keep theirs. The
venv gets example-robot-data 5.0.0, whose UR5 and Panda URDFs are 6.0.0's byte for byte.)

The problems are those of ``zonetraj run ARM --pairs 3``: the pairs ``zonetraj.study.draw_pairs``
draws in the default zone from seed 0, each at the study's T (``zonetraj.study.pair_duration``),
free mode, minimum energy. Each is given to

- **zonetraj**: ``plan(robot, start, goal, zone, "free", "energy", duration_s=T)``;
- **Crocoddyl** BoxFDDP: ``--knots`` RK4-integrated free-dynamics action models of the same URDF
  through Pinocchio with the same joints locked (bench_arms' Pinocchio model, M checked equal to
  zonetraj's first), the torque box from the model's effort limits, a smoothed energy
  Σ√((τᵢq̇ᵢ)² + ε²) per knot (``--epsilon``), zonetraj's own regularization ρ∫Σ(q̈ᵢ/q̈max,ᵢ)² dt,
  the joint ranges, q̇ and q̈ limits as quadratic barriers (``--limit-weight`` on their fraction
  of the limit squared), the goal state with zero velocity as a terminal cost (``--goal-weight``);
  warm-started from the straight line with the cubic time law and the gravity torque on it.

Every solution is judged by one definition (:func:`evaluate`): sampled on a common grid of
``--substeps`` points a knot interval (both one-sided limits at the knots, where Crocoddyl's
piecewise-constant control makes q̈ jump), q̇ and q̈ from the solver's own integration (zonetraj:
its motion's exact derivatives; Crocoddyl: its RK4 rollout from each knot's state under that
knot's control, at the fine step, q̈ its forward dynamics), τ from MuJoCo's ``mj_inverse`` on the
arm's compiled model (zonetraj.replay's inverse replay), energy ∫Σ|τᵢq̇ᵢ| dt by the trapezoid rule,
and the peak use of each limit (joint range: |2q − lo − hi|/(hi − lo); q̇, q̈, τ: |x|/limit; 1 is at
the limit). CPU time (``time.process_time``: the machine is shared) of the whole solve, problem
construction included; ratios are against zonetraj's plan of the same pair in the same run.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from zonetraj.errors import ZonetrajError
from zonetraj.model import Limits, Robot, load_robot
from zonetraj.planning import plan, straight_line
from zonetraj.planning.objectives import DEFAULT_REGULARIZATION
from zonetraj.replay.engine import replay_model
from zonetraj.replay.inverse import mujoco_inverse
from zonetraj.replay.metrics import ReplayMetrics
from zonetraj.study import DEFAULT_SEED, draw_pairs, pair_duration
from zonetraj.zones import Zone, analyze

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_arms import _pinocchio  # the same Pinocchio model of the arm's file

KINDS = ("range", "q̇", "q̈", "τ")
MISSING = ('crocoddyl is not importable: pip install ".[anchors]" (crocoddyl 3.2.1, pin 4.0.0) into a venv of its own '
           "(the docstring of scripts/benchmarks/bench_anchors.py)")


@dataclass(frozen=True)
class Evaluation:
    """One solution judged by one definition: ``energy_J`` (J, MuJoCo's τ) and the peak use of
    each limit of KINDS (fractions; ≤ 1 keeps it)."""

    energy_J: float
    use: dict[str, float]

    @property
    def worst_violation(self) -> float:
        """The largest excess over a limit, as a fraction of it (0 when every limit is kept)."""
        return max(0.0, max(self.use.values()) - 1.0)


def evaluate(robot: Robot, limits: Limits, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
             qdd: np.ndarray) -> Evaluation:
    """Energy and limit use of the motion sampled at t (M,) s, nondecreasing (a repeated time
    holds both sides of a jump in q̈), with q, qd, qdd (M, n) in rad, rad/s, rad/s² (or m…): τ
    from MuJoCo's ``mj_inverse`` on the robot's replay model (zonetraj.replay) with its joint-limit
    constraints off: beyond a range end they would add their own force, counted here as a range
    violation instead."""
    model = replay_model(robot)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    tau = mujoco_inverse(model, q, qd, qdd)
    metrics = ReplayMetrics.of(t, q, qd, tau, limits.effort, np.zeros_like(q))
    low, high = robot.bounds.T
    use = {"range": float(np.max(np.abs(2 * q - low - high) / (high - low))),
           "q̇": float(np.max(np.abs(qd) / limits.velocity)),
           "q̈": float(np.max(np.abs(qdd) / limits.acceleration)),
           "τ": float(np.nanmax(metrics.peak_effort_fraction))}
    return Evaluation(metrics.energy_J, use)


def knot_grid(duration_s: float, knots: int, substeps: int) -> np.ndarray:
    """(knots·(substeps+1),) s: ``substeps`` + 1 uniform times on each of ``knots`` equal
    intervals of [0, duration_s], each interior knot time twice (the end of one interval and the
    start of the next)."""
    step = duration_s / knots
    return (np.arange(knots)[:, None] * step + np.linspace(0.0, step, substeps + 1)[None, :]).ravel()


@dataclass(frozen=True)
class Solution:
    """A solver's answer to one problem: CPU s, iterations, status words, end error (max of
    |q(T) − goal| rad and |q̇(T)| rad/s) and its evaluation."""

    solver: str
    cpu_s: float
    iterations: int
    status: str
    end_error: float
    evaluation: Evaluation


def zonetraj_solution(robot: Robot, zone: Zone, start: np.ndarray, goal: np.ndarray, duration_s: float,
                      grid: np.ndarray) -> Solution:
    """zonetraj's free/energy plan of the pair, evaluated on ``grid`` (its motion's exact q, q̇, q̈)."""
    started = time.process_time()
    result = plan(robot, start, goal, zone, "free", "energy", duration_s=duration_s)
    cpu_s = time.process_time() - started
    t, q, qd, qdd = result.motion.evaluate(grid)
    end = max(np.abs(q[-1] - goal).max(), np.abs(qd[-1]).max())
    return Solution("zonetraj", cpu_s, result.iterations, result.solver_status, float(end),
                    evaluate(robot, Limits.for_robot(robot), t, q, qd, qdd))


@dataclass(frozen=True)
class CrocoddylSettings:
    """Crocoddyl's problem: knots N, the energy's smoothing ε (W), the barrier and goal weights,
    the iteration cap and the rollout's substeps a knot interval."""

    knots: int = 100
    epsilon: float = 0.1
    limit_weight: float = 1e6
    goal_weight: float = 1e7
    max_iterations: int = 200
    substeps: int = 10


def _pinocchio_model(robot: Robot):
    """Pinocchio's model of the arm (bench_arms), M checked against zonetraj's at random q."""
    import pinocchio

    model, configuration, order = _pinocchio(robot)
    if model.nq != robot.n or model.nv != robot.n or list(order) != list(range(robot.n)):
        raise SystemExit(f"{robot.name}: Pinocchio's joints (nq {model.nq}, nv {model.nv}, order {order}) are not "
                         "zonetraj's: this bench handles revolute and prismatic arms in file order only")
    model.armature[:] = robot.dynamics.armature
    data = model.createData()
    for q in np.random.default_rng(0).uniform(*robot.bounds.T, size=(5, robot.n)):
        mass = pinocchio.crba(model, data, configuration(q))
        mass = np.triu(mass) + np.triu(mass, 1).T
        error = np.abs(mass - robot.dynamics.M(q)).max() / np.abs(mass).max()
        if error > 1e-9:
            raise SystemExit(f"{robot.name}: Pinocchio's M differs from zonetraj's by {error:.1e} relative")
    return model


def _check_accelerations(robot: Robot, state, actuation) -> None:
    """Crocoddyl's forward dynamics against MuJoCo's inverse dynamics at random states: with a
    Pinocchio Crocoddyl was not built for (pin 4.1.0 for Crocoddyl 3.2.1) its accelerations are wrong."""
    import crocoddyl
    import pinocchio

    free = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation,
                                                            crocoddyl.CostModelSum(state, actuation.nu))
    data = free.createData()
    rng = np.random.default_rng(1)
    q = rng.uniform(*robot.bounds.T, size=(5, robot.n))
    qd = rng.normal(size=q.shape)
    tau = rng.uniform(-1, 1, size=q.shape) * Limits.for_robot(robot).effort
    qdd = np.empty_like(q)
    for k in range(len(q)):
        free.calc(data, np.concatenate([q[k], qd[k]]), tau[k])
        qdd[k] = data.xout
    model = replay_model(robot)
    model.dof_damping[:] = 0  # Crocoddyl's free dynamics have none (the Panda's URDF: 0.003 N·m·s)
    error = np.abs(mujoco_inverse(model, q, qd, qdd) - tau).max() / np.abs(tau).max()
    if error > 1e-8:
        raise SystemExit(f"Crocoddyl {crocoddyl.__version__} with pin {pinocchio.__version__}: its accelerations give "
                         f"back τ to {error:.1e} relative in MuJoCo's inverse dynamics, not ~1e-12: install the "
                         "versions of the extra (pip install \".[anchors]\")")


def crocoddyl_solution(robot: Robot, start: np.ndarray, goal: np.ndarray, duration_s: float,
                       settings: CrocoddylSettings) -> Solution:
    """Crocoddyl BoxFDDP on the pair (module docstring), its RK4 rollout evaluated on the grid."""
    import crocoddyl
    import pinocchio

    started = time.process_time()
    limits = Limits.for_robot(robot)
    model = _pinocchio_model(robot)
    state = crocoddyl.StateMultibody(model)
    actuation = crocoddyl.ActuationModelFull(state)
    n, nu = robot.n, actuation.nu
    low, high = robot.bounds.T

    class Power(crocoddyl.ResidualModelAbstract):
        """r = τ ⊙ q̇ (n,), the joints' mechanical powers, W."""

        def __init__(self) -> None:
            crocoddyl.ResidualModelAbstract.__init__(self, state, n, nu, False, True, True)

        def calc(self, data, x, u) -> None:
            data.r[:] = u * x[n:]

        def calcDiff(self, data, x, u) -> None:
            data.Rx[:, n:] = np.diag(u)
            data.Ru[:, :] = np.diag(x[n:])

    zero = np.zeros(2 * n)
    rho = DEFAULT_REGULARIZATION["energy"]
    running = crocoddyl.CostModelSum(state, nu)
    running.addCost("energy", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelSmooth1Norm(n, settings.epsilon**2), Power()), 1.0)
    acceleration = crocoddyl.ResidualModelJointAcceleration(state, nu)
    # Weighted quadratic activations are ½Σwᵢrᵢ²: weight 2ρ makes ρΣ(q̈ᵢ/q̈max,ᵢ)², zonetraj's.
    running.addCost("regularization", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuad(limits.acceleration**-2), acceleration), 2 * rho)
    state_scale = np.concatenate([(high - low) / 2, limits.velocity])
    running.addCost("state limits", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuadraticBarrier(
            crocoddyl.ActivationBounds(np.concatenate([low, -limits.velocity]),
                                       np.concatenate([high, limits.velocity])), state_scale**-2),
        crocoddyl.ResidualModelState(state, zero, nu)), settings.limit_weight)
    running.addCost("acceleration limits", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuadraticBarrier(
            crocoddyl.ActivationBounds(-limits.acceleration, limits.acceleration), limits.acceleration**-2),
        acceleration), settings.limit_weight)
    terminal = crocoddyl.CostModelSum(state, nu)
    x_goal = np.concatenate([goal, np.zeros(n)])
    terminal.addCost("goal", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuad(state_scale**-2), crocoddyl.ResidualModelState(state, x_goal, nu)),
        settings.goal_weight)

    def integrated(costs, dt: float):
        free = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs)
        free.u_lb, free.u_ub = -limits.effort, limits.effort
        return crocoddyl.IntegratedActionModelRK(free, crocoddyl.RKType.four, dt)

    dt = duration_s / settings.knots
    x0 = np.concatenate([start, np.zeros(n)])
    problem = crocoddyl.ShootingProblem(x0, [integrated(running, dt)] * settings.knots, integrated(terminal, 0.0))
    _check_accelerations(robot, state, actuation)
    knot_times = np.linspace(0.0, duration_s, settings.knots + 1)
    _, q_line, qd_line, _ = straight_line(start, goal, duration_s, "hermite_simpson", settings.knots).evaluate(
        knot_times)
    data = model.createData()
    xs = [np.concatenate([q, qd]) for q, qd in zip(q_line, qd_line)]
    us = [pinocchio.computeGeneralizedGravity(model, data, q).copy() for q in q_line[:-1]]
    solver = crocoddyl.SolverBoxFDDP(problem)
    converged = solver.solve(xs, us, settings.max_iterations, False)
    cpu_s = time.process_time() - started
    xs, us = np.array(solver.xs), np.array(solver.us)
    problem.calc(list(xs), list(us))
    gap = max(np.abs(d.xnext - x).max() for d, x in zip(problem.runningDatas, xs[1:]))
    status = (f"{'converged' if converged else 'not converged'} (stop {solver.stop:.1e}, "
              f"cost {solver.cost:.4g}, gap {gap:.1e})")
    t, q, qd, qdd = _rollout(state, actuation, xs, us, dt, settings.substeps)
    end = max(np.abs(q[-1] - goal).max(), np.abs(qd[-1]).max())
    return Solution("crocoddyl", cpu_s, int(solver.iter), status, float(end),
                    evaluate(robot, limits, t, q, qd, qdd))


def _rollout(state, actuation, xs: np.ndarray, us: np.ndarray, dt: float, substeps: int):
    """(t, q, q̇, q̈) of Crocoddyl's solution on :func:`knot_grid`: from each knot's state xs[k]
    under its control us[k], RK4 steps of dt/substeps (the solver's integrator at a finer step),
    q̈ the free forward dynamics at each sample."""
    import crocoddyl

    free = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation,
                                                            crocoddyl.CostModelSum(state, actuation.nu))
    step = crocoddyl.IntegratedActionModelRK(free, crocoddyl.RKType.four, dt / substeps)
    free_data, step_data = free.createData(), step.createData()
    n = state.nq
    samples = []
    for x, u in zip(xs[:-1], us):
        for j in range(substeps + 1):
            free.calc(free_data, x, u)
            samples.append(np.concatenate([x, free_data.xout]))
            if j < substeps:
                step.calc(step_data, x, u)
                x = step_data.xnext.copy()
    samples = np.array(samples)
    t = knot_grid(dt * len(us), len(us), substeps)
    return t, samples[:, :n], samples[:, n:2 * n], samples[:, 2 * n:]


def _row(pair: str, solution: Solution, reference: Solution | None) -> str:
    """One line of the table; the ratios are NaN without zonetraj's plan (``reference``)."""
    e = solution.evaluation
    uses = "".join(f"{e.use[kind]:>7.3f}" for kind in KINDS)
    cpu, energy = (np.nan, np.nan) if reference is None else (reference.cpu_s, reference.evaluation.energy_J)
    return (f"{pair:<5}{solution.solver:<10}{solution.cpu_s:>8.1f}{solution.cpu_s / cpu:>7.2f}"
            f"{solution.iterations:>6}{e.energy_J:>10.3f}{e.energy_J / energy:>8.4f}"
            f"{uses}{e.worst_violation:>8.3f}{solution.end_error:>9.1e}  {solution.status}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", default="ur5,panda", help="comma-separated named arms")
    parser.add_argument("--pairs", type=int, default=3, help="pairs drawn per arm (zonetraj run ARM --pairs 3)")
    defaults = CrocoddylSettings()
    parser.add_argument("--knots", type=int, default=defaults.knots, help="Crocoddyl's knots N")
    parser.add_argument("--epsilon", type=float, default=defaults.epsilon, help="the energy's smoothing ε, W")
    parser.add_argument("--limit-weight", type=float, default=defaults.limit_weight)
    parser.add_argument("--goal-weight", type=float, default=defaults.goal_weight)
    parser.add_argument("--max-iterations", default=f"{defaults.max_iterations},1000",
                        help="BoxFDDP's iteration caps, comma-separated: one solve each")
    parser.add_argument("--substeps", type=int, default=defaults.substeps, help="grid points a knot interval")
    args = parser.parse_args(argv)
    try:
        import crocoddyl
        import pinocchio
    except ImportError:
        print(MISSING, file=sys.stderr)
        return 1
    caps = [int(cap) for cap in args.max_iterations.split(",")]
    settings = CrocoddylSettings(args.knots, args.epsilon, args.limit_weight, args.goal_weight, caps[0], args.substeps)
    print(f"crocoddyl {crocoddyl.__version__}, pin {pinocchio.__version__}; {settings}, caps {caps}")
    print(f"{'pair':<5}{'solver':<10}{'CPU s':>8}{'÷zt':>7}{'iter':>6}{'energy J':>10}{'÷zt':>8}"
          + "".join(f"{kind:>7}" for kind in KINDS) + f"{'viol':>8}{'end err':>9}  status")
    for arm in args.arms.split(","):
        robot = load_robot(arm)
        zone = analyze(robot).zone
        print(f"{arm}: {robot.n} joints, zone {100 * zone.fraction:.1f} % of the box")
        for pair in draw_pairs(robot, zone, args.pairs, DEFAULT_SEED):
            duration_s = pair_duration(robot, pair.start, pair.goal, Limits.for_robot(robot))
            grid = knot_grid(duration_s, settings.knots, settings.substeps)
            reference: Solution | None = None
            try:
                reference = zonetraj_solution(robot, zone, pair.start, pair.goal, duration_s, grid)
                print(_row(pair.name, reference, reference), flush=True)
            except ZonetrajError as error:
                print(f"{pair.name:<5}{'zonetraj':<10}failed: {str(error).splitlines()[0]}", flush=True)
            for cap in caps:
                anchor = crocoddyl_solution(robot, pair.start, pair.goal, duration_s,
                                            dataclasses.replace(settings, max_iterations=cap))
                print(_row(pair.name, anchor, reference) + f"  T = {duration_s:.3f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
