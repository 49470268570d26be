"""Benchmark of MuJoCo replay: how many times faster than real time, measured in the same run.

    python scripts/benchmarks/bench_replay.py [--repeats 5]

For rpr3 and chain7, on a TOPPRA law across the middle of the joint box (1 ms samples):
(a) inverse replay (`zonetraj.replay.inverse_replay`: mj_inverse at every sample) against the
    target ≥ 200× real time for rpr3, and against a plain Python loop of mj_forward, qacc,
    mj_inverse and a copy per sample (how the tests' MuJoCo reference does it);
(b) track replay (`track_replay`, computed torque and PD, at the model's 1 ms timestep) against
    the target ≥ 50× for rpr3, and against a plain Python loop of mj_step with the law's τ as
    the controls (physics and a minimal loop, no feedback, no records).
Speeds are the best of --repeats runs (the machine may be shared). Uses one core.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from zonetraj.laws import toppra_law
from zonetraj.model import Limits, load_robot
from zonetraj.replay import TrackingGains, inverse_replay, replay_model, track_replay

TARGETS = {"inverse": 200.0, "track": 50.0}  # × real time, for rpr3


def best_speed(run, duration_s: float, repeats: int) -> float:
    """duration_s / the shortest wall time of ``repeats`` calls of ``run``: × real time."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return duration_s / min(times)


def plain_inverse_loop(model: mujoco.MjModel, law) -> np.ndarray:
    data = mujoco.MjData(model)
    out = np.empty_like(law.q)
    for k in range(len(law.t)):
        data.qpos[:], data.qvel[:] = law.q[k], law.qd[k]
        mujoco.mj_forward(model, data)
        data.qacc[:] = law.qdd[k]
        mujoco.mj_inverse(model, data)
        out[k] = data.qfrc_inverse.copy()
    return out


def plain_step_loop(model: mujoco.MjModel, law) -> None:
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = law.q[0], law.qd[0]
    for tau in law.tau[:-1]:  # the law's 1 ms samples are the model's steps
        data.ctrl[:] = tau
        mujoco.mj_step(model, data)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"{'arm':<8}{'replay':<26}{'× real time':>12}{'vs target':>11}{'baseline ×':>12}{'vs baseline':>13}")
    for name in ("rpr3", "chain7"):
        robot = load_robot(name)
        low, high = robot.bounds.T
        path = np.linspace(low + 0.25 * (high - low), low + 0.75 * (high - low), 4)
        law = toppra_law(robot, path, Limits.for_robot(robot))
        model = replay_model(robot)
        # the plain step loop feeds the law's samples as controls: one per step, motors of gear 1
        assert np.isclose(model.opt.timestep, law.dt) and np.allclose(model.actuator_gear[:, 0], 1)
        rows = [("inverse", "inverse (mj_inverse)", lambda: inverse_replay(robot, law),
                 lambda: plain_inverse_loop(model, law)),
                ("track", "track (computed torque)", lambda: track_replay(robot, law),
                 lambda: plain_step_loop(model, law)),
                ("track", "track (PD)", lambda: track_replay(robot, law, TrackingGains(controller="pd")),
                 lambda: plain_step_loop(model, law))]
        for kind, label, ours, baseline in rows:
            speed = best_speed(ours, law.duration_s, args.repeats)
            plain = best_speed(baseline, law.duration_s, args.repeats)
            print(f"{name:<8}{label:<26}{speed:>11.0f}×{speed / TARGETS[kind]:>10.2f}×{plain:>11.0f}×"
                  f"{speed / plain:>12.2f}×")
    print(f"targets (rpr3): inverse ≥ {TARGETS['inverse']:g}× real time, track ≥ {TARGETS['track']:g}×; "
          f"law lengths {law.duration_s:.3f} s (chain7), 1 ms samples")


if __name__ == "__main__":
    main()
