"""One candidate pose, cheap to expensive: reachability of the task points, the zone and
inertia predictors on the cycle's straight joint segments, the ranking cycle (one energy plan
per move), and for the ranking's top few the full cell run.

A candidate's pose (:data:`zonetraj.layout.spec.AXES`: x, y, yaw, shift_x, shift_y, shift_z)
moves the cell's base by x, y and the mounting height z in m and yaw in deg about the vertical,
and every tool position of the task by the rigid shift s (m). The arm is mounted once
(:class:`LayoutContext`: the cell's roll, pitch, tool and payload, at the origin with no yaw),
and a candidate's tool positions are mapped into that frame, p_arm = Rz(−yaw)·(p + s − (x, y, z));
since gravity is vertical, a translation and a yaw change neither the joint-space dynamics nor
the zone. Points given by joint values move with neither the base nor the shift: they are the
same configuration, and the same predictors' inputs, at every candidate. A candidate that
cannot be assessed or planned (a point out of reach, a point outside the zone in mode
``inside``, a takt below the cycle's minimum, a failed plan) is a row with the reason, not an
error.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj.cells.points import resolve_points
from zonetraj.cells.run import run_cell
from zonetraj.cells.spec import CellSpec, PointSpec
from zonetraj.errors import InputError, SolverError
from zonetraj.layout.spec import POSE_COLUMNS, LayoutSpec
from zonetraj.model.mounting import Mounting, mounted_robot
from zonetraj.model.robot import Robot
from zonetraj.planning import Plan
from zonetraj.planning.options import ObjectiveName
from zonetraj.zones.analysis import ZoneOptions, analyze
from zonetraj.zones.zone import Zone

SEGMENT_SAMPLES = 101  # samples per straight joint segment, its ends included
PLAN_FIELDS = ("planned", "reason", "cycle_energy_J", "cycle_time_s", "plan_cpu_s")  # what ranking sets
CONFIRM_FIELDS = ("confirmed_energy_J", "confirm_reason", "confirm_cpu_s", "gif")  # what confirming sets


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
    """(6,) the cell's own pose (:data:`~zonetraj.layout.spec.AXES`): its base's x m, y m and
    yaw deg, no shift."""
    x, y, _ = cell.mounting.base_xyz
    return np.array([x, y, np.degrees(cell.mounting.base_rpy[2]), 0.0, 0.0, 0.0])


def row_pose(row: dict[str, Any]) -> np.ndarray:
    """(6,) the pose of a candidate's ``row`` (its :data:`~zonetraj.layout.spec.POSE_COLUMNS`)."""
    return np.array([row[name] for name in POSE_COLUMNS], float)


def shifted(xyz: tuple[float, float, float] | np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(3,) the cell position ``xyz`` (m) moved by ``pose``'s shift of the task points."""
    return np.asarray(xyz, float) + pose[3:6]


def to_arm_frame(xyz: np.ndarray, pose: np.ndarray, z: float) -> np.ndarray:
    """A cell position ``xyz`` (3,) m in the frame of the arm with its base at ``pose`` (6,) (x m,
    y m, yaw deg; the shift s of the task points, m) and height ``z`` m: Rz(−yaw)·(xyz + s − (x, y, z))."""
    yaw = np.radians(pose[2])
    c, s = np.cos(yaw), np.sin(yaw)
    d = shifted(xyz, pose) - np.array([pose[0], pose[1], z])
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])


def _moved_points(cell: CellSpec, move: Callable[[tuple[float, float, float]], np.ndarray]) -> dict[str, PointSpec]:
    """The cell's points with every tool position replaced by ``move(xyz)`` (joint values unchanged)."""
    def triple(v: np.ndarray) -> tuple[float, float, float]:
        return float(v[0]), float(v[1]), float(v[2])

    return {name: point if point.xyz is None else dataclasses.replace(point, xyz=triple(move(point.xyz)))
            for name, point in cell.points.items()}


def candidate_cell(layout: LayoutSpec, pose: np.ndarray) -> CellSpec:
    """The cell as the mounted arm sees it with its base at ``pose`` (6,): the reference mounting
    and every tool position shifted and mapped into the arm's frame (joint values unchanged)."""
    cell = layout.cell
    points = _moved_points(cell, lambda xyz: to_arm_frame(np.array(xyz), pose, layout.z))
    return dataclasses.replace(cell, mounting=reference_mounting(cell.mounting), points=points)


