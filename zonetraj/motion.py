"""MotionLaw: a motion law sampled at a fixed period, its checks and its CSV + JSON files.

A law is what a controller runs: at t_k = k·dt the joint positions q, velocities q̇,
accelerations q̈ and the efforts τ that produce them (from the arm's inverse dynamics). It is
written as ``law.csv`` (header ``t,q1..qn,qd1..qdn,qdd1..qddn,tau1..taun``, one row per sample,
every number in shortest round-trip form so reading it back gives the same floats) with a JSON
sidecar ``law.json`` (model hash, limits, method, zone parameters, duration).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from zonetraj.arms import write_atomically
from zonetraj.errors import InputError
from zonetraj.limits import Limits
from zonetraj.robot import Robot

FORMAT_VERSION = 1

# Tolerances of MotionLaw.check (why each has its size is in check's docstring).
LIMIT_RTOL = 1e-6
RANGE_ATOL = 1e-6
TAU_RTOL = 1e-8
CONSISTENCY_RTOL = 2e-2
VELOCITY_RTOL = 1e-8
CONSISTENCY_WINDOW = 10


class ZoneLike(Protocol):
    """What the law needs of a zone (``zonetraj.zones.Zone`` provides it)."""

    alpha: float
    combine: str
    joints: list[int]

    def contains(self, q: np.ndarray) -> np.ndarray: ...

    def distance_outside(self, q: np.ndarray) -> np.ndarray: ...


def zone_parameters(zone: ZoneLike | None) -> dict[str, Any] | None:
    """The zone's defining parameters for the JSON sidecar (None: no zone)."""
    if zone is None:
        return None
    params = {"alpha": float(zone.alpha), "combine": str(zone.combine), "joints": [int(j) for j in zone.joints]}
    if hasattr(zone, "fraction"):
        params["fraction"] = float(zone.fraction)
    return params


