"""Replay metrics against closed forms: a motion at constant efforts and speeds."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.replay import ReplayMetrics


class FirstHalf:
    """A zone holding the samples of the first half of the motion (by their q1)."""

    def contains(self, q):
        return q[:, 0] <= 0.5


def test_constant_efforts_and_speeds_give_the_closed_forms():
    T, N = 2.0, 40
    t = np.linspace(0.0, T, N + 1)
    tau, qd = np.array([2.0, -1.0, 0.5]), np.array([1.0, 1.0, -2.0])  # powers 2, −1, −1 W
    q = np.column_stack([t / T, t, -2 * t])
    error = np.outer(np.cos(np.pi * t / T), [0.0, 1e-3, -2e-3])  # |cos| = 1 at both ends
    limits = np.array([4.0, np.inf, 1.0])
    metrics = ReplayMetrics.of(t, q, np.tile(qd, (N + 1, 1)), np.tile(tau, (N + 1, 1)), limits, error, FirstHalf())
    assert metrics.duration_s == T
    np.testing.assert_allclose(metrics.rms_effort, np.abs(tau), rtol=1e-14)
    np.testing.assert_array_equal(metrics.peak_effort, np.abs(tau))
    np.testing.assert_allclose(metrics.peak_effort_fraction, [0.5, np.nan, 0.5], rtol=1e-14)
    assert metrics.effort_integral == pytest.approx((4 + 1 + 0.25) * T, rel=1e-14)
    assert metrics.energy_J == pytest.approx((2 + 1 + 1) * T, rel=1e-14)
    assert metrics.positive_work_J == pytest.approx(2 * T, rel=1e-14)
    np.testing.assert_allclose(metrics.max_tracking_error, [0.0, 1e-3, 2e-3], rtol=1e-12)
    # samples k ≤ N/2 inside: the trapezoid gives half the time and half of the step out
    assert metrics.zone_time_fraction == pytest.approx(0.5 + 1 / (2 * N), rel=1e-14)
    assert metrics.to_dict()["peak_effort_fraction"] == [0.5, None, 0.5]
