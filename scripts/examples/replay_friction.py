"""How much of the model's Coulomb friction MuJoCo's friction loss applies, per joint, in the
inverse and the track replay, with the file's friction settings and matched to the model.

    python scripts/examples/replay_friction.py [ARM …]     (default: xarm7 tests/data/passive3.xml)

For each arm, a TOPPRA law on the straight path across the middle of the joint box (35 % → 65 %
of each range, ranges clipped to ±3 rad; tests/replay/test_friction.py replays the same law):
- inverse: ``InverseReplay.friction_share``, MuJoCo's friction loss over F·sgn(q̇ + ε q̈), mean
  over the samples;
- track (computed torque, 10 Hz): MuJoCo's friction force (its friction rows' ``efc_force``,
  re-evaluated by mj_forward at each step's state and controls) over F·sgn(q̇), mean over the
  steps where |q̇| > 1e-3, and the replay's largest tracking error and whether it ended at the
  goal, at 1 ms and at the model's timestep.
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from zonetraj.laws import toppra_law
from zonetraj.model import Limits, Robot, load_robot
from zonetraj.replay import Actuation, REPLAY_FRICTIONS, TrackReplay, inverse_replay, replay_model, track_replay

MOVING = 1e-3  # rad/s or m/s: steps where the joint slides


def straight_law(robot: Robot):
    low, high = np.clip(robot.bounds.T, -3, 3)
    path = np.linspace(low + 0.35 * (high - low), low + 0.65 * (high - low), 4)
    return toppra_law(robot, path, Limits.for_robot(robot), gridpoints=200)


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("arms", nargs="*", default=["xarm7", "tests/data/passive3.xml"])
    shown = lambda values, digits=3: "[" + ", ".join(f"{v:.{digits}g}" for v in values) + "]"
    for name in parser.parse_args().arms:
        robot = load_robot(name)
        law = straight_law(robot)
        print(f"{robot.name}: friction loss F = {shown(robot.dynamics.frictionloss)}; TOPPRA law of "
              f"{law.duration:.4g} s, travel {shown(np.abs(law.q[-1] - law.q[0]))}")
        for friction in REPLAY_FRICTIONS:
            print(f"  friction {friction!r}: inverse share {shown(inverse_replay(robot, law, friction=friction).friction_share)}")
            for timestep in dict.fromkeys([1e-3, float(robot.mujoco_model().opt.timestep)]):
                replay = track_replay(robot, law, timestep_s=timestep, friction=friction)
                print(f"    track at {timestep * 1e3:g} ms: share {shown(track_share(robot, replay, friction))}, "
                      f"max error {shown(replay.metrics.max_tracking_error, 2)} rad or m, "
                      f"{'ends at the goal' if replay.at_goal else 'misses the goal'} "
                      f"(final error {shown(replay.final_position_error, 2)})")


if __name__ == "__main__":
    main()