def mechanical_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ |τᵢ q̇ᵢ| dt by the trapezoid rule over samples t (K,), tau and qd (K, n): the work
    the actuators do, motoring and braking alike (no regeneration), in J."""
    power = np.abs(np.asarray(tau) * np.asarray(qd)).sum(axis=1)
    return float(np.sum((power[1:] + power[:-1]) * np.diff(t)) / 2)


def sample_times(duration: float, dt: float) -> tuple[np.ndarray, float]:
    """Sample times t = k·dt (M,) covering ``duration`` (s) rounded up to whole periods, and the
    factor λ = duration / t[-1] ≤ 1 by which a law must be slowed to end on the last sample:
    its own time is λ·t, q̇ scales by λ and q̈ by λ² — which keeps velocity and acceleration
    limits and moves efforts towards the static ones (between the moving and the resting τ)."""
    periods = max(1, math.ceil(duration / dt - 1e-9))
    return np.arange(periods + 1) * dt, duration / (periods * dt)


def csv_header(n: int) -> list[str]:
    """``t, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun``."""
    return ["t"] + [f"{name}{i}" for name in ("q", "qd", "qdd", "tau") for i in range(1, n + 1)]


@dataclass(frozen=True)
class Finding:
    """One check: ``worst`` is the largest violation measure found, ``bound`` what it may reach."""

    name: str
    ok: bool
    worst: float
    bound: float
    detail: str

    def line(self) -> str:
        return f"{'ok  ' if self.ok else 'FAIL'} {self.name:<28} worst {self.worst:.4g} (bound {self.bound:.4g}) {self.detail}"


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
        for f in self.findings:
            if f.name == name:
                return f
        raise KeyError(name)

    def summary(self) -> str:
        return "\n".join(f.line() for f in self.findings)


@dataclass(frozen=True)
class MotionLaw:
    """Samples of a motion law.

    Attributes:
        t: (N,) sample times, s, from 0, strictly increasing (period ``dt`` for laws zonetraj makes).
        q, qd, qdd: (N, n) joint positions (rad or m), velocities (/s), accelerations (/s²).
        tau: (N, n) joint efforts, N·m or N: the inverse dynamics of (q, q̇, q̈).
        method: how the law was made ("toppra", "ruckig", "nlp", …).
        model_hash: SHA-256 of the model file the law was made for.
        limits: the limits it was made under (None if unknown).
        zone: the zone's parameters (:func:`zone_parameters`), None if made without a zone.
        info: method-specific facts (grid size, path deviation, …), JSON-ready.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    method: str
    model_hash: str
    limits: Limits | None = None
    zone: dict[str, Any] | None = None
    info: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        arrays = {name: np.asarray(getattr(self, name), dtype=float) for name in ("q", "qd", "qdd", "tau")}
        if t.ndim != 1 or t.size < 2:
            raise InputError(f"a motion law needs at least 2 samples in a 1-D time array, got shape {t.shape}")
        shapes = {a.shape for a in arrays.values()}
        if len(shapes) != 1 or arrays["q"].ndim != 2 or arrays["q"].shape[0] != t.size:
            raise InputError(f"q, qd, qdd, tau must all be (N, n) with N = {t.size} samples, got "
                             f"{ {k: v.shape for k, v in arrays.items()} }")
        if not (np.all(np.isfinite(t)) and all(np.all(np.isfinite(a)) for a in arrays.values())):
            raise InputError("a motion law must hold finite numbers only (found NaN or inf)")
        if np.any(np.diff(t) <= 0):
            k = int(np.argmax(np.diff(t) <= 0)) + 1
            raise InputError(f"sample times must increase strictly: t[{k}] = {t[k]} follows t[{k - 1}] = {t[k - 1]}")
        object.__setattr__(self, "t", t)
        for name, a in arrays.items():
            object.__setattr__(self, name, a)

    @classmethod
    def from_samples(cls, robot: Robot, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, *,
                     method: str, limits: Limits | None = None, zone: ZoneLike | None = None,
                     info: dict[str, Any] | None = None) -> MotionLaw:
        """A law from kinematic samples, with τ from ``robot.dynamics.inverse`` (shapes as the class)."""
        tau = robot.dynamics.inverse(np.asarray(q, float), np.asarray(qd, float), np.asarray(qdd, float))
        return cls(t=t, q=q, qd=qd, qdd=qdd, tau=tau, method=method, model_hash=robot.model_hash,
                   limits=limits, zone=zone_parameters(zone), info=dict(info or {}))

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.q.shape[1]

    @property
    def duration(self) -> float:
        """t at the last sample, s."""
        return float(self.t[-1] - self.t[0])

    @property
    def energy_J(self) -> float:
        """The actuators' mechanical energy ∫ Σ|τᵢ q̇ᵢ| dt, J (:func:`mechanical_energy_J`)."""
        return mechanical_energy_J(self.t, self.tau, self.qd)

    @property
    def dt(self) -> float:
        """The sample period, s (the median step: laws zonetraj makes are uniform)."""
        return float(np.median(np.diff(self.t)))

    @property
    def jerk(self) -> np.ndarray:
        """(N-1, n) mean jerk over each sample step, Δq̈/Δt, /s³."""
        return np.diff(self.qdd, axis=0) / np.diff(self.t)[:, None]

    # ------------------------------------------------------------------ checks
    def check(self, robot: Robot, limits: Limits | None = None, zone: ZoneLike | None = None, *,
              check_jerk: bool | None = None) -> LawCheck:
        """Check the law against the arm, its limits and a zone.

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
          switching its jerk's sign, a TOPPRA bang-bang switch within one period).
        - ``τ = inverse dynamics``: |τ − ID(q, q̇, q̈)| ≤ TAU_RTOL·(1 + max|ID|) per joint.
        """
        findings = [self._check_model(robot)]
        findings.append(self._check_range(robot))
        limits = limits if limits is not None else self.limits
        if limits is not None:
            if limits.velocity.shape != (self.n,):
                raise InputError(f"limits are for {limits.velocity.size} joints, the law has {self.n}")
            findings.append(_limit_finding("velocity limits", np.abs(self.qd), limits.velocity, self.t))
            findings.append(_limit_finding("acceleration limits", np.abs(self.qdd), limits.acceleration, self.t))
            findings.append(_limit_finding("effort limits", np.abs(self.tau), limits.effort, self.t))
            if check_jerk if check_jerk is not None else self.method == "ruckig":
                findings.append(_limit_finding("jerk limits", np.abs(self.jerk), limits.jerk, self.t[:-1]))
        if zone is not None:
            findings.append(self._check_zone(zone))
        scale = np.abs(self.qdd).max(axis=0)
        speed = np.abs(self.qd).max(axis=0)
        if limits is not None:
            scale = np.maximum(scale, np.where(np.isfinite(limits.acceleration), limits.acceleration, 0.0))
            speed = np.maximum(speed, np.where(np.isfinite(limits.velocity), limits.velocity, 0.0))
        findings.extend(self._check_consistency(scale, speed))
        findings.append(self._check_dynamics(robot))
        return LawCheck(findings)

    def _check_model(self, robot: Robot) -> Finding:
        same = self.model_hash == robot.model_hash and robot.n == self.n
        detail = "" if same else (f"law made for model {self.model_hash[:12]} with {self.n} joints, "
                                  f"checked against {robot.model_hash[:12]} ({robot.n} joints)")
        return Finding("model", same, 0.0 if same else 1.0, 0.0, detail)

    def _check_range(self, robot: Robot) -> Finding:
        if robot.n != self.n:
            return Finding("joint ranges", False, math.inf, RANGE_ATOL, "joint count differs")
        bounds = robot.bounds
        excess = np.maximum(bounds[:, 0] - self.q, self.q - bounds[:, 1])
        k, j = np.unravel_index(int(np.argmax(excess)), excess.shape)
        return Finding("joint ranges", bool(excess[k, j] <= RANGE_ATOL), float(excess[k, j]), RANGE_ATOL,
                       f"(rad or m past the range, < 0: inside) at t = {self.t[k]:.4f} s, joint {j + 1}")

    def _check_zone(self, zone: ZoneLike) -> Finding:
        inside = np.asarray(zone.contains(self.q), dtype=bool)
        if inside.all():
            return Finding("zone", True, 0.0, 0.0, "all samples inside")
        k = int(np.argmin(inside))
        distance = np.asarray(zone.distance_outside(self.q), dtype=float)
        return Finding("zone", False, float(distance.max()), 0.0,
                       f"{int((~inside).sum())} samples outside, first at t = {self.t[k]:.4f} s, q = {self.q[k]}")

    def _check_consistency(self, acceleration_scale: np.ndarray, velocity_scale: np.ndarray) -> list[Finding]:
        steps = np.diff(self.t)[:, None]
        slope_q = np.diff(self.q, axis=0) / steps
        mean_qd = 0.5 * (self.qd[1:] + self.qd[:-1])
        allowed_v = steps * np.abs(self.qdd).max(axis=0) / 2 + VELOCITY_RTOL * velocity_scale + 1e-12
        velocity = _ratio_finding("qd consistent with q", np.abs(slope_q - mean_qd) / allowed_v, self.t,
                                  "(residual / allowance)")
        # q̈ against q̇ over windows of CONSISTENCY_WINDOW steps: Δq̇ must equal the trapezoid
        # integral of q̈. The trapezoid rule errs by at most Δt/2 per step times the change of q̈
        # in it when q̈ moves monotonically (jumps included); moves hidden inside a step (a
        # bang-bang switch of TOPPRA within one period) get CONSISTENCY_RTOL·scale of slack.
        area = np.vstack([np.zeros((1, self.n)), np.cumsum(0.5 * (self.qdd[1:] + self.qdd[:-1]) * steps, axis=0)])
        variation = np.vstack([np.zeros((1, self.n)),
                               np.cumsum(0.5 * steps * np.abs(np.diff(self.qdd, axis=0)), axis=0)])
        w = min(CONSISTENCY_WINDOW, len(self.t) - 1)
        residual = np.abs((self.qd[w:] - self.qd[:-w]) - (area[w:] - area[:-w]))
        span = (self.t[w:] - self.t[:-w])[:, None]
        allowed_a = CONSISTENCY_RTOL * acceleration_scale * span + (variation[w:] - variation[:-w]) + 1e-12
        acceleration = _ratio_finding("qdd consistent with qd", residual / allowed_a, self.t,
                                      "(residual / allowance)")
        return [velocity, acceleration]

    def _check_dynamics(self, robot: Robot) -> Finding:
        if robot.n != self.n:
            return Finding("tau = inverse dynamics", False, math.inf, 1.0, "joint count differs")
        expected = robot.dynamics.inverse(self.q, self.qd, self.qdd)
        allowed = TAU_RTOL * (1 + np.abs(expected).max(axis=0))
        return _ratio_finding("tau = inverse dynamics", np.abs(self.tau - expected) / allowed, self.t,
                              "(residual / allowance)")

    # ------------------------------------------------------------------ files
    def metadata(self) -> dict[str, Any]:
        """The JSON sidecar's content."""
        return {"format": "zonetraj-motion-law", "version": FORMAT_VERSION, "method": self.method,
                "model_hash": self.model_hash, "joints": self.n, "samples": int(self.t.size),
                "dt": self.dt, "duration": self.duration,
                "limits": self.limits.to_dict() if self.limits is not None else None,
                "zone": self.zone, "info": self.info}

    def to_csv(self, path: str | Path) -> tuple[Path, Path]:
        """Write ``path`` (CSV) and its sidecar (same name, ``.json``), each atomically; returns both."""
        path = Path(path)
        sidecar = path.with_suffix(".json")
        table = np.column_stack([self.t, self.q, self.qd, self.qdd, self.tau])
        lines = [",".join(csv_header(self.n))]
        lines.extend(",".join(map(repr, row)) for row in table.tolist())
        write_atomically(path, "\n".join(lines) + "\n")
        write_atomically(sidecar, json.dumps(self.metadata(), indent=2) + "\n")
        return path, sidecar