def placed_cell(layout: LayoutSpec, pose: np.ndarray) -> CellSpec:
    """The cell in its own frame with its base at ``pose`` (6,): [arm] base_xyz (x, y, z) and the
    yaw set (the cell's roll and pitch kept), every tool position shifted: what best_cell.toml
    says, the same task for the arm as :func:`candidate_cell`."""
    cell = layout.cell
    roll, pitch, _ = cell.mounting.base_rpy
    mounting = dataclasses.replace(cell.mounting, base_xyz=(float(pose[0]), float(pose[1]), layout.z),
                                   base_rpy=(roll, pitch, float(np.radians(pose[2]))))
    return dataclasses.replace(cell, mounting=mounting, points=_moved_points(cell, lambda xyz: shifted(xyz, pose)))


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


def blank_row(pose: np.ndarray, z: float) -> dict[str, Any]:
    """The row of the candidate at ``pose`` (6,) and height ``z`` (m) before any stage: not
    reached, not ranked, not run in full."""
    return {**{name: float(v) for name, v in zip(POSE_COLUMNS, pose)}, "z": z, "reachable": False, "reason": "",
            "zone_share": None, "zone_score": None, "inertia": None, "planned": False, "cycle_energy_J": None,
            "cycle_time_s": None, "confirmed_energy_J": None, "confirm_reason": "", "confirm_cpu_s": None,
            "gif": None, "cell_folder": None}


def assess(context: LayoutContext, pose: np.ndarray) -> dict[str, Any]:
    """The cheap stages at ``pose`` (6,): a row (:func:`blank_row`) with ``reachable`` and
    ``reason`` and, when every point is reached, the :func:`predictors`."""
    cell = candidate_cell(context.layout, pose)
    row = blank_row(pose, context.layout.z)
    try:
        points = resolve_points(cell, context.robot, context.zone)
    except InputError as exc:
        row["reason"] = _short(str(exc), cell)
        return row
    row["reachable"] = True
    row.update(predictors(context.robot, context.zone, [points[name].q for name in cell.moves]))
    return row


def evaluate_candidate(context: LayoutContext, pose: np.ndarray) -> dict[str, Any]:
    """The candidate at ``pose`` (6,) assessed (:func:`assess`) and, when every point is
    reached, ranked (:func:`rank_candidate`): one task's work, its CPU time ``task_cpu_s``."""
    started = time.process_time()
    row = assess(context, pose)
    row = rank_candidate(context, row) if row["reachable"] else row
    return dict(row, task_cpu_s=time.process_time() - started)


