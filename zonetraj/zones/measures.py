"""Classical inertia measures of an arm over its workspace, beside the paper's elements.

At a configuration q, with the mass matrix M(q) (n×n, armature included) and the translational
Jacobian J(q) (3×n, m/rad or 1) of the tool point:

- ``eig_min``, ``eig_max``: the extreme eigenvalues of M; ``condition``: κ₂ = eig_max/eig_min;
- ``condition_f``: the Frobenius-norm condition number ‖M‖_F ‖M⁻¹‖_F (≥ κ₂, ≤ √n κ₂): a smooth
  closed form, so a zone can be built on it (κ₂ has none: eigenvalues cross);
- ``gie``: the volume factor of Asada's generalized inertia ellipsoid of the tool, {v : vᵀ Λ v ≤ 1}
  with Λ = (J M⁻¹ Jᵀ)⁻¹ the tool's Cartesian inertia: its semi-axes are √eig(J M⁻¹ Jᵀ), and
  ``gie`` is their product — large where the tool is light to accelerate in every direction;
- ``yoshikawa``: Yoshikawa's dynamic manipulability √det(J (MᵀM)⁻¹ Jᵀ), the product of the
  singular values of J M⁻¹ — large where unit joint torques accelerate the tool much.

The tool moves in r ≤ 3 directions (r < 3 for a planar arm or one of fewer than three joints), so
the determinants are taken over those: the product of the r largest eigenvalues, written as the
sum of the r×r principal minors (the r-th elementary symmetric function of the eigenvalues), which
is smooth and is the product of the nonzero eigenvalues wherever the rank is r. r is the
Jacobian's generic rank: its largest rank over the workspace sample.

:func:`inertia_measures` reports each measure's extremes over the workspace box (a scrambled
Sobol sample, the best points refined by bounded L-BFGS-B) and its percentiles;
:func:`measure_badness` gives the smooth functions a zone is built on (``--measure``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import mujoco
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj.errors import InputError
from zonetraj.model.kinematics import point_function
from zonetraj.model.robot import Robot
from zonetraj.zones.extrema import sobol

Better = Literal["low", "high"]
# name → which end is favourable; the zone of a measure is near that end.
MEASURES: dict[str, Better] = {"eig_min": "high", "eig_max": "low", "condition": "low", "condition_f": "low",
                               "gie": "high", "yoshikawa": "high"}
ZONE_MEASURES = ("condition_f", "gie", "yoshikawa")  # the ones with a smooth closed form
SAMPLES_LOG2 = 12
_REFINED_STARTS = 4  # best sample points refined per measure and end
_RANK_TOLERANCE = 1e-9  # singular values below this fraction of the largest count as zero
_SEED = 20140102


@dataclass(frozen=True)
class MeasureExtremes:
    """One measure over the workspace: ``min``/``max`` and where (``argmin``/``argmax``, (n,)),
    which end is ``better``, its ``unit`` and ``percentiles`` (101,) — the 0th…100th of the sample."""

    name: str
    unit: str
    better: Better
    min: float
    max: float
    argmin: np.ndarray
    argmax: np.ndarray
    percentiles: np.ndarray


@dataclass(frozen=True)
class InertiaMeasures:
    """The measures of an arm: the ``tool`` point (site or body name), the tool's generic ``rank``
    r and one :class:`MeasureExtremes` per name of :data:`MEASURES`."""

    tool: str
    rank: int
    measures: list[MeasureExtremes]

    def measure(self, name: str) -> MeasureExtremes:
        """The measure called ``name``; InputError listing the names otherwise."""
        for m in self.measures:
            if m.name == name:
                return m
        raise InputError(f"no measure {name!r}: use one of {', '.join(MEASURES)}")

    def summary(self) -> str:
        """The table of extremes, as text."""
        lines = [f"inertia measures (tool {self.tool}, {self.rank} directions): "
                 f"{'min':>11}{'median':>11}{'max':>11}  better"]
        for m in self.measures:
            lines.append(f"  {m.name:<12}{m.unit:<14}{m.min:>11.5g}{m.percentiles[50]:>11.5g}{m.max:>11.5g}"
                         f"  {m.better}")
        return "\n".join(lines)


def default_tool(robot: Robot) -> str:
    """The tool point: the site called ``tool`` if the model has one, else the last link's origin."""
    model = robot.mujoco_model()
    return "tool" if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tool") >= 0 else robot.links[-1].name


