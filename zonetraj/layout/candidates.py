"""One candidate base pose, cheap to expensive: reachability of the task points, the zone and
inertia predictors on the cycle's straight joint segments, then the planned cycle.

A candidate (x, y, yaw) moves the cell's base: x, y and the mounting height z in m, yaw in deg
about the vertical. The arm is mounted once (:class:`LayoutContext`: the cell's roll, pitch,
tool and payload, at the origin with no yaw), and a candidate's tool positions are mapped into
that frame, p_arm = Rz(−yaw)·(p − (x, y, z)); since gravity is vertical, a translation and a yaw
change neither the joint-space dynamics nor the zone. Points given by joint values do not move
with the base: they are the same configuration, and the same predictors' inputs, at every
candidate. A candidate that cannot be assessed or planned (a point out of reach, a point outside
the zone in mode ``inside``, a takt below the cycle's minimum, a failed plan) is a row with the
reason, not an error.
"""

from __future__ import annotations

import dataclasses
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj.cells.points import resolve_points
from zonetraj.cells.run import run_cell
from zonetraj.cells.spec import CellSpec
from zonetraj.errors import InputError, SolverError
from zonetraj.layout.spec import LayoutSpec
from zonetraj.model.mounting import Mounting, mounted_robot
from zonetraj.model.robot import Robot
from zonetraj.zones.analysis import ZoneOptions, analyze
from zonetraj.zones.zone import Zone

SEGMENT_SAMPLES = 101  # samples per straight joint segment, its ends included
PLAN_FIELDS = ("planned", "reason", "cycle_energy_J", "cycle_time_s", "plan_cpu_s")  # what planning sets


@dataclass(frozen=True)
class LayoutContext:
    """What every candidate shares: the layout, the arm mounted once (``robot``) and its zone."""

    layout: LayoutSpec
    robot: Robot
    zone: Zone

    @classmethod
    def build(cls, layout: LayoutSpec, model_file: str | Path) -> LayoutContext:
        """The arm mounted as the cell says but at the origin with no yaw (written to
        ``model_file`` when that changes the model), and its zone (default options)."""
        mounting = reference_mounting(layout.cell.mounting)
        robot = mounted_robot(layout.cell.model, mounting, model_file)
        return cls(layout, robot, analyze(robot, ZoneOptions()).zone)


def reference_mounting(mounting: Mounting) -> Mounting:
    """``mounting`` at the origin with no yaw: the frame every candidate's points are mapped to."""
    roll, pitch, _ = mounting.base_rpy
    return dataclasses.replace(mounting, base_xyz=(0.0, 0.0, 0.0), base_rpy=(roll, pitch, 0.0))


def given_pose(cell: CellSpec) -> np.ndarray:
    """(3,) the cell's own base (x m, y m, yaw deg)."""
    x, y, _ = cell.mounting.base_xyz
    return np.array([x, y, np.degrees(cell.mounting.base_rpy[2])])


def to_arm_frame(xyz: np.ndarray, pose: np.ndarray, z: float) -> np.ndarray:
    """A cell position ``xyz`` (3,) m in the frame of the arm with its base at ``pose`` (x m, y m,
    yaw deg) and height ``z`` m: Rz(−yaw)·(xyz − (x, y, z))."""
    yaw = np.radians(pose[2])
    c, s = np.cos(yaw), np.sin(yaw)
    d = np.asarray(xyz, float) - np.array([pose[0], pose[1], z])
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])


def candidate_cell(layout: LayoutSpec, pose: np.ndarray) -> CellSpec:
    """The cell as the mounted arm sees it with its base at ``pose``: the reference mounting and
    every tool position mapped into the arm's frame (joint values unchanged)."""
    cell = layout.cell

    def moved(xyz: tuple[float, float, float]) -> tuple[float, float, float]:
        x, y, z = (float(v) for v in to_arm_frame(np.array(xyz), pose, layout.z))
        return x, y, z

    points = {name: point if point.xyz is None else dataclasses.replace(point, xyz=moved(point.xyz))
              for name, point in cell.points.items()}
    return dataclasses.replace(cell, mounting=reference_mounting(cell.mounting), points=points)


