"""A motion's samples at a controller's period: shared by the planner, which checks its plans
at the speed their law will play them, and the laws, which sample them."""

from __future__ import annotations

import math

import numpy as np


def sample_times(duration: float, dt: float) -> tuple[np.ndarray, float]:
    """Sample times t = k·dt (M,) covering ``duration`` (s) rounded up to whole periods, and the
    factor λ = duration / t[-1] ≤ 1 by which a law must be slowed to end on the last sample:
    its own time is λ·t, q̇ scales by λ and q̈ by λ² — which keeps velocity and acceleration
    limits and moves efforts towards the static ones (between the moving and the resting τ
    without damping; the resting τ, gravity's, may be the larger)."""
    periods = max(1, math.ceil(duration / dt - 1e-9))
    return np.arange(periods + 1) * dt, duration / (periods * dt)