def _principal_minor_sum(matrix: ca.SX, order: int) -> ca.SX:
    """Σ of the order×order principal minors of a square matrix: the product of its ``order``
    nonzero eigenvalues where its rank is ``order``."""
    return ca.sum1(ca.vertcat(*[ca.det(matrix[list(rows), list(rows)])
                                for rows in itertools.combinations(range(matrix.size1()), order)]))


def _smooth_measures(robot: Robot, tool: str, rank: int) -> ca.Function:
    """CasADi Function q (n, 1) → (condition_f, gie, yoshikawa) (3, 1), SX."""
    dyn = robot.dynamics
    mass = dyn.M_expr
    _, jacobian = point_function(robot, tool)(dyn.q)
    mobility_factor = ca.solve(mass, jacobian.T)  # M⁻¹ Jᵀ (n, 3), by symbolic QR
    inverse = ca.solve(mass, ca.SX.eye(robot.n))
    condition_f = ca.sqrt(ca.sumsqr(mass) * ca.sumsqr(inverse))
    # The minor sums are ≥ 0 (Gram matrices); fmax only clips rounding below 0 at singularities.
    gie = ca.sqrt(ca.fmax(_principal_minor_sum(jacobian @ mobility_factor, rank), 0))
    yoshikawa = ca.sqrt(ca.fmax(_principal_minor_sum(mobility_factor.T @ mobility_factor, rank), 0))
    return ca.Function(f"zt_measures_{robot.model_hash[:8]}_{tool}", [dyn.q],
                       [ca.vertcat(condition_f, gie, yoshikawa)])


class _Evaluator:
    """Every measure at a batch of configurations q (N, n) → (N, len(MEASURES)), in MEASURES' order."""

    def __init__(self, robot: Robot, tool: str, rank: int) -> None:
        self.robot = robot
        self.smooth = NumericFunction(_smooth_measures(robot, tool, rank))

    def __call__(self, q: np.ndarray) -> np.ndarray:
        eigenvalues = np.linalg.eigvalsh(self.robot.dynamics.M(q))
        smooth = self.smooth(q)[0].reshape(len(q), len(ZONE_MEASURES))
        by_name = {"eig_min": eigenvalues[:, 0], "eig_max": eigenvalues[:, -1],
                   "condition": eigenvalues[:, -1] / eigenvalues[:, 0],
                   **{name: smooth[:, i] for i, name in enumerate(ZONE_MEASURES)}}
        return np.stack([by_name[name] for name in MEASURES], axis=1)


def _generic_rank(robot: Robot, tool: str, q: np.ndarray) -> int:
    _, jacobian = NumericFunction(point_function(robot, tool))(q)
    singular = np.linalg.svd(jacobian, compute_uv=False)
    return int((singular > _RANK_TOLERANCE * singular.max()).sum(axis=1).max())


def _units(robot: Robot, rank: int) -> dict[str, str]:
    if set(robot.joint_types) != {"hinge"}:
        return dict.fromkeys(MEASURES, "(mixed)")  # slides make M's entries kg, kg·m and kg·m²
    return {"eig_min": "kg·m²", "eig_max": "kg·m²", "condition": "1", "condition_f": "1",
            "gie": f"kg^-{rank / 2:g}", "yoshikawa": f"(kg·m)^-{rank}"}


