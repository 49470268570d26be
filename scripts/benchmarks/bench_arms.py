"""Benchmark of the pipeline on real 6–7-joint arms against rpr3, every ratio within one run.

    python scripts/benchmarks/bench_arms.py [--arms rpr3,ur5,panda] [--chain7] [--calls 2000]
                                            [--plan-timeout 1200] [--cache DIR]

For each arm, two fresh processes:

- **cold**, with an empty compile cache (a new temporary ZONETRAJ_CACHE_DIR): the symbolic
  build of the model (``robot.dynamics``), the first calls of M, G and the inverse dynamics
  (which compile them), and ``zonetraj.zones.analyze(robot)`` with its defaults;
- **warm**, on the cache the cold process filled: ``analyze`` again (the faster of two runs),
  the per-call time of the compiled ``Dynamics.M``, ``G`` and ``inverse`` from Python against
  Pinocchio's ``crba``, ``computeGeneralizedGravity`` and ``rnea`` on the same file (URDF or
  MJCF, the same joints locked; their M is checked equal first) and against MuJoCo's cheapest
  dense M (``mj_kinematics``, ``mj_comPos``, ``mj_crb``, ``mj_fullM``) and ``mj_inverse``, the
  best of 7 loops of ``--calls`` calls each; then one inside/energy plan on the zone ``analyze``
  returned, as ``zonetraj run`` plans (the first pair it draws from seed 0, T =
  ``DURATION_FACTOR`` (2) × the straight line's shortest feasible duration): the first plan
  (which compiles the planner's stages for that zone) and the same plan again, in a third
  process (stopped after ``--plan-timeout`` s); each plan's wall time and CPU time
  (``time.process_time``, compiles in the process included).

``--cache DIR`` runs the warm processes on that cache (e.g. ``~/.cache/zonetraj``, filled by
earlier runs) and no cold one: the warm parts only, where the cold ones would not fit.

The issue's targets, each against rpr3 in the same run: the Panda's cold analysis ≤ 25× and
warm ≤ 10× rpr3's; M, G and the inverse per call ≤ 3× Pinocchio's (every arm); the Panda's plan
(the second, warm one) ≤ 10× rpr3's by wall time, and by CPU time. Times depend on the machine's load: it is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

TARGETS = {"analyze cold": 25.0, "analyze warm": 10.0, "plan": 10.0}  # the Panda ÷ rpr3
PER_CALL_TARGET = 3.0  # zonetraj ÷ Pinocchio


def _per_call_us(function, calls: int) -> float:
    function()
    return min(timeit.repeat(function, number=calls, repeat=7)) / calls * 1e6


def _pinocchio(robot):
    """Pinocchio's model of the robot's file with the same joints locked, and q → its q."""
    import pinocchio

    path = str(robot.path)
    full = pinocchio.buildModelFromUrdf(path) if path.endswith(".urdf") else pinocchio.buildModelFromMJCF(path)
    reference = pinocchio.neutral(full)
    for name, value in robot.locked.items():
        reference[full.idx_qs[full.getJointId(name)]] = value
    model = pinocchio.buildReducedModel(full, [full.getJointId(name) for name in robot.locked], reference)
    joints = [model.joints[model.getJointId(name)] for name in robot.joint_names]

    def configuration(q: np.ndarray) -> np.ndarray:
        out = pinocchio.neutral(model)
        for joint, value in zip(joints, q):
            if joint.nq == 2:  # a continuous joint: (cos θ, sin θ)
                out[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                out[joint.idx_q] = value
        return out

    return model, configuration, [joint.idx_v for joint in joints]


def per_call(robot, calls: int) -> dict[str, float]:
    """µs per call of M, G, inverse in zonetraj, Pinocchio and MuJoCo at one random state."""
    import mujoco
    import pinocchio

    rng = np.random.default_rng(0)
    low, high = robot.bounds.T
    q, qd, qdd = rng.uniform(low, high), rng.normal(size=robot.n), rng.normal(size=robot.n)
    dynamics = robot.dynamics
    model, configuration, order = _pinocchio(robot)
    data = model.createData()
    pq, pqd, pqdd = configuration(q), np.zeros(model.nv), np.zeros(model.nv)
    pqd[order], pqdd[order] = qd, qdd
    rigid = pinocchio.crba(model, data, pq)
    rigid = np.triu(rigid) + np.triu(rigid, 1).T
    expected = rigid[np.ix_(order, order)] + np.diag(dynamics.armature)
    mass_error = np.abs(dynamics.M(q) - expected).max() / np.abs(expected).max()
    if mass_error > 1e-9:
        raise AssertionError(f"{robot.name}: Pinocchio's M differs from zonetraj's by {mass_error:.1e} relative")
    mj_model = robot.mujoco_model()
    mj_model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    mj_data = mujoco.MjData(mj_model)
    mass = np.zeros((robot.n, robot.n))

    def mujoco_mass() -> None:
        mj_data.qpos[:] = q
        mujoco.mj_kinematics(mj_model, mj_data)
        mujoco.mj_comPos(mj_model, mj_data)
        mujoco.mj_crb(mj_model, mj_data)
        mujoco.mj_fullM(mj_model, mj_data, mass)

    def mujoco_inverse() -> None:
        mj_data.qpos[:], mj_data.qvel[:], mj_data.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(mj_model, mj_data)

    return {
        "M": _per_call_us(lambda: dynamics.M(q), calls),
        "G": _per_call_us(lambda: dynamics.G(q), calls),
        "inverse": _per_call_us(lambda: dynamics.inverse(q, qd, qdd), calls),
        "pin M": _per_call_us(lambda: pinocchio.crba(model, data, pq), calls),
        "pin G": _per_call_us(lambda: pinocchio.computeGeneralizedGravity(model, data, pq), calls),
        "pin inverse": _per_call_us(lambda: pinocchio.rnea(model, data, pq, pqd, pqdd), calls),
        "mj M": _per_call_us(mujoco_mass, calls),
        "mj inverse": _per_call_us(mujoco_inverse, calls),
    }


def _timed(function):
    start = time.perf_counter()
    result = function()
    return time.perf_counter() - start, result


def child(stage: str, arm: str, calls: int) -> dict:
    """The measurements of one process (``stage`` cold or warm) on the cache in the environment."""
    from zonetraj.model import load_robot
    from zonetraj.zones import analyze

    out: dict = {}
    robot = load_robot(arm)
    q = robot.bounds.mean(axis=1)
    out["n"] = robot.n
    if stage == "cold":
        out["build"], _ = _timed(lambda: robot.dynamics)
        out["first call"], _ = _timed(lambda: (robot.dynamics.M(q), robot.dynamics.G(q),
                                               robot.dynamics.inverse(q, q * 0, q * 0)))
        out["analyze cold"], analysis = _timed(lambda: analyze(robot))
        out["elements"] = sum(not e.constant for e in analysis.elements)
        return out
    robot.dynamics.M(q)
    runs = [_timed(lambda: analyze(robot)) for _ in range(2)]
    out["analyze warm"], analysis = min(runs, key=lambda run: run[0])
    out["elements"] = sum(not e.constant for e in analysis.elements)
    zone = analysis.zone
    out["zone elements"], out["zone fraction"] = len(zone.terms), zone.fraction
    out.update(per_call(robot, calls))
    return out


def plan_child(arm: str) -> dict:
    """The first and the second inside/energy plan on the default zone (analyzed warm here)."""
    from zonetraj.errors import ZonetrajError
    from zonetraj.model import Limits, load_robot
    from zonetraj.planning import plan, shortest_naive_duration
    from zonetraj.study import DURATION_FACTOR, draw_pairs
    from zonetraj.zones import analyze

    out: dict = {}
    robot = load_robot(arm)
    zone = analyze(robot).zone
    pair = draw_pairs(robot, zone, 1, seed=0)[0]
    duration_s = DURATION_FACTOR * shortest_naive_duration(robot, pair.start, pair.goal, Limits.for_robot(robot))
    out["plan T"] = duration_s
    for key in ("plan first", "plan"):
        started = time.process_time()
        try:
            out[key], result = _timed(lambda: plan(robot, pair.start, pair.goal, zone, "inside", "energy",
                                                   duration_s=duration_s))
            out[f"{key} cpu"] = time.process_time() - started
            out[f"{key} ipopt"], out[f"{key} iterations"] = result.wall_time_s, result.iterations
        except ZonetrajError as error:
            out[key], out[f"{key} error"] = float("nan"), str(error).splitlines()[0][:100]
    return out


def run_child(stage: str, arm: str, cache: str, calls: int, timeout_s: float | None = None) -> dict:
    env = dict(os.environ, ZONETRAJ_CACHE_DIR=cache, MPLBACKEND="Agg")
    try:
        done = subprocess.run([sys.executable, __file__, "--child", stage, arm, "--calls", str(calls)], env=env,
                              capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return {key: float("nan") for key in ("plan first", "plan")} | {"plan error": f"stopped after {timeout_s:g} s"}
    if done.returncode != 0:
        raise RuntimeError(f"{stage} {arm} failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _verdict(ratio: float, target: float) -> str:
    return "PASS" if ratio <= target else "MISS"


def report(results: dict[str, dict]) -> None:
    base, nan = results["rpr3"], float("nan")
    print(f"\nload average before/after: {results['_load']}")
    print(f"{'arm':<8}{'n':>3}{'elem':>6}{'build s':>9}{'1st call s':>11}{'cold s':>9}{'÷rpr3':>7}{'warm s':>9}"
          f"{'÷rpr3':>7}{'plan 1st s':>11}{'plan s':>9}{'÷rpr3':>7}{'IPOPT s':>9}{'T s':>7}{'zone %':>8}"
          f"{'1st CPU s':>10}{'CPU s':>8}{'÷rpr3':>7}{'its':>6}")
    for arm, r in results.items():
        if arm.startswith("_"):
            continue
        print(f"{arm:<8}{r['n']:>3}{r['elements']:>6}{r['build']:>9.2f}{r['first call']:>11.2f}"
              f"{r['analyze cold']:>9.2f}{r['analyze cold'] / base['analyze cold']:>7.1f}"
              f"{r['analyze warm']:>9.2f}{r['analyze warm'] / base['analyze warm']:>7.1f}"
              f"{r['plan first']:>11.2f}{r['plan']:>9.2f}{r['plan'] / base['plan']:>7.1f}"
              f"{r.get('plan ipopt', float('nan')):>9.2f}{r.get('plan T', nan):>7.2f}{100 * r['zone fraction']:>8.1f}"
              f"{r.get('plan first cpu', nan):>10.2f}{r.get('plan cpu', nan):>8.2f}"
              f"{r.get('plan cpu', nan) / base.get('plan cpu', nan):>7.1f}{r.get('plan iterations', 0):>6}")
        for key in ("plan first error", "plan error"):
            if key in r:
                print(f"    {key}: {r[key]}")
    print(f"\n{'arm':<8}" + "".join(f"{h:>22}" for h in ("M µs (pin, mj)", "G µs (pin)", "inverse µs (pin, mj)"))
          + f"{'÷pin M/G/inv':>18}")
    for arm, r in results.items():
        if arm.startswith("_"):
            continue
        ratios = [r[k] / r[f"pin {k}"] for k in ("M", "G", "inverse")]
        print(f"{arm:<8}{r['M']:>8.2f} ({r['pin M']:.2f}, {r['mj M']:.2f})".ljust(30)
              + f"{r['G']:>8.2f} ({r['pin G']:.2f})".ljust(22)
              + f"{r['inverse']:>8.2f} ({r['pin inverse']:.2f}, {r['mj inverse']:.2f})".ljust(24)
              + " / ".join(f"{x:.1f}" for x in ratios) + "  " + _verdict(max(ratios), PER_CALL_TARGET))
    if "panda" in results:
        panda = results["panda"]
        print("\ntargets (the Panda ÷ rpr3, this run):")
        for key, target in {**TARGETS, "plan cpu": TARGETS["plan"]}.items():
            ratio = panda.get(key, nan) / base.get(key, nan)
            print(f"  {key:<13} {panda.get(key, nan):8.2f} s ÷ {base.get(key, nan):6.2f} s = {ratio:6.1f}  "
                  f"(≤ {target:g})  {_verdict(ratio, target)}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", default="rpr3,ur5,panda", help="comma-separated; rpr3 (the baseline) is always run")
    parser.add_argument("--chain7", action="store_true", help="also chain7 (7 joints, 175 elements: minutes)")
    parser.add_argument("--calls", type=int, default=2000, help="calls per timing loop of M, G, inverse")
    parser.add_argument("--plan-timeout", type=float, default=1200.0,
                        help="seconds before an arm's two plans are stopped and reported as such")
    parser.add_argument("--cache", help="run the warm processes on this compile cache, and no cold one")
    parser.add_argument("--child", nargs=2, metavar=("STAGE", "ARM"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        stage, arm = args.child
        print(json.dumps(plan_child(arm) if stage == "plan" else child(stage, arm, args.calls)))
        return 0
    arms = ["rpr3"] + [a for a in args.arms.split(",") if a and a != "rpr3"] + (["chain7"] if args.chain7 else [])
    results: dict[str, dict] = {"_load": [round(x, 2) for x in os.getloadavg()]}
    for arm in arms:
        with tempfile.TemporaryDirectory(prefix="zt-bench-") as fresh:
            cache = args.cache or fresh
            cold = (dict.fromkeys(("build", "first call", "analyze cold"), float("nan")) if args.cache
                    else run_child("cold", arm, cache, args.calls))
            warm = run_child("warm", arm, cache, args.calls)
            planned = run_child("plan", arm, cache, args.calls, args.plan_timeout)
        results[arm] = {**cold, **warm, **planned}
        print(f"{arm}: {json.dumps(results[arm])}", flush=True)
    results["_load"] = f"{results['_load']} / {[round(x, 2) for x in os.getloadavg()]}"
    report(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