def straight_segments(q: list[np.ndarray], samples: int = SEGMENT_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """The cycle's straight joint segments through the configurations ``q`` (each (n,)), in
    order: (k, samples, n) samples q_a + s·(q_b − q_a), s in [0, 1], and (k, n) the Δq's."""
    starts, ends = np.array(q[:-1]), np.array(q[1:])
    s = np.linspace(0.0, 1.0, samples)[None, :, None]
    return starts[:, None, :] + s * (ends - starts)[:, None, :], ends - starts


def predictors(robot: Robot, zone: Zone, q: list[np.ndarray]) -> dict[str, float]:
    """The cheap predictors of the cycle through ``q`` (:func:`straight_segments`):
    ``zone_share`` (the samples' share inside the zone, exact membership), ``zone_score`` (their
    mean zone score) and ``inertia`` (the mean of Δqᵀ M(q) Δq over the samples, kg·m², i.e. twice
    the kinetic energy at unit-time traversal, summed units of rad² and m²)."""
    samples, steps = straight_segments(q)
    flat = samples.reshape(-1, samples.shape[-1])
    masses = robot.dynamics.M(flat).reshape(*samples.shape[:2], robot.n, robot.n)
    inertia = np.einsum("kj,ksji,ki->ks", steps, masses, steps)
    return {"zone_share": float(np.mean(zone.contains(flat))), "zone_score": float(np.mean(zone.score(flat))),
            "inertia": float(np.mean(inertia))}


def assess(context: LayoutContext, pose: np.ndarray) -> dict[str, Any]:
    """The cheap stages at ``pose`` (x m, y m, yaw deg): a row with ``reachable`` and ``reason``
    and, when every point is reached, the :func:`predictors`."""
    cell = candidate_cell(context.layout, pose)
    row: dict[str, Any] = {"x": float(pose[0]), "y": float(pose[1]), "yaw_deg": float(pose[2]),
                           "z": context.layout.z, "reachable": False, "reason": "",
                           "zone_share": None, "zone_score": None, "inertia": None, "planned": False,
                           "cycle_energy_J": None, "cycle_time_s": None}
    try:
        points = resolve_points(cell, context.robot, context.zone)
    except InputError as exc:
        row["reason"] = _short(str(exc), cell)
        return row
    row["reachable"] = True
    row.update(predictors(context.robot, context.zone, [points[name].q for name in cell.moves]))
    return row


def plan_candidate(layout: LayoutSpec, row: dict[str, Any]) -> dict[str, Any]:
    """``row`` of a reachable candidate with its planned cycle (the cell's run,
    :func:`zonetraj.cells.run.run_cell`, which mounts the arm and analyses its zone itself, with
    the layout's front points and re-checks): ``cycle_energy_J``
    of the energy-optimal split at the takt and ``cycle_time_s`` at full speed (Σ T_min + the
    dwells), and the CPU time of the plan ``plan_cpu_s``; on failure ``reason`` says why and the
    energy stays None. The fields set are :data:`PLAN_FIELDS`."""
    pose = np.array([row["x"], row["y"], row["yaw_deg"]])
    cell = candidate_cell(layout, pose)
    started = time.process_time()
    planned = dict(row, planned=True)
    with tempfile.TemporaryDirectory(prefix="zonetraj-layout-") as scratch:  # run_cell's model.xml
        try:
            run = run_cell(cell, scratch, front_points=layout.front_points, recheck=layout.recheck)
        except (InputError, SolverError) as exc:
            return dict(planned, reason=_short(str(exc), cell), plan_cpu_s=time.process_time() - started)
    planned["cycle_energy_J"] = run.strategies["energy_optimal"].cycle.energy_J
    planned["cycle_time_s"] = float(sum(f.minimum_duration_s for f in run.fronts.values()) + sum(cell.dwell_s))
    planned["plan_cpu_s"] = time.process_time() - started
    return planned


def _short(message: str, cell: CellSpec) -> str:
    """A message without the cell file's path (every row has the same)."""
    return message.replace(f"{cell.path}: ", "")