def _refine(evaluate, column: int, start: np.ndarray, bounds: np.ndarray, sign: float) -> tuple[np.ndarray, float]:
    """The measure's local minimum (sign +1) or maximum (−1) from ``start`` in the box (L-BFGS-B,
    finite-difference gradient: κ₂ and the eigenvalues are not smooth where eigenvalues cross)."""
    from scipy.optimize import Bounds, minimize  # scipy.optimize is slow to import; only the analysis needs it


    def objective(x: np.ndarray) -> float:
        return sign * evaluate(x[None])[0, column]

    result = minimize(objective, start, method="L-BFGS-B", bounds=Bounds(*bounds.T), options={"maxiter": 200})
    return result.x, float(evaluate(result.x[None])[0, column])


def inertia_measures(robot: Robot, tool: str | None = None, samples_log2: int = SAMPLES_LOG2) -> InertiaMeasures:
    """The inertia measures of ``robot`` over its workspace box (see the module docstring).

    Args:
        robot: the arm; its joint ranges are the box.
        tool: the site or body whose point the tool measures use (default :func:`default_tool`).
        samples_log2: log₂ of the Sobol sample's size.

    Raises:
        InputError: ``tool`` is neither a site nor a moving body (the message lists them).
    """
    tool = tool or default_tool(robot)
    lo, hi = robot.bounds.T
    q = lo + sobol(robot.n, samples_log2) * (hi - lo)
    rank = _generic_rank(robot, tool, q)
    evaluate = _Evaluator(robot, tool, rank)
    values = evaluate(q)
    units = _units(robot, rank)
    measures = []
    for column, (name, better) in enumerate(MEASURES.items()):
        ends = {}
        for sign, pick in ((1.0, np.argsort), (-1.0, lambda v: np.argsort(-v))):
            candidates = [(q[i], values[i, column]) for i in pick(values[:, column])[:_REFINED_STARTS]]
            candidates += [_refine(evaluate, column, start, robot.bounds, sign) for start, _ in candidates]
            ends[sign] = min(candidates, key=lambda c: sign * c[1])
        (argmin, low), (argmax, high) = ends[1.0], ends[-1.0]
        measures.append(MeasureExtremes(name, units[name], better, low, high, np.asarray(argmin, float),
                                        np.asarray(argmax, float), np.percentile(values[:, column], np.arange(101))))
    return InertiaMeasures(tool, rank, measures)


def check_zone_measures(names: list[str]) -> None:
    """InputError unless ``names`` are distinct :data:`ZONE_MEASURES` (the message says why)."""
    for name in names:
        if name not in ZONE_MEASURES:
            extra = (f"; {name} has no smooth closed form (eigenvalues cross), use condition_f for conditioning"
                     if name in MEASURES else "")
            raise InputError(f"no zone can be built on the measure {name!r}: use one of "
                             f"{', '.join(ZONE_MEASURES)}{extra}")
    if len(set(names)) != len(names):
        raise InputError(f"the measures {', '.join(names)} repeat one: name each once")


def measure_badness(robot: Robot, report: InertiaMeasures, names: list[str]) -> tuple[ca.Function, list[tuple]]:
    """The smooth functions a zone on measures ``names`` is built on, zero at each measure's
    favourable end: q (n, 1) → (len(names), 1) — the measure itself where low is better, its
    maximum minus it where high is better — with each one's (name, abs_min, abs_max) over the box.

    Raises:
        InputError: a name is not one of :data:`ZONE_MEASURES` (the message says why).
    """
    check_zone_measures(names)
    q = robot.dynamics.q
    smooth = _smooth_measures(robot, report.tool, report.rank)(q)
    outputs, ranges = [], []
    for name in names:
        m = report.measure(name)
        value = smooth[ZONE_MEASURES.index(name)]
        if m.better == "low":
            outputs.append(value)
            ranges.append((name, m.min, m.max))
        else:
            outputs.append(m.max - value)
            ranges.append((name, 0.0, m.max - m.min))
    return ca.Function("zt_zone_measures", [q], [ca.vertcat(*outputs)]), ranges
