"""MotionLaw: a motion law sampled at a fixed period, and its CSV + JSON form.

A law is what a controller runs: at t_k = k·dt the joint positions q, velocities q̇,
accelerations q̈ and the efforts τ that produce them (from the arm's inverse dynamics). It is
written as ``law.csv`` (header ``t,q_<joint>…,qd_<joint>…,qdd_<joint>…,tau_<joint>…``, as
``path.csv``; one row per sample, every number in shortest round-trip form so reading it back
gives the same floats) with a JSON sidecar ``law.json`` (robot, model hash, joint names, limits,
method, zone parameters, duration); :func:`zonetraj.laws.files.load_law` reads them back (and
version-1 files, whose columns are ``q1..qn`` without names), and :mod:`zonetraj.laws.checks`
holds its checks. :meth:`MotionLaw.eval` samples the law at any time.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj._core import checks
from zonetraj._core.files import write_atomically
from zonetraj.errors import InputError
from zonetraj.laws.checks import LawCheck, check_law
from zonetraj.model.arguments import check_path, check_robot
from zonetraj.model.energy import mechanical_energy_J
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

# 2: columns named by joint (q_<joint>, …), "robot" and "joint_names" in the sidecar.
# 1: columns q1..qn, qd1..qdn, qdd1..qddn, tau1..taun; no robot or joint names.
FORMAT_VERSION = 2
KINDS = ("q", "qd", "qdd", "tau")


def zone_parameters(zone: ZoneLike | None) -> dict[str, Any] | None:
    """The zone's defining parameters for the JSON sidecar (None: no zone)."""
    if zone is None:
        return None
    params = {"alpha": float(zone.alpha), "combine": str(zone.combine), "joints": [int(j) for j in zone.joints]}
    if hasattr(zone, "fraction"):
        params["fraction"] = float(zone.fraction)
    return params


def check_sample_period(dt: float) -> None:
    """Raise InputError unless the sample period ``dt`` (s) is a number in (0, 0.1]."""
    if not 0 < checks.real(dt, "sample period dt") <= 0.1:
        raise InputError(f"sample period dt = {dt} s must be in (0, 0.1] (controllers run at 1–10 ms)")


def csv_header(n: int, joint_names: Sequence[str] | None = None) -> list[str]:
    """``t, q_<joint>…, qd_<joint>…, qdd_<joint>…, tau_<joint>…`` for the ``n`` joints named
    ``joint_names``; without names, version 1's ``t, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun``.

    A column splits at its first underscore (no kind holds one), so joint names may hold
    underscores; the CSV quotes a name with a comma or a quote (when written)."""
    if joint_names is None:
        return ["t"] + [f"{kind}{i}" for kind in KINDS for i in range(1, n + 1)]
    return ["t"] + [f"{kind}_{name}" for kind in KINDS for name in joint_names]


def _csv_line(fields: Sequence[str]) -> str:
    """``fields`` as one CSV line (no line end), quoted where a field holds a comma or a quote."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="").writerow(fields)
    return buffer.getvalue()


def check_joint_names(names: Sequence[str], n: int) -> tuple[str, ...]:
    """``names`` as a tuple of ``n`` distinct, non-empty, one-line strings (InputError otherwise:
    a CSV column per name must stay on the header's line)."""
    names = tuple(names)
    if len(names) != n or not all(isinstance(name, str) and name and name.splitlines() == [name] for name in names):
        raise InputError(f"joint_names {list(names)!r} must be {n} non-empty one-line strings, one per joint")
    if len(set(names)) != n:
        raise InputError(f"joint_names {list(names)!r} repeat a name: give each joint its own")
    return names


def _quintic_hermite(h: np.ndarray, s: np.ndarray, q0: np.ndarray, qd0: np.ndarray, qdd0: np.ndarray,
                     q1: np.ndarray, qd1: np.ndarray, qdd1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ (m, n) at ``s`` (m, 1) s into steps of ``h`` (m, 1) s, of the quintic with value,
    first and second derivative (m, n) ``q0, qd0, qdd0`` at the step's start and ``q1, qd1, qdd1``
    at its end. In powers of s from the start, so s = 0 gives the start's values bit for bit."""
    dq = q1 - q0
    c3 = (20 * dq - (8 * qd1 + 12 * qd0) * h - (3 * qdd0 - qdd1) * h ** 2) / (2 * h ** 3)
    c4 = (-30 * dq + (14 * qd1 + 16 * qd0) * h + (3 * qdd0 - 2 * qdd1) * h ** 2) / (2 * h ** 4)
    c5 = (12 * dq - 6 * (qd1 + qd0) * h - (qdd0 - qdd1) * h ** 2) / (2 * h ** 5)
    c2 = qdd0 / 2
    q = q0 + s * (qd0 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
    qd = qd0 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))
    qdd = 2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))
    return q, qd, qdd