def rank_candidate(context: LayoutContext, row: dict[str, Any]) -> dict[str, Any]:
    """``row`` of a reachable candidate with its ranking cycle (cheap, against the full cell run
    of :func:`confirm_candidate`): each move's time-optimal plan, the takt filled by one speed
    factor k ≥ 1 for every move (T_i = k·T_min,i, as the cells' speed override), each move then
    planned energy-optimal at its T_i (a cold solve: from the straight line) and the moves and
    dwells joined into the cycle law (:func:`zonetraj.cells.cycle.join_laws`). Sets
    :data:`PLAN_FIELDS`: ``cycle_energy_J`` (the joined law's energy under the cell's energy
    model), ``cycle_time_s`` at full speed (Σ T_min + the dwells; also when the takt is below
    it) and ``plan_cpu_s``; on failure ``reason`` says why and the energy stays None.

    No energy–time front (the full run's dominant cost): one energy plan per move instead of a
    front's points, a re-plan and the replay, about a quarter of the CPU (docs/layout.md)."""
    from zonetraj.cells.cycle import cycle_parts, join_laws
    from zonetraj.cells.run import LAW_PERIOD_S
    from zonetraj.laws.from_plans import nlp_law
    from zonetraj.model.energy import require_motor_data
    from zonetraj.model.limits import Limits
    from zonetraj.planning import ObjectiveOptions, PlanOptions, plan

    cell = candidate_cell(context.layout, row_pose(row))
    robot, zone = context.robot, context.zone
    started = time.process_time()
    planned = dict(row, planned=True)
    moves = list(zip(cell.move_names, cell.moves[:-1], cell.moves[1:]))
    try:
        points = resolve_points(cell, robot, zone)
        limits = Limits.for_robot(robot)
        options = PlanOptions(limits=limits, objective_options=ObjectiveOptions(
            energy_model=cell.energy, motors=require_motor_data(robot, cell.energy)))

        def planned_move(name: str, a: str, b: str, objective: ObjectiveName, duration_s: float | None = None) -> Plan:
            # The planner places each endpoint of an inside move itself (kept inside the zone, moved
            # off its boundary layer), the same way for every move through a point, so the moves meet.
            try:
                return plan(robot, points[a].q, points[b].q, zone, cell.mode, objective, duration_s=duration_s,
                            options=options)
            except (InputError, SolverError) as exc:
                raise type(exc)(f"move {name}: {exc}") from None

        fastest = [planned_move(name, a, b, "time") for name, a, b in moves]
        minimum = float(sum(p.duration_s for p in fastest))
        dwell = float(sum(cell.dwell_s))
        factor = 1.0 if cell.takt_s is None else (cell.takt_s - dwell) / minimum
        if factor < 1 - 1e-12:  # not ranked, but its cycle time at full speed is known (the heatmap shows it)
            return dict(planned, cycle_time_s=minimum + dwell, plan_cpu_s=time.process_time() - started,
                        reason=f"takt {cell.takt_s:g} s is below the cycle's minimum {minimum + dwell:.6g} s (Σ T_min "
                               f"{minimum:.6g} s + dwell {dwell:g} s): give a takt of at least that, or the minimum")
        kept = zone if cell.mode == "inside" else None
        laws = []
        for (name, a, b), fast in zip(moves, fastest):
            slow = fast if factor <= 1 + 1e-9 else planned_move(name, a, b, "energy", factor * fast.duration_s)
            laws.append((name, nlp_law(robot, slow, limits, zone=kept, dt=LAW_PERIOD_S)))
        cycle = join_laws(robot, cycle_parts(laws, cell.dwell_s, robot, limits), limits, cell.energy,
                          options.objective_options.motors)
    except (InputError, SolverError) as exc:
        return dict(planned, reason=_short(str(exc), cell), plan_cpu_s=time.process_time() - started)
    return dict(planned, cycle_energy_J=cycle.energy_J, cycle_time_s=minimum + dwell,
                plan_cpu_s=time.process_time() - started)


def confirm_candidate(layout: LayoutSpec, row: dict[str, Any], out: str | Path, *,
                      figures: bool = True) -> dict[str, Any]:
    """The full cell run (:func:`zonetraj.cells.run.run_cell`, what ``zonetraj cell`` does: the
    fronts with the layout's front points and re-checks, the energy-optimal split of the takt,
    re-planned, joined and replayed) of the candidate ``row``'s placed cell
    (:func:`placed_cell`), its files (:func:`zonetraj.cells.outputs.write_cell`, with the GIF
    unless ``figures`` is off) written into ``out``. Returns :data:`CONFIRM_FIELDS`:
    ``confirmed_energy_J`` (the energy-optimal cycle's energy; None on failure, ``confirm_reason``
    then says why), ``confirm_cpu_s`` and ``gif`` (cell.json's account of the GIF, or None)."""
    from zonetraj.cells.outputs import write_cell

    cell = placed_cell(layout, row_pose(row))
    started = time.process_time()
    try:
        run = run_cell(cell, out, front_points=layout.front_points, recheck=layout.recheck)
        summary = write_cell(run, out, figures=figures)
    except (InputError, SolverError) as exc:
        return {"confirmed_energy_J": None, "confirm_reason": _short(str(exc), cell),
                "confirm_cpu_s": time.process_time() - started, "gif": None}
    return {"confirmed_energy_J": run.strategies["energy_optimal"].cycle.energy_J, "confirm_reason": "",
            "confirm_cpu_s": time.process_time() - started, "gif": summary.get("figures", {}).get("gif")}


def _short(message: str, cell: CellSpec) -> str:
    """A message without the cell file's path (every row has the same)."""
    return message.replace(f"{cell.path}: ", "")
