"""The figures of one replay, from MuJoCo's numbers: effort, energy, work, tracking, zone time."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from zonetraj.model.energy import mechanical_energy_J, positive_work_J, time_integral
from zonetraj.zones.zone import ZoneLike


def _listed(values: np.ndarray) -> list[float | None]:
    """An (n,) array for JSON: NaN (no limit to compare with) as None."""
    return [None if np.isnan(v) else float(v) for v in values]


@dataclass(frozen=True)
class ReplayMetrics:
    """Per replay; every integral by the trapezoid rule over the replay's samples.

    Attributes:
        duration_s: the replay's span, s.
        rms_effort, peak_effort: (n,) √(∫τᵢ² dt / T) and max |τᵢ|, N·m or N.
        rms_effort_fraction, peak_effort_fraction: (n,) the same over the joint's effort limit
            (NaN where the joint is unlimited).
        effort_integral: ∫ τᵀτ dt, (N·m)²·s (N² for slides, mixed for mixed arms).
        energy_J: ∫ Σ|τᵢ q̇ᵢ| dt, J (:func:`zonetraj.model.mechanical_energy_J`).
        positive_work_J: ∫ Σ max(τᵢ q̇ᵢ, 0) dt, J.
        max_tracking_error: (n,) max |q_law − q| per joint, rad or m (0 for an inverse replay,
            which imposes the law's motion).
        zone_time_fraction: the share of the time spent in the zone (None without a zone).
    """

    duration_s: float
    rms_effort: np.ndarray
    peak_effort: np.ndarray
    rms_effort_fraction: np.ndarray
    peak_effort_fraction: np.ndarray
    effort_integral: float
    energy_J: float
    positive_work_J: float
    max_tracking_error: np.ndarray
    zone_time_fraction: float | None

    @classmethod
    def of(cls, t: np.ndarray, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, effort_limits: np.ndarray,
           tracking_error: np.ndarray, zone: ZoneLike | None = None) -> ReplayMetrics:
        """The metrics of samples t (K,) s with q, qd, tau and tracking_error (K, n) (the joints'
        state, their efforts and q_law − q), effort_limits (n,) (inf: unlimited)."""
        duration = float(t[-1] - t[0])
        rms = np.sqrt(time_integral(t, tau**2) / duration)
        peak = np.abs(tau).max(axis=0)
        limits = np.where(np.isfinite(effort_limits), effort_limits, np.nan)
        inside = None if zone is None else time_integral(t, np.asarray(zone.contains(q), dtype=float)) / duration
        return cls(duration_s=duration, rms_effort=rms, peak_effort=peak, rms_effort_fraction=rms / limits,
                   peak_effort_fraction=peak / limits, effort_integral=float(time_integral(t, (tau**2).sum(axis=1))),
                   energy_J=mechanical_energy_J(t, tau, qd), positive_work_J=positive_work_J(t, tau, qd),
                   max_tracking_error=np.abs(tracking_error).max(axis=0), zone_time_fraction=inside)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: per-joint arrays as lists, NaN as null."""
        return {"duration_s": self.duration_s, "rms_effort": _listed(self.rms_effort),
                "peak_effort": _listed(self.peak_effort), "rms_effort_fraction": _listed(self.rms_effort_fraction),
                "peak_effort_fraction": _listed(self.peak_effort_fraction), "effort_integral": self.effort_integral,
                "energy_J": self.energy_J, "positive_work_J": self.positive_work_J,
                "max_tracking_error": _listed(self.max_tracking_error),
                "zone_time_fraction": self.zone_time_fraction}
