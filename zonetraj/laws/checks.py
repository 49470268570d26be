"""The checks of a motion law: each property it must have, with its worst value and where.

``check_law`` (also :meth:`MotionLaw.check`) returns a :class:`LawCheck`, one :class:`Finding`
per property; the tolerances are below, and why each has its size is in ``check_law``'s
docstring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from zonetraj._core.checks import instance
from zonetraj.errors import InputError
from zonetraj.model.arguments import check_robot
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

if TYPE_CHECKING:
    from zonetraj.laws.law import MotionLaw

LIMIT_RTOL = 1e-6
RANGE_ATOL = 1e-6
TAU_RTOL = 1e-8
CONSISTENCY_RTOL = 2e-2
VELOCITY_RTOL = 1e-8
CONSISTENCY_WINDOW = 10


@dataclass(frozen=True)
class Finding:
    """One check: ``worst`` is the largest violation measure found, ``bound`` what it may reach."""

    name: str
    ok: bool
    worst: float
    bound: float
    detail: str

    def line(self) -> str:
        # Enough digits to show a small excess over a bound near 1 (1.00045 against 1.000001).
        return (f"{'ok  ' if self.ok else 'FAIL'} {self.name:<28} worst {self.worst:.7g} (bound {self.bound:.7g}) "
                f"{self.detail}")


@dataclass(frozen=True)
class LawCheck:
    """The result of :meth:`MotionLaw.check`: one finding per property."""

    findings: list[Finding]

    @property
    def ok(self) -> bool:
        return all(f.ok for f in self.findings)

    def failures(self) -> list[Finding]:
        return [f for f in self.findings if not f.ok]

    def __getitem__(self, name: str) -> Finding:
        """The finding named ``name`` (InputError naming the findings there are if none is)."""
        for f in self.findings:
            if f.name == name:
                return f
        raise InputError(f"no check named {name!r}: the findings are {', '.join(repr(f.name) for f in self.findings)}")

    def summary(self) -> str:
        return "\n".join(f.line() for f in self.findings)


def check_law(law: MotionLaw, robot: Robot, limits: Limits | None = None, zone: ZoneLike | None = None, *,
              check_jerk: bool | None = None) -> LawCheck:
    """Check ``law`` against the arm, its limits (default: the law's own) and a zone.

    Findings (each with its worst value and where it occurs):
    - ``model``: the law was made for this model file (same hash).
    - ``joint ranges``: q within ``robot.bounds`` up to RANGE_ATOL (1e-6 rad or m).
    - ``velocity/acceleration/effort limits``: |q̇|, |q̈|, |τ| ≤ limit·(1 + LIMIT_RTOL).
    - ``jerk limits`` (when ``check_jerk``, default: for jerk-limited methods, i.e. "ruckig"):
      |Δq̈/Δt| ≤ jerk limit·(1 + LIMIT_RTOL).
    - ``zone``: every sample inside ``zone`` (``zone.contains``), when a zone is given.
    - ``q̇ consistent with q``: per step, |Δq/Δt − mean of the two q̇| ≤ Δt·max|q̈|/2 (twice
      the trapezoid rule's error bound Δt·max|q̈|/4), plus VELOCITY_RTOL·max(max|q̇|,
      velocity limit) for rounding and for a joint creeping at ~1e-7 rad/s at the end of a
      Ruckig law, whose reported q̈ is then 0.
    - ``q̈ consistent with q̇``: over every window of CONSISTENCY_WINDOW steps, |Δq̇ − the
      trapezoid integral of q̈| ≤ Σ Δt/2·|Δq̈| (the trapezoid rule's bound for q̈ moving
      monotonically within each step, jumps included) + CONSISTENCY_RTOL·max(max|q̈|,
      acceleration limit)·(window duration), the slack for moves hidden inside a step (Ruckig
      switching its jerk's sign, a TOPPRA bang-bang switch within one period). A TOPPRA q̈
      sawtooth with teeth of about one period is aliased past it; ``toppra_law`` then refines
      its grid (:mod:`zonetraj.laws.time_optimal`).
    - ``τ = inverse dynamics``: |τ − ID(q, q̇, q̈)| ≤ TAU_RTOL·(1 + max|ID|) per joint.
    """
    check_robot(robot)
    findings = [_check_model(law, robot)]
    findings.append(_check_range(law, robot))
    limits = limits if limits is not None else law.limits
    if limits is not None:
        instance(limits, Limits, "limits", "make them with zonetraj.Limits.for_robot(robot, …), or pass None")
        if limits.velocity.shape != (law.n,):
            raise InputError(f"limits are for {limits.velocity.size} joints, the law has {law.n}")
        findings.append(_limit_finding("velocity limits", np.abs(law.qd), limits.velocity, law.t))
        findings.append(_limit_finding("acceleration limits", np.abs(law.qdd), limits.acceleration, law.t))
        findings.append(_limit_finding("effort limits", np.abs(law.tau), limits.effort, law.t))
        if check_jerk if check_jerk is not None else law.method == "ruckig":
            findings.append(_limit_finding("jerk limits", np.abs(law.jerk), limits.jerk, law.t[:-1]))
    if zone is not None:
        findings.append(_check_zone(law, zone))
    scale = np.abs(law.qdd).max(axis=0)
    speed = np.abs(law.qd).max(axis=0)
    if limits is not None:
        scale = np.maximum(scale, np.where(np.isfinite(limits.acceleration), limits.acceleration, 0.0))
        speed = np.maximum(speed, np.where(np.isfinite(limits.velocity), limits.velocity, 0.0))
    findings.extend(_check_consistency(law, scale, speed))
    findings.append(_check_dynamics(law, robot))
    return LawCheck(findings)

def limit_differences(claimed: Limits, limits: Limits, joint_names: list[str]) -> list[str]:
    """Where ``claimed`` (the limits a law's sidecar says it was made for) differ from
    ``limits`` (those it is checked against) by more than LIMIT_RTOL: per kind, its first
    joint that differs, as ``"velocity q1 314.2 vs 3.142"``; empty when they agree."""
    differences = []
    for kind in ("velocity", "acceleration", "jerk", "effort"):
        said, actual = getattr(claimed, kind), getattr(limits, kind)
        if said.shape != actual.shape:
            differences.append(f"{kind} for {said.size} joints vs {actual.size}")
            continue
        alike = (said == actual) | (np.abs(said - actual) <= LIMIT_RTOL * np.abs(actual))  # inf == inf
        if not alike.all():
            j = int(np.argmin(alike))
            differences.append(f"{kind} {joint_names[j]} {said[j]:.4g} vs {actual[j]:.4g}")
    return differences


def _check_model(law: MotionLaw, robot: Robot) -> Finding:
    same = law.model_hash == robot.model_hash and robot.n == law.n
    detail = "" if same else (f"law made for model {law.model_hash[:12]} with {law.n} joints, "
                              f"checked against {robot.model_hash[:12]} ({robot.n} joints)")
    return Finding("model", same, 0.0 if same else 1.0, 0.0, detail)

def _check_range(law: MotionLaw, robot: Robot) -> Finding:
    if robot.n != law.n:
        return Finding("joint ranges", False, math.inf, RANGE_ATOL, "joint count differs")
    bounds = robot.bounds
    excess = np.maximum(bounds[:, 0] - law.q, law.q - bounds[:, 1])
    k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
    return Finding("joint ranges", bool(excess[k, j] <= RANGE_ATOL), float(excess[k, j]), RANGE_ATOL,
                   f"(rad or m past the range, < 0: inside) at t = {law.t[k]:.4f} s, joint {j + 1}")

def _check_zone(law: MotionLaw, zone: ZoneLike) -> Finding:
    inside = np.asarray(zone.contains(law.q), dtype=bool)
    if inside.all():
        return Finding("zone", True, 0.0, 0.0, "all samples inside")
    k = int(np.argmin(inside))
    distance = np.asarray(zone.distance_outside(law.q), dtype=float)
    return Finding("zone", False, float(distance.max()), 0.0,
                   f"{int((~inside).sum())} samples outside, first at t = {law.t[k]:.4f} s, q = {law.q[k]}")

def _check_consistency(law: MotionLaw, acceleration_scale: np.ndarray, velocity_scale: np.ndarray) -> list[Finding]:
    steps = np.diff(law.t)[:, None]
    slope_q = np.diff(law.q, axis=0) / steps
    mean_qd = 0.5 * (law.qd[1:] + law.qd[:-1])
    allowed_v = steps * np.abs(law.qdd).max(axis=0) / 2 + VELOCITY_RTOL * velocity_scale + 1e-12
    velocity = _ratio_finding("qd consistent with q", np.abs(slope_q - mean_qd) / allowed_v, law.t,
                              "(residual / allowance)")
    # q̈ against q̇ over windows of CONSISTENCY_WINDOW steps: Δq̇ must equal the trapezoid
    # integral of q̈. The trapezoid rule errs by at most Δt/2 per step times the change of q̈
    # in it when q̈ moves monotonically (jumps included); moves hidden inside a step (a
    # bang-bang switch of TOPPRA within one period) get CONSISTENCY_RTOL·scale of slack.
    area = np.vstack([np.zeros((1, law.n)), np.cumsum(0.5 * (law.qdd[1:] + law.qdd[:-1]) * steps, axis=0)])
    variation = np.vstack([np.zeros((1, law.n)),
                           np.cumsum(0.5 * steps * np.abs(np.diff(law.qdd, axis=0)), axis=0)])
    w = min(CONSISTENCY_WINDOW, len(law.t) - 1)
    residual = np.abs((law.qd[w:] - law.qd[:-w]) - (area[w:] - area[:-w]))
    span = (law.t[w:] - law.t[:-w])[:, None]
    allowed_a = CONSISTENCY_RTOL * acceleration_scale * span + (variation[w:] - variation[:-w]) + 1e-12
    acceleration = _ratio_finding("qdd consistent with qd", residual / allowed_a, law.t,
                                  "(residual / allowance)")
    return [velocity, acceleration]

def _check_dynamics(law: MotionLaw, robot: Robot) -> Finding:
    if robot.n != law.n:
        return Finding("tau = inverse dynamics", False, math.inf, 1.0, "joint count differs")
    expected = robot.dynamics.inverse(law.q, law.qd, law.qdd)
    allowed = TAU_RTOL * (1 + np.abs(expected).max(axis=0))
    return _ratio_finding("tau = inverse dynamics", np.abs(law.tau - expected) / allowed, law.t,
                          "(residual / allowance)")


def _limit_finding(name: str, magnitude: np.ndarray, limit: np.ndarray, t: np.ndarray) -> Finding:
    """|x| ≤ limit·(1 + LIMIT_RTOL), worst as a ratio |x|/limit."""
    finding = _ratio_finding(name, magnitude / limit, t, "(ratio to limit)")
    return replace(finding, ok=finding.worst <= 1 + LIMIT_RTOL, bound=1 + LIMIT_RTOL)


def _ratio_finding(name: str, ratio: np.ndarray, t: np.ndarray, what: str) -> Finding:
    """``ratio`` (N, n) of a quantity to what it may reach must stay ≤ 1."""
    k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[k, j])
    return Finding(name, worst <= 1.0, worst, 1.0, f"{what} at t = {t[k]:.4f} s, joint {j + 1}")
