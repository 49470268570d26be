"""The actuators' mechanical energy and work of a sampled motion, by the trapezoid rule."""

from __future__ import annotations

import numpy as np


def time_integral(t: np.ndarray, values: np.ndarray) -> float | np.ndarray:
    """∫ values dt by the trapezoid rule over samples t (K,) in s: values (K,) → float, (K, m) → (m,)."""
    values = np.asarray(values, dtype=float)
    steps = np.diff(np.asarray(t, dtype=float)).reshape(-1, *([1] * (values.ndim - 1)))
    total = np.sum((values[1:] + values[:-1]) * steps, axis=0) / 2
    return float(total) if values.ndim == 1 else total


def mechanical_energy_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ |τᵢ q̇ᵢ| dt by the trapezoid rule over samples t (K,) in s, tau (K, n) in N·m or N
    and qd (K, n) in rad/s or m/s: the work the actuators do, motoring and braking alike (no
    regeneration), in J."""
    return float(time_integral(t, np.abs(np.asarray(tau) * np.asarray(qd)).sum(axis=1)))


def positive_work_J(t: np.ndarray, tau: np.ndarray, qd: np.ndarray) -> float:
    """∫ Σᵢ max(τᵢ q̇ᵢ, 0) dt (shapes and units as :func:`mechanical_energy_J`): the work the
    actuators put in while motoring, in J (braking taken as free)."""
    return float(time_integral(t, np.maximum(np.asarray(tau) * np.asarray(qd), 0).sum(axis=1)))
