"""The actuators' mechanical energy against the work of bang-bang motions, phase by phase."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.model import RPR3Parameters, mechanical_energy_J

T = 2.0  # s; every motion switches its acceleration at T/2


def bang_bang(a: float, b: float, samples: int = 2001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """t (K,) in s and q̇, q̈ (K, 2) of two joints under constant accelerations that switch at
    T/2: joint 1 speeds up from rest at ``a`` and slows down to rest; joint 2 brakes at ``b``
    from b·T/2 to rest and speeds up backwards to −b·T/2."""
    t = np.linspace(0.0, T, samples)  # odd: a sample at the switch
    first = t <= T / 2
    qd = np.column_stack([np.where(first, a * t, a * (T - t)), b * (T / 2 - t)])
    qdd = np.column_stack([np.where(first, a, -a), np.full_like(t, -b)])
    return t, qd, qdd


def test_energy_is_the_work_of_every_phase_motoring_and_braking():
    """With inertias m = (2, 5) the actuators do ½ m v² in each phase: joint 1 gives its peak
    kinetic energy and takes it back, joint 2 takes it and gives it again. The net work is
    zero (same speeds at both ends), so only motoring and braking both counted, per joint, give
    Σ 2·½ m v_peak²."""
    t, qd, qdd = bang_bang(1.5, 0.8)
    m = np.array([2.0, 5.0])
    peak = np.array([1.5, 0.8]) * T / 2
    phases = 2 * 0.5 * m * peak ** 2  # per joint: the kinetic energy gained in one phase and lost in the other
    assert mechanical_energy_J(t, m * qdd, qd) == pytest.approx(phases.sum(), rel=1e-12)


def test_energy_of_a_bang_bang_slide_move_on_rpr3(rpr3):
    """rpr3's slide q2 alone, q3 = 0, with τ from the inverse dynamics: only the slide's actuator
    works (joint 3 holds the point mass still), and it moves the rod and the point mass,
    m2 + m3, up to the peak speed and back to rest."""
    t, qd_pair, qdd_pair = bang_bang(0.8, 0.0)
    qd, qdd = np.zeros((len(t), 3)), np.zeros((len(t), 3))
    qd[:, 1], qdd[:, 1] = qd_pair[:, 0], qdd_pair[:, 0]
    q = np.zeros((len(t), 3))
    q[:, 1] = -0.4 + np.concatenate([[0.0], np.cumsum((qd[1:, 1] + qd[:-1, 1]) / 2 * np.diff(t))])
    assert q[:, 1].max() <= rpr3.bounds[1, 1]  # the move stays in the slide's range
    tau = rpr3.dynamics.inverse(q, qd, qdd)
    p = RPR3Parameters()
    moved = p.m2 + p.m3
    assert np.allclose(tau[:, 1], moved * qdd[:, 1], rtol=1e-9)
    assert mechanical_energy_J(t, tau, qd) == pytest.approx(moved * (0.8 * T / 2) ** 2, rel=1e-9)
