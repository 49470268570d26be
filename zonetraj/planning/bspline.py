"""The planner's B-spline motion: q(t) a clamped B-spline of degree p in normalized time.

With u = t/T ∈ [0, 1], K control points c_k (n,) and the clamped uniform knot vector
(p+1 zeros, K−p−1 uniform interior knots, p+1 ones),

    q(t) = Σ_k B_k(u) c_k,    q̇(t) = Σ_k B'_k(u) c_k / T,    q̈(t) = Σ_k B''_k(u) c_k / T².

The motion starts at c_0 and ends at c_{K−1}; it is at rest at both ends exactly when
c_0 = c_1 and c_{K−2} = c_{K−1}. A spline of degree p is C^{p−1}: for p ≥ 3, q̈ and hence τ are
continuous. q̇ and q̈ are B-splines themselves, whose control points are linear in the c_k
(:func:`derivative_matrix`); a B-spline lies in the convex hull of its control points, so
bounds on those hold over the whole motion, not only at sample points. The K − p knot spans
are the motion's intervals; the NLP's check points are the span ends and midpoints
(CHECKS_PER_SPAN = 2 steps a span), which make composite Simpson's rule span by span.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CHECKS_PER_SPAN = 2  # quadrature steps per knot span: Simpson's rule on each span


def clamped_knots(control_points: int, degree: int) -> np.ndarray:
    """The clamped uniform knot vector on [0, 1], (K + p + 1,)."""
    inner = np.linspace(0.0, 1.0, control_points - degree + 1)[1:-1]
    return np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])


def basis_matrix(knots: np.ndarray, degree: int, u: np.ndarray, derivative: int = 0) -> np.ndarray:
    """(len(u), K) values of the ``derivative``-th u-derivative of every basis function at u."""
    count = len(knots) - degree - 1
    from scipy.interpolate import BSpline  # here: scipy.interpolate takes ~0.7 s to import

    return BSpline(knots, np.eye(count), degree)(np.asarray(u, dtype=float), derivative)


def derivative_matrix(knots: np.ndarray, degree: int) -> np.ndarray:
    """(K−1, K) D with D c the control points of the u-derivative of the spline with control
    points c, a spline of degree p−1 on ``knots[1:-1]``."""
    count = len(knots) - degree - 1
    matrix = np.zeros((count - 1, count))
    for i in range(count - 1):
        slope = degree / (knots[i + degree + 1] - knots[i + 1])
        matrix[i, i], matrix[i, i + 1] = -slope, slope
    return matrix


def span_of(knots: np.ndarray, degree: int, u: np.ndarray) -> np.ndarray:
    """(len(u),) the index s of the knot span of each u (knots[s] ≤ u < knots[s+1], the last
    span closed); the basis functions nonzero there are those of the control points s−p … s."""
    count = len(knots) - degree - 1
    return np.clip(np.searchsorted(knots, u, side="right") - 1, degree, count - 1)


@dataclass(frozen=True)
class BSplineMotion:
    """A motion of duration ``duration_s`` (s): control points (K, n) in rad or m, degree p."""

    duration_s: float
    degree: int
    control_points: np.ndarray

    @property
    def knots(self) -> np.ndarray:
        return clamped_knots(len(self.control_points), self.degree)

    @property
    def intervals(self) -> int:
        """The number of knot spans, K − p."""
        return len(self.control_points) - self.degree

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t (M,), q, q̇, q̈ (M, n)) at times t (M,) in s, clipped to [0, duration_s]."""
        from scipy.interpolate import BSpline  # here: scipy.interpolate takes ~0.7 s to import

        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration_s)
        spline = BSpline(self.knots, self.control_points, self.degree)
        u = t / self.duration_s
        return t, spline(u), spline(u, 1) / self.duration_s, spline(u, 2) / self.duration_s**2

    def sample(self, per_interval: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t, q, q̇, q̈) at ``per_interval`` uniform samples per knot span plus the end
        (intervals · per_interval + 1 samples)."""
        return self.evaluate(np.linspace(0.0, self.duration_s, self.intervals * per_interval + 1))

    def law_fractions(self) -> np.ndarray:
        """(2(K−p)+1,) time fractions of the NLP's own points: the check points."""
        return np.linspace(0.0, 1.0, CHECKS_PER_SPAN * self.intervals + 1)

    def quadrature(self) -> tuple[np.ndarray, np.ndarray]:
        """(fractions, weights) of the NLP's integral: ∫₀ᵀ f dt ≈ T Σ wⱼ f(fⱼ T) over the check
        points (composite Simpson, two steps a knot span)."""
        steps = CHECKS_PER_SPAN * self.intervals
        weights = np.full(steps + 1, 2.0)
        weights[1::2] = 4.0
        weights[[0, -1]] = 1.0
        return self.law_fractions(), weights / (3 * steps)

    def continuity(self) -> float:
        """0: a B-spline of degree p is C^{p−1} by construction."""
        return 0.0

    def to_dict(self) -> dict:
        return {"representation": "bspline", "degree": self.degree, "knots": self.knots.tolist(),
                "control_points": self.control_points.tolist()}

    @classmethod
    def fit(cls, t: np.ndarray, q: np.ndarray, duration_s: float, control_points: int,
            degree: int) -> BSplineMotion:
        """The least-squares fit to samples q (M, n) at times t (M,) in [0, duration_s] with the
        ends fixed at rest on q[0] and q[-1] (c_0 = c_1 = q[0], c_{K−2} = c_{K−1} = q[-1])."""
        knots = clamped_knots(control_points, degree)
        basis = basis_matrix(knots, degree, np.asarray(t, dtype=float) / duration_s)
        start, goal = q[0], q[-1]
        fixed = basis[:, :2].sum(axis=1)[:, None] * start + basis[:, -2:].sum(axis=1)[:, None] * goal
        inner, *_ = np.linalg.lstsq(basis[:, 2:-2], q - fixed, rcond=None)
        return cls(duration_s, degree, np.vstack([start, start, inner, goal, goal]))
