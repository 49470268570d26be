"""Benchmark of the dynamics core against MuJoCo, measured in the same run.

    python scripts/benchmarks/bench_dynamics.py [--points 100000] [--calls 20000]

(a) time to build the symbolic model (and to compile it, cold) for rpr3 and a 7-joint chain;
(b) batched M, S, K, G over --points configurations of rpr3 (target ≤ 0.2 s), beside MuJoCo's
    dense M (mj_kinematics, mj_comPos, mj_crb, mj_fullM) looped from Python over the same points;
(c) per-call `inverse` versus `mj_inverse` called from Python with the state set each call
    (target: within 2× of MuJoCo).
Run it on an otherwise idle machine; it uses one core.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

import mujoco
import numpy as np

from zonetraj.model import load_robot


def best_of(fn, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def per_call_us(fn, calls: int) -> float:
    """Median over 5 loops of the mean time per call, µs."""
    loops = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        loops.append((time.perf_counter() - start) / calls * 1e6)
    return statistics.median(loops)


def build_times(name: str) -> None:
    os.environ["ZONETRAJ_CACHE_DIR"] = tempfile.mkdtemp(prefix="zonetraj-bench-")  # cold compile
    start = time.perf_counter()
    robot = load_robot(name)
    dyn = robot.dynamics
    built = time.perf_counter() - start
    start = time.perf_counter()
    dyn.matrices(robot.bounds.mean(axis=1))
    dyn.inverse(np.zeros(robot.n), np.zeros(robot.n), np.zeros(robot.n))
    compiled = time.perf_counter() - start
    print(f"  {robot.name:<8} n={robot.n}: symbolic model {built:7.3f} s, compile (cold, gcc) {compiled:7.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--calls", type=int, default=20_000)
    args = parser.parse_args()

    print("(a) model build")
    build_times("rpr3")
    build_times("chain7")

    robot = load_robot("rpr3")
    dyn = robot.dynamics
    rng = np.random.default_rng(0)
    low, high = robot.bounds.T
    q = low + rng.random((args.points, robot.n)) * (high - low)
    dyn.matrices(q[:10])  # warm: compiled library loaded

    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    dense = np.zeros((robot.n, robot.n))

    def mujoco_mass_matrices() -> None:
        for qi in q:
            data.qpos[:] = qi
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            mujoco.mj_crb(model, data)
            mujoco.mj_fullM(model, data, dense)

    ours = best_of(lambda: dyn.matrices(q))
    theirs = best_of(mujoco_mass_matrices, repeats=2)
    print(f"(b) rpr3, {args.points} configurations")
    print(f"  zonetraj M, S, K, G batched     {ours:8.4f} s   (target ≤ 0.2 s: {'met' if ours <= 0.2 else 'MISSED'})")
    print(f"  MuJoCo dense M only, Python loop {theirs:8.4f} s   ratio zonetraj/MuJoCo = {ours / theirs:.3f}")

    qi, qdi, qddi = q[0], rng.normal(size=robot.n), rng.normal(size=robot.n)

    def mujoco_inverse() -> None:
        data.qpos[:] = qi
        data.qvel[:] = qdi
        data.qacc[:] = qddi
        mujoco.mj_inverse(model, data)

    ours_us = per_call_us(lambda: dyn.inverse(qi, qdi, qddi), args.calls)
    theirs_us = per_call_us(mujoco_inverse, args.calls)
    ratio = ours_us / theirs_us
    print("(c) rpr3 inverse dynamics, one call from Python")
    print(f"  zonetraj inverse   {ours_us:6.2f} µs")
    print(f"  MuJoCo mj_inverse  {theirs_us:6.2f} µs   ratio = {ratio:.2f} "
          f"(target ≤ 2: {'met' if ratio <= 2 else 'MISSED'})")


if __name__ == "__main__":
    main()
