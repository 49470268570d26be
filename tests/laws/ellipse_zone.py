"""A zone of known shape for the motion-law tests: an ellipse in (q2, q3) of rpr3, with the Zone
interface's numeric methods (the real zone's shape is whatever the analysis gives, so refinement
tests need one whose boundary the test controls), and a curved path inside it."""

from __future__ import annotations

import numpy as np


class EllipseZone:
    """Inside where ((q_a − c_a)/r_a)² + ((q_b − c_b)/r_b)² ≤ 1 for joints (a, b)."""

    alpha = 0.5
    combine = "union"

    def __init__(self, joints=(1, 2), centre=(0.0, 0.0), radii=(0.3, 1.5)) -> None:
        self.joints = list(joints)
        self.centre = np.array(centre, dtype=float)
        self.radii = np.array(radii, dtype=float)
        self.fraction = float(np.pi * np.prod(self.radii) / 4 / (1.0 * 1.5 * np.pi))

    def g(self, q):
        q = np.asarray(q, dtype=float)
        u = (q[..., self.joints] - self.centre) / self.radii
        return (u ** 2).sum(axis=-1) - 1.0

    def contains(self, q):
        return self.g(q) <= 0

    def distance_outside(self, q):
        return np.maximum(self.g(q), 0.0)


_S = np.linspace(0, 1, 30)
CURVED = np.column_stack([0.5 + 2 * _S, 0.2 * np.sin(np.pi * _S), 1.0 * np.cos(np.pi * _S)])  # inside EllipseZone()
