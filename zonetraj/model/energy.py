"""The actuators' mechanical energy of a sampled motion."""

from __future__ import annotations

import numpy as np


def mechanical_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ |τᵢ q̇ᵢ| dt by the trapezoid rule over samples t (K,) in s, tau (K, n) in N·m or N
    and qd (K, n) in rad/s or m/s: the work the actuators do, motoring and braking alike (no
    regeneration), in J."""
    power = np.abs(np.asarray(tau) * np.asarray(qd)).sum(axis=1)
    return float(np.sum((power[1:] + power[:-1]) * np.diff(t)) / 2)