def _limit_finding(name: str, magnitude: np.ndarray, limit: np.ndarray, t: np.ndarray) -> Finding:
    """|x| ≤ limit·(1 + LIMIT_RTOL), worst as a ratio |x|/limit."""
    finding = _ratio_finding(name, magnitude / limit, t, "(ratio to limit)")
    return replace(finding, ok=finding.worst <= 1 + LIMIT_RTOL, bound=1 + LIMIT_RTOL)


def _ratio_finding(name: str, ratio: np.ndarray, t: np.ndarray, what: str) -> Finding:
    """``ratio`` (N, n) of a quantity to what it may reach must stay ≤ 1."""
    k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[k, j])
    return Finding(name, worst <= 1.0, worst, 1.0, f"{what} at t = {t[k]:.4f} s, joint {j + 1}")


def load_law(path: str | Path, sidecar: str | Path | None = None) -> MotionLaw:
    """Read a law written by :meth:`MotionLaw.to_csv` (sidecar default: same name, ``.json``).

    Raises:
        InputError: a file is missing or malformed; CSV problems (missing columns, a value that
            is not a finite number, t not increasing) name the line.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"law file {path} not found")
    sidecar = Path(sidecar) if sidecar is not None else path.with_suffix(".json")
    meta = _read_sidecar(sidecar)
    table = _read_table(path, int(meta["joints"]))
    n = int(meta["joints"])
    if table.shape[0] != int(meta["samples"]):
        raise InputError(f"{path} has {table.shape[0]} samples but {sidecar} says {meta['samples']}: "
                         "the two files are not from the same law; write them again together")
    blocks = [table[:, 1 + i * n: 1 + (i + 1) * n] for i in range(4)]
    limits = Limits.from_dict(meta["limits"]) if meta.get("limits") else None
    return MotionLaw(t=table[:, 0], q=blocks[0], qd=blocks[1], qdd=blocks[2], tau=blocks[3], method=meta["method"],
                     model_hash=meta["model_hash"], limits=limits, zone=meta.get("zone"), info=meta.get("info", {}))


def _read_sidecar(sidecar: Path) -> dict[str, Any]:
    if not sidecar.is_file():
        raise InputError(f"sidecar {sidecar} not found: a law.csv needs its law.json beside it (give --meta PATH "
                         "if it lives elsewhere)")
    try:
        meta = json.loads(sidecar.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"{sidecar} is not valid JSON (line {exc.lineno}): {exc.msg}") from None
    missing = [k for k in ("method", "model_hash", "joints", "samples") if k not in meta]
    if meta.get("format") != "zonetraj-motion-law" or missing:
        raise InputError(f"{sidecar} is not a zonetraj motion-law sidecar (missing {missing or ['format']}): "
                         "write it with MotionLaw.to_csv or `zonetraj plan`")
    return meta


def _read_table(path: Path, n: int) -> np.ndarray:
    """The CSV's numbers as (N, 1 + 4n), checked line by line."""
    expected = csv_header(n)
    rows: list[list[float]] = []
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None:
            raise InputError(f"{path} is empty: expected the header {','.join(expected)}")
        header = [h.strip() for h in header]
        if header != expected:
            missing = [h for h in expected if h not in header]
            what = f"missing columns {missing}" if missing else f"columns {header}"
            raise InputError(f"{path} line 1: {what}; expected the header {','.join(expected)}")
        previous_t = -math.inf
        for row in reader:
            line = reader.line_num
            if not row:
                continue
            if len(row) != len(expected):
                raise InputError(f"{path} line {line}: {len(row)} values, expected {len(expected)} (one per column)")
            try:
                values = [float(v) for v in row]
            except ValueError:
                raise InputError(f"{path} line {line}: {next(v for v in row if not _is_float(v))!r} is not a number") from None
            if not all(math.isfinite(v) for v in values):
                column = expected[next(i for i, v in enumerate(values) if not math.isfinite(v))]
                raise InputError(f"{path} line {line}: column {column} is {row[expected.index(column)]}, "
                                 "not a finite number")
            if values[0] <= previous_t:
                raise InputError(f"{path} line {line}: t = {values[0]} does not increase (previous t = {previous_t}); "
                                 "samples must be in time order without repeats")
            previous_t = values[0]
            rows.append(values)
    if len(rows) < 2:
        raise InputError(f"{path} has {len(rows)} samples: a law needs at least 2")
    return np.array(rows)


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
