"""The planner's result: a :class:`Plan` with its motion, time law, solver report and checks.

Units: t in s; q in rad (hinge) or m (slide), q̇ in rad/s or m/s, q̈ in rad/s² or m/s²,
τ in N·m or N; energy in J.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.planning.bspline import BSplineMotion
from zonetraj.planning.hermite_simpson import Knots
from zonetraj.planning.options import Mode, ObjectiveName, Representation

Motion = BSplineMotion | Knots  # what the planner optimizes: q, q̇, q̈ anywhere by ``evaluate``


@dataclass(frozen=True)
class TimeLaw:
    """Samples of a motion: t (K,) increasing from 0, q/qd/qdd/tau (K, n)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray

    def to_dict(self) -> dict[str, list]:
        return {name: np.asarray(getattr(self, name)).tolist() for name in ("t", "q", "qd", "qdd", "tau")}


@dataclass(frozen=True)
class Plan:
    """A planned rest-to-rest motion.

    Attributes:
        robot_name, model_hash, joint_names: the arm it was planned for.
        mode: "inside" | "free" | "outside" | "naive" | "line"; objective: the objective's name.
        start, goal: (n,) endpoint configurations (after any projection into the zone).
        motion: the motion the NLP optimized (exact q, q̇, q̈ anywhere through
            ``motion.evaluate``): a :class:`~zonetraj.planning.bspline.BSplineMotion` or
            Hermite–Simpson :class:`~zonetraj.planning.hermite_simpson.Knots`.
        representation: ``bspline`` or ``hermite_simpson``, the motion's.
        start_from: how the solver was started (the straight line, a guess plan, a smoothed
            energy solve first), and any fallback.
        time_law: the NLP's own points in time order, with the NLP's τ (B-spline: its check
            points, 2(K−3)+1; Hermite–Simpson: knots and interval midpoints, 2N+1).
        dense: the motion sampled ``dense_per_interval`` times per interval (per knot span or
            Hermite–Simpson interval), τ from ``robot.dynamics.inverse``; ``path`` is its q,
            (K_dense, n).
        objective_value: the objective as documented (without the solver's regularization).
        energy_J: ∫ Σ|τᵢ q̇ᵢ| dt evaluated exactly on the dense samples (trapezoid rule).
        solver_status, iterations, wall_time_s: IPOPT's report ("not optimized" for naive).
        max_violation: the largest constraint violation at the collocation points, as a
            fraction of each constraint's scale (see ``violations`` per group).
        dense_violations: per group, the largest violation on the dense samples (same scale).
        zone_time_fraction: the fraction of the dense samples (≈ of the time) inside the zone
            (exact membership, ``Zone.contains``); None when planned without a zone.
        notes: human-readable remarks (projections, IK choices).
    """

    robot_name: str
    model_hash: str
    joint_names: list[str]
    mode: Mode
    objective: ObjectiveName
    start: np.ndarray
    goal: np.ndarray
    motion: Motion
    representation: Representation
    start_from: str
    time_law: TimeLaw
    dense: TimeLaw
    dense_per_interval: int
    objective_value: float
    energy_J: float
    solver_status: str
    iterations: int
    wall_time_s: float
    max_violation: float
    violations: dict[str, float]
    dense_violations: dict[str, float]
    zone_time_fraction: float | None = None
    settings: dict = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return self.motion.duration_s

    @property
    def path(self) -> np.ndarray:
        """(K_dense, n) dense samples of q along the path."""
        return self.dense.q

    def to_dict(self) -> dict:
        """JSON-ready form (every field above but ``wall_time_s``, so identical plans give identical
        files; arrays as nested lists)."""
        return {
            "robot": self.robot_name, "model_hash": self.model_hash, "joint_names": self.joint_names,
            "mode": self.mode, "objective": self.objective,
            "start": self.start.tolist(), "goal": self.goal.tolist(),
            "duration_s": self.duration_s, "intervals": self.motion.intervals,
            "objective_value": self.objective_value, "energy_J": self.energy_J,
            "solver": {"status": self.solver_status, "iterations": self.iterations,
                       "representation": self.representation, "start_from": self.start_from},
            "max_violation": self.max_violation, "violations": self.violations,
            "dense_violations": self.dense_violations, "zone_time_fraction": self.zone_time_fraction,
            "settings": self.settings, "notes": self.notes,
            "motion": self.motion.to_dict(),
            "time_law": self.time_law.to_dict(),
            "path": {"dense_per_interval": self.dense_per_interval, "t": self.dense.t.tolist(),
                     "q": self.path.tolist()},
        }

    def write(self, out_dir: Path) -> list[Path]:
        """Write ``plan.json`` and ``path.csv`` (the dense samples: t, then q, q̇, q̈, τ per joint) atomically."""
        out_dir = Path(out_dir)
        d = self.dense
        header = ["t"] + [f"{kind}_{name}" for kind in ("q", "qd", "qdd", "tau") for name in self.joint_names]
        rows = np.column_stack([d.t, d.q, d.qd, d.qdd, d.tau])
        csv = ",".join(header) + "\n" + "\n".join(",".join(f"{v:.17g}" for v in row) for row in rows) + "\n"
        write_atomically(out_dir / "plan.json", json.dumps(self.to_dict(), indent=1) + "\n")
        write_atomically(out_dir / "path.csv", csv)
        return [out_dir / "plan.json", out_dir / "path.csv"]
