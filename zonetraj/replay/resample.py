"""A motion law at other times than its samples: the reference a simulation step follows."""

from __future__ import annotations

import numpy as np

from zonetraj.laws.law import MotionLaw


def resample_law(law: MotionLaw, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(q, q̇, q̈, τ), each (M, n), of ``law`` at ``times`` (M,), s, clipped to the law's span.

    Between samples q and q̇ are cubic Hermite interpolants of (q, q̇) and (q̇, q̈), so they are
    C¹ and exact at the samples; q̈ and τ are linear (q̈ is the law's own piecewise data, and τ
    its feed-forward effort). At a sample time the law's own values come back.
    """
    t = np.clip(np.asarray(times, dtype=float), law.t[0], law.t[-1])
    i = np.clip(np.searchsorted(law.t, t, side="right") - 1, 0, len(law.t) - 2)
    h = (law.t[i + 1] - law.t[i])[:, None]
    s = ((t - law.t[i]) / (law.t[i + 1] - law.t[i]))[:, None]

    def hermite(values: np.ndarray, slopes: np.ndarray) -> np.ndarray:
        a, b = values[i], values[i + 1]
        da, db = slopes[i] * h, slopes[i + 1] * h
        return (a * (2 * s**3 - 3 * s**2 + 1) + da * (s**3 - 2 * s**2 + s) + b * (-2 * s**3 + 3 * s**2)
                + db * (s**3 - s**2))

    linear = lambda values: values[i] * (1 - s) + values[i + 1] * s
    return hermite(law.q, law.qd), hermite(law.qd, law.qdd), linear(law.qdd), linear(law.tau)
