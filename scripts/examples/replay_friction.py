"""How much of the model's Coulomb friction MuJoCo's friction loss applies, per joint, in the
inverse and the track replay, with the file's friction settings and matched to the model.

    python scripts/examples/replay_friction.py [ARM …] [--energy]   (default: xarm7 tests/data/passive3.xml)

For each arm, a TOPPRA law on the straight path across the middle of the joint box (35 % → 65 %
of each range, ranges clipped to ±3 rad; tests/replay/test_friction.py replays the same law):
- inverse: ``InverseReplay.friction_share``, MuJoCo's friction loss over F·sgn(q̇ + ε q̈), mean
  over the samples;
- track (computed torque, 10 Hz): MuJoCo's friction force (its friction rows' ``efc_force``,
  re-evaluated by mj_forward at each step's state and controls) over F·sgn(q̇), mean over the
  steps where |q̇| > 1e-3, and the replay's largest tracking error and whether it ended at the
  goal, at 0.5 ms, 1 ms and the model's timestep;
- for a URDF arm, the same track replays of the arm with its URDF's friction set to 0 (a copy
  of the file) and its own TOPPRA law on that path, which show what is not friction;
- with --energy, the same for the free energy-optimal plan between the path's ends (T by the
  study's rule, 20 B-spline intervals) timed by its own law (nlp): about 4 minutes of IPOPT on
  xArm7;
- the file's friction settings per joint: dof_invweight0, R·F (the friction's width in q̈ + b q̇,
  rad/s² or m/s², with the file's solimpfriction) and b, and the error F/(M_jj·Kp) below which
  computed-torque feedback (Kp = (2π·10 Hz)²) cannot move a sticking joint, M at the law's start.
"""

from __future__ import annotations

import argparse
import re
import tempfile
from pathlib import Path

import mujoco
import numpy as np

from zonetraj.laws import plan_law, toppra_law
from zonetraj.model import Limits, Robot, load_robot
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan
from zonetraj.replay import (
    REPLAY_FRICTIONS,
    Actuation,
    TrackingGains,
    TrackReplay,
    inverse_replay,
    replay_model,
    track_replay,
)

MOVING = 1e-3  # rad/s or m/s: steps where the joint slides


def straight_law(robot: Robot):
    low, high = np.clip(robot.bounds.T, -3, 3)
    path = np.linspace(low + 0.35 * (high - low), low + 0.65 * (high - low), 4)
    return toppra_law(robot, path, Limits.for_robot(robot), gridpoints=200)


def energy_law(robot: Robot):
    """The free energy-optimal plan's own law between the ends of :func:`straight_law`'s path."""
    from zonetraj.study import pair_duration

    low, high = np.clip(robot.bounds.T, -3, 3)
    start, goal = low + 0.35 * (high - low), low + 0.65 * (high - low)
    duration = pair_duration(robot, start, goal, Limits.for_robot(robot))
    result = plan(robot, start, goal, mode="free", objective="energy", duration_s=duration,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=20)))
    return plan_law(robot, result, "nlp")


def track_share(robot: Robot, replay: TrackReplay, friction: str) -> np.ndarray:
    """(n,) MuJoCo's friction force over F·sgn(q̇) in ``replay``, mean over the sliding steps."""
    model = replay_model(robot, replay.timestep_s, friction=friction)
    data, actuation = mujoco.MjData(model), Actuation.of(robot, model)
    c_tau, c0, c_q, c_qd = actuation.affine()
    row_type, frictionloss = int(mujoco.mjtConstraint.mjCNSTR_FRICTION_DOF), robot.dynamics.frictionloss
    ratios = np.zeros(robot.n)
    counts = np.zeros(robot.n)
    for k in range(len(replay.t) - 1):
        data.qpos[:], data.qvel[:] = replay.q[k], replay.qd[k]
        data.ctrl[actuation.actuator] = c_tau * replay.tau_command[k] + c0 + c_q * replay.q[k] + c_qd * replay.qd[k]
        mujoco.mj_forward(model, data)
        for r in np.flatnonzero(data.efc_type[:data.nefc] == row_type):
            j = int(data.efc_id[r])
            if abs(replay.qd[k, j]) > MOVING:
                ratios[j] += -data.efc_force[r] / (frictionloss[j] * np.sign(replay.qd[k, j]))
                counts[j] += 1
    with np.errstate(invalid="ignore"):
        return ratios / counts


