"""MotionLaw: a motion law sampled at a fixed period, and its CSV + JSON form.

A law is what a controller runs: at t_k = k·dt the joint positions q, velocities q̇,
accelerations q̈ and the efforts τ that produce them (from the arm's inverse dynamics). It is
written as ``law.csv`` (header ``t,q1..qn,qd1..qdn,qdd1..qddn,tau1..taun``, one row per sample,
every number in shortest round-trip form so reading it back gives the same floats) with a JSON
sidecar ``law.json`` (model hash, limits, method, zone parameters, duration);
:func:`zonetraj.laws.files.load_law` reads them back, and :mod:`zonetraj.laws.checks` holds its
checks.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from zonetraj._core.files import write_atomically
from zonetraj.errors import InputError
from zonetraj.laws.checks import LawCheck, check_law
from zonetraj.model.energy import mechanical_energy_J
from zonetraj.model.limits import Limits
from zonetraj.model.robot import Robot
from zonetraj.zones.zone import ZoneLike

FORMAT_VERSION = 1


def zone_parameters(zone: ZoneLike | None) -> dict[str, Any] | None:
    """The zone's defining parameters for the JSON sidecar (None: no zone)."""
    if zone is None:
        return None
    params = {"alpha": float(zone.alpha), "combine": str(zone.combine), "joints": [int(j) for j in zone.joints]}
    if hasattr(zone, "fraction"):
        params["fraction"] = float(zone.fraction)
    return params


def check_sample_period(dt: float) -> None:
    """Raise InputError unless the sample period ``dt`` (s) is in (0, 0.1]."""
    if not (np.isfinite(dt) and 0 < dt <= 0.1):
        raise InputError(f"sample period dt = {dt} s must be in (0, 0.1] (controllers run at 1–10 ms)")


def csv_header(n: int) -> list[str]:
    """``t, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun``."""
    return ["t"] + [f"{name}{i}" for name in ("q", "qd", "qdd", "tau") for i in range(1, n + 1)]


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

    def check(self, robot: Robot, limits: Limits | None = None, zone: ZoneLike | None = None, *,
              check_jerk: bool | None = None) -> LawCheck:
        """Check the law against the arm, its limits (default: its own) and a zone
        (:func:`zonetraj.laws.checks.check_law`)."""
        return check_law(self, robot, limits, zone, check_jerk=check_jerk)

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