@dataclass(frozen=True)
class LawState:
    """A law evaluated at times t (:meth:`MotionLaw.eval`).

    Attributes:
        t: the times, s: a float, or (m,).
        q, qd, qdd: joint positions (rad or m), velocities (/s), accelerations (/s²): (n,) for
            a scalar t, else (m, n).
        tau: joint efforts, N·m or N, shaped as q.
    """

    t: float | np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray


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
        joint_names: (n,) the joints' names in the model, None if unknown (version-1 files).
        robot_name: the model's name (:attr:`Robot.name`), None if unknown.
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
    joint_names: tuple[str, ...] | None = None
    robot_name: str | None = None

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
        if self.joint_names is not None:
            object.__setattr__(self, "joint_names", check_joint_names(self.joint_names, arrays["q"].shape[1]))

    @classmethod
    def from_samples(cls, robot: Robot, samples: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray], *,
                     method: str, limits: Limits | None = None, zone: ZoneLike | None = None,
                     info: dict[str, Any] | None = None) -> MotionLaw:
        """A law from kinematic ``samples`` (t, q, q̇, q̈) — shapes as the class, what
        :meth:`PathTiming.sample <zonetraj.laws.time_optimal.PathTiming.sample>` gives — with τ
        from ``robot.dynamics.inverse``."""
        check_robot(robot)
        if not isinstance(samples, (tuple, list)) or len(samples) != 4:
            raise InputError(f"samples must be the 4 arrays (t, q, q̇, q̈), got {type(samples).__name__}")
        t, q, qd, qdd = samples
        tau = robot.dynamics.inverse(np.asarray(q, float), np.asarray(qd, float), np.asarray(qdd, float))
        return cls(t=t, q=q, qd=qd, qdd=qdd, tau=tau, method=method, model_hash=robot.model_hash,
                   limits=limits, zone=zone_parameters(zone), info=dict(info or {}),
                   joint_names=tuple(robot.joint_names), robot_name=robot.name)

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.q.shape[1]

    @property
    def duration_s(self) -> float:
        """The time from the first sample to the last, s."""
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

    def eval(self, t: float | np.ndarray, robot: Robot | None = None) -> LawState:
        """The law at times ``t`` (s, a float or (m,), within [t[0], t[-1]] = [0, duration] for
        laws zonetraj makes), as TOPPRA's ``eval``/``evald``/``evaldd`` give q, q̇, q̈.

        Between two samples q is the quintic Hermite polynomial of (q, q̇, q̈) at both ends, q̇
        and q̈ its derivatives: the samples themselves at the sample times, C² across them, exact
        for motions of degree ≤ 5 and otherwise within max|q⁽⁶⁾|·h⁶/46080 of the motion sampled
        (h the sample step; the error is q⁽⁶⁾(ξ)/720·(t − tₖ)³(t − tₖ₊₁)³). τ is linear between
        the samples' τ, or with ``robot`` its inverse dynamics at the interpolated state (what
        the samples' τ are; it follows a friction sign change inside a step, linear τ does not).

        Raises:
            InputError: ``t`` is not finite, not a float or 1-D, or outside the law's time range.
        """
        if isinstance(t, (str, bytes)):
            raise InputError(f"eval takes a time in s or a 1-D array of them, got the string {t!r}")
        times = np.asarray(t, dtype=float)
        if times.ndim > 1 or not np.all(np.isfinite(times)):
            raise InputError(f"eval takes a finite time or a 1-D array of them (s), got shape {times.shape}")
        s, start, end = np.atleast_1d(times), float(self.t[0]), float(self.t[-1])
        outside = s[(s < start) | (s > end)]
        if outside.size:
            raise InputError(f"t = {float(outside[0])!r} s is outside the law's time range [{start!r}, {end!r}] s")
        k = np.clip(np.searchsorted(self.t, s, side="right") - 1, 0, self.t.size - 2)
        h, elapsed = (self.t[k + 1] - self.t[k])[:, None], (s - self.t[k])[:, None]
        q, qd, qdd = _quintic_hermite(h, elapsed, *(a[k] for a in (self.q, self.qd, self.qdd)),
                                      *(a[k + 1] for a in (self.q, self.qd, self.qdd)))
        last = s == end  # the polynomial's end agrees to rounding only: give the sample
        q[last], qd[last], qdd[last] = self.q[-1], self.qd[-1], self.qdd[-1]
        if robot is not None:
            tau = robot.dynamics.inverse(q, qd, qdd)
        else:
            w = elapsed / h
            tau = self.tau[k] + w * (self.tau[k + 1] - self.tau[k])
            tau[last] = self.tau[-1]
        if times.ndim == 0:
            return LawState(t=float(times), q=q[0], qd=qd[0], qdd=qdd[0], tau=tau[0])
        return LawState(t=times, q=q, qd=qd, qdd=qdd, tau=tau)

    def check(self, robot: Robot, limits: Limits | None = None, zone: ZoneLike | None = None, *,
              check_jerk: bool | None = None) -> LawCheck:
        """Check the law against the arm, its limits (default: its own) and a zone
        (:func:`zonetraj.laws.checks.check_law`)."""
        return check_law(self, robot, limits, zone, check_jerk=check_jerk)

    def metadata(self) -> dict[str, Any]:
        """The JSON sidecar's content."""
        return {"format": "zonetraj-motion-law", "version": FORMAT_VERSION, "method": self.method,
                "robot": self.robot_name, "model_hash": self.model_hash, "joints": self.n,
                "joint_names": list(self.joint_names) if self.joint_names is not None else None,
                "samples": int(self.t.size),
                "dt": self.dt, "duration": self.duration_s,
                "limits": self.limits.to_dict() if self.limits is not None else None,
                "zone": self.zone, "info": self.info}

    def to_csv(self, path: str | Path) -> tuple[Path, Path]:
        """Write ``path`` (CSV) and its sidecar (same name, ``.json``), each atomically; returns both."""
        path = check_path(path)
        sidecar = path.with_suffix(".json")
        table = np.column_stack([self.t, self.q, self.qd, self.qdd, self.tau])
        lines = [_csv_line(csv_header(self.n, self.joint_names))]
        lines.extend(",".join(map(repr, row)) for row in table.tolist())
        write_atomically(path, "\n".join(lines) + "\n")
        write_atomically(sidecar, json.dumps(self.metadata(), indent=2) + "\n")
        return path, sidecar


