"""Benchmark of the motion-law code (issue 5). Prints medians and ratios against baselines
measured in the same run:

- TOPPRA on rpr3 paths with 100 and 1,000 gridpoints (target ≤ 50 ms at 100), against the same
  solve with toppra's stock JointTorqueConstraint, which calls the inverse dynamics once per
  gridpoint from Python instead of one compiled batch;
- Ruckig per-update cost while tracking a moving target, 3 and 7 joints: Ruckig's own
  calculation time (``calculation_duration``), a plain Python update loop, and zonetraj's
  ``follow_reference`` per step;
- writing (and reading back) a 10 s law at 1 ms, against ``np.savetxt`` of the same table.

Run: ``python scripts/benchmarks/bench_timing.py`` (about 20 s).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import ruckig
import toppra
import toppra.algorithm
import toppra.constraint

from zonetraj.laws import MotionLaw, interpolate_path, load_law, toppra_law, toppra_timing
from zonetraj.laws.jerk_limited import follow_reference
from zonetraj.laws.time_optimal import symmetric_bounds
from zonetraj.model import Limits, load_robot


def median_time(function, repeats: int) -> float:
    """Median wall time of ``function()`` in s over ``repeats`` runs (after one warm-up)."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def rpr3_paths() -> dict[str, np.ndarray]:
    s = np.linspace(0, 1, 30)
    return {"straight": np.linspace([0.5, -0.3, -1.0], [2.5, 0.3, 1.0], 5),
            "curved": np.column_stack([0.5 + 2 * s, 0.2 * np.sin(np.pi * s), 1.0 * np.cos(np.pi * s)])}


def stock_toppra(robot, joint_path, limits, gridpoints: int):
    """The same TOPPRA problem with toppra's own per-point joint-torque constraint (baseline)."""
    scale = 0.99
    constraints = [toppra.constraint.JointVelocityConstraint(symmetric_bounds(limits.velocity * scale)),
                   toppra.constraint.JointAccelerationConstraint(symmetric_bounds(limits.acceleration * scale)),
                   toppra.constraint.JointTorqueConstraint(
                       robot.dynamics.inverse, symmetric_bounds(limits.effort * scale), np.zeros(robot.n),
                       discretization_scheme=toppra.constraint.DiscretizationType.Interpolation)]
    grid = np.linspace(0, joint_path.length, gridpoints)
    algorithm = toppra.algorithm.TOPPRA(constraints, joint_path.spline, gridpoints=grid, solver_wrapper="seidel",
                                        parametrizer="ParametrizeConstAccel")
    return algorithm.compute_parameterization(0.0, 0.0)


def bench_toppra(robot, limits) -> None:
    print("TOPPRA on rpr3 (velocity + acceleration + effort), median of 10:")
    print(f"  {'path':<9}{'grid':>6}{'solve ms':>10}{'stock ms':>10}{'speed-up':>10}{'law ms':>9}{'duration s':>12}")
    for name, path in rpr3_paths().items():
        joint_path = interpolate_path(robot, path)
        for grid in (100, 1000):
            ours = median_time(lambda: toppra_timing(robot, joint_path, limits, gridpoints=grid), 10)
            stock = median_time(lambda: stock_toppra(robot, joint_path, limits, grid), 10)
            whole = median_time(lambda: toppra_law(robot, path, limits, gridpoints=grid), 10)
            duration = toppra_law(robot, path, limits, gridpoints=grid).duration_s
            print(f"  {name:<9}{grid:>6}{ours * 1e3:>10.2f}{stock * 1e3:>10.2f}{stock / ours:>9.1f}×"
                  f"{whole * 1e3:>9.2f}{duration:>12.3f}")
    print("  (solve: grid + constraints + TOPPRA; law: interpolation, solve, 1 ms sampling, τ and the full check)")


def bench_ruckig() -> None:
    print("Ruckig tracking a moving target (one update per 1 ms period), median µs per update:")
    for n in (3, 7):
        dt, steps = 1e-3, 3000
        t = np.arange(steps) * dt
        phase = np.arange(1, n + 1)[None, :]
        q = 0.5 * np.sin(2 * t[:, None] + phase) * (1 - np.exp(-((t[:, None] / 0.3) ** 2)))
        qd, qdd = np.gradient(q, dt, axis=0), np.gradient(np.gradient(q, dt, axis=0), dt, axis=0)
        limits = Limits(velocity=np.full(n, 3.0), acceleration=np.full(n, 12.0), jerk=np.full(n, 120.0),
                        effort=np.full(n, np.inf))

        calculation_us: list[float] = []

        def raw():
            calculation_us.clear()
            otg, inp, out = ruckig.Ruckig(n, dt), ruckig.InputParameter(n), ruckig.OutputParameter(n)
            inp.max_velocity, inp.max_acceleration, inp.max_jerk = [3.0] * n, [12.0] * n, [120.0] * n
            inp.current_position = q[0].tolist()
            for k in range(1, steps):
                inp.target_position, inp.target_velocity = q[k].tolist(), qd[k].tolist()
                inp.target_acceleration = np.clip(qdd[k], -11.0, 11.0).tolist()
                otg.update(inp, out)
                calculation_us.append(out.calculation_duration)
                out.pass_to_input(inp)

        raw_us = median_time(raw, 5) / steps * 1e6
        loop_us = median_time(lambda: follow_reference(q, qd, qdd, limits, dt), 5) / steps * 1e6
        inside = statistics.median(calculation_us)
        print(f"  {n} joints: Ruckig's own calculation {inside:6.2f} µs; Python update loop {raw_us:6.2f} µs "
              f"({raw_us / inside:.1f}× the calculation); zonetraj follow_reference {loop_us:6.2f} µs per step "
              f"({loop_us / raw_us:.2f}× the plain loop)")


def bench_write(robot) -> None:
    samples = 10_001
    t = np.arange(samples) * 1e-3
    q = np.column_stack([0.5 + 0.2 * np.sin(t), 0.1 * np.cos(t), 0.3 * np.sin(2 * t)])
    qd, qdd = np.gradient(q, 1e-3, axis=0), np.gradient(np.gradient(q, 1e-3, axis=0), 1e-3, axis=0)
    law = MotionLaw.from_samples(robot, (t, q, qd, qdd), method="bench", limits=Limits.for_robot(robot))
    with tempfile.TemporaryDirectory() as folder:
        target = Path(folder) / "law.csv"
        write = median_time(lambda: law.to_csv(target), 5)
        read = median_time(lambda: load_law(target), 5)
        table = np.column_stack([law.t, law.q, law.qd, law.qdd, law.tau])
        baseline = median_time(lambda: np.savetxt(Path(folder) / "plain.csv", table, fmt="%.17g", delimiter=","), 5)
        size = target.stat().st_size / 1e6
    print(f"10 s law at 1 ms ({samples} samples × 13 columns, {size:.1f} MB): write {write * 1e3:.0f} ms "
          f"({write / baseline:.2f}× np.savetxt's {baseline * 1e3:.0f} ms), read + validate {read * 1e3:.0f} ms")


def main() -> int:
    robot = load_robot("rpr3")
    limits = Limits.for_robot(robot)
    print(f"python {sys.version.split()[0]}, toppra, ruckig; rpr3 limits v={limits.velocity}, a={limits.acceleration}, "
          f"effort={limits.effort}", flush=True)
    bench_toppra(robot, limits)
    bench_ruckig()
    bench_write(robot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
