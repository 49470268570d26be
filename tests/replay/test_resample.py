"""The law between its samples: exact at the samples, and exact for a cubic motion."""

from __future__ import annotations

import numpy as np

from zonetraj.laws import MotionLaw
from zonetraj.replay import resample_law


def test_a_cubic_motion_is_resampled_exactly_and_samples_come_back(rpr3):
    """q cubic in t: Hermite of (q, q̇) gives q exactly, of (q̇, q̈) gives the quadratic q̇ exactly,
    and the linear q̈ is linear; outside the law's span its end values hold."""
    coefficients = np.array([[0.3, -0.1, 0.2], [1.0, 0.5, -0.4], [-0.6, 0.2, 0.9], [0.25, -0.05, 0.1]])
    motion = lambda t: tuple(sum(c * d * t[:, None] ** (k - order) for k, (c, d) in
                                 enumerate(zip(coefficients, derivative)) if k >= order)
                             for order, derivative in enumerate([[1, 1, 1, 1], [0, 1, 2, 3], [0, 0, 2, 6]]))
    t = np.linspace(0.0, 1.2, 13)
    law = MotionLaw.from_samples(rpr3, (t, *motion(t)), method="test")
    times = np.linspace(-0.1, 1.3, 301)
    q, qd, qdd, _ = resample_law(law, times)
    expected = motion(np.clip(times, 0.0, 1.2))
    for got, want in zip((q, qd, qdd), expected):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    at_samples = resample_law(law, t)
    for got, want in zip(at_samples, (law.q, law.qd, law.qdd, law.tau)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13)