def friction_settings(robot: Robot, law) -> dict[str, np.ndarray]:
    """Per joint: dof_invweight0, R·F and b of the file's friction rows (docs/replay.md), and
    F/(M_jj·Kp) at the law's start."""
    model = replay_model(robot, friction="file")
    solref, solimp = model.dof_solref, model.dof_solimp
    direct = solref[:, 0] < 0
    b = np.where(direct, -solref[:, 1], 2 / (solimp[:, 1] * solref[:, 0]))
    regularization = (1 - solimp[:, 0]) / solimp[:, 0] * model.dof_invweight0
    data = mujoco.MjData(model)
    data.qpos[:] = law.q[0]
    mujoco.mj_forward(model, data)
    mass = np.zeros((robot.n, robot.n))
    mujoco.mj_fullM(model, data, mass)
    kp = (2 * np.pi * TrackingGains.bandwidth_hz) ** 2
    frictionloss = robot.dynamics.frictionloss
    return {"dof_invweight0": model.dof_invweight0.copy(), "R·F": regularization * frictionloss, "b": b,
            "F/(M_jj·Kp)": frictionloss / (np.diag(mass) * kp)}


def without_friction(robot: Robot) -> Robot:
    """The arm of a URDF with every joint's friction set to 0 (a copy in a temporary folder; the
    loader drops the meshes it would not find there)."""
    text = re.sub(r'friction="[^"]*"', 'friction="0"', robot.path.read_text())
    folder = Path(tempfile.mkdtemp())
    (folder / robot.path.name).write_text(text)
    return load_robot(folder / robot.path.name)


def print_tracks(robot: Robot, law, friction: str, timesteps: list[float], shown) -> None:
    for timestep in timesteps:
        replay = track_replay(robot, law, timestep_s=timestep, friction=friction)
        share = shown(track_share(robot, replay, friction)) if robot.dynamics.frictionloss.any() else "-"
        print(f"    track at {timestep * 1e3:g} ms: share {share}, max error "
              f"{shown(replay.metrics.max_tracking_error, 2)} rad or m, "
              f"{'ends at the goal' if replay.at_goal else 'misses the goal'} (final error "
              f"{shown(replay.final_position_error, 2)}, speed {shown(replay.final_speed, 2)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arms", nargs="*", default=["xarm7", "tests/data/passive3.xml"])
    parser.add_argument("--energy", action="store_true", help="also the free energy-optimal law (minutes)")
    args = parser.parse_args()
    shown = lambda values, digits=3: "[" + ", ".join(f"{v:.{digits}g}" for v in values) + "]"
    for name in args.arms:
        robot = load_robot(name)
        law = straight_law(robot)
        print(f"{robot.name}: friction loss F = {shown(robot.dynamics.frictionloss)}; TOPPRA law of "
              f"{law.duration_s:.4g} s, travel {shown(np.abs(law.q[-1] - law.q[0]))}")
        for key, values in friction_settings(robot, law).items():
            print(f"  {key}: {shown(values, 4)}")
        if args.energy:
            energy = energy_law(robot)
            print(f"  the free energy law ({energy.duration_s:.4g} s):")
            for friction in REPLAY_FRICTIONS:
                share = inverse_replay(robot, energy, friction=friction).friction_share
                print(f"  friction {friction!r}: inverse share {shown(share)}")
                print_tracks(robot, energy, friction, [1e-3, float(robot.mujoco_model().opt.timestep)], shown)
            print("  the TOPPRA law:")
        timesteps = list(dict.fromkeys([5e-4, 1e-3, float(robot.mujoco_model().opt.timestep)]))
        for friction in REPLAY_FRICTIONS:
            share = inverse_replay(robot, law, friction=friction).friction_share
            print(f"  friction {friction!r}: inverse share {shown(share)}")
            print_tracks(robot, law, friction, timesteps, shown)
        if robot.path.suffix.lower() == ".urdf":
            bare = without_friction(robot)
            print("  the URDF with friction 0 on every joint (its own law):")
            print_tracks(bare, straight_law(bare), "coulomb", timesteps, shown)


if __name__ == "__main__":
    main()
