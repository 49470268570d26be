"""The planner's Hermite–Simpson motion: q̈ piecewise quadratic, q̇ and q its exact integrals.

On each interval [t_k, t_k + h] the acceleration is the quadratic through its values at the
left knot, the midpoint and the right knot (q̈_k, q̈_m,k, q̈_{k+1}); q̇ and q are its exact first
and second integrals from (q_k, q̇_k). Knots share their q̈, and the NLP makes q and q̇ meet at
every knot, so the motion is C² (q̈, hence τ, continuous) and every sample of it — the NLP's
collocation points or a dense check between them — is the same exact function.

With s = (t − t_k)/h ∈ [0, 1] and the interval's data d = [q_k, h q̇_k, h² q̈_k, h² q̈_m,k,
h² q̈_{k+1}], the r-th time derivative is q⁽ʳ⁾(t) = h⁻ʳ · basis(s, r) · d.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import Any

import numpy as np
from numpy.polynomial import Polynomial

# Lagrange quadratics through s = 0, ½, 1, integrated twice from 0: the q-weights of h²q̈ values.
_LAGRANGE = (Polynomial([1, -3, 2]), Polynomial([0, 4, -4]), Polynomial([0, -1, 2]))
_POSITION_BASIS = (Polynomial([1]), Polynomial([0, 1]), *(p.integ(2) for p in _LAGRANGE))


def basis(s: np.ndarray | float, derivative: int = 0) -> np.ndarray:
    """Weights of the five interval data for the ``derivative``-th s-derivative of q at fractions s.

    Returns shape (len(s), 5) for an array s, (5,) for a scalar.
    """
    weights = np.stack([np.broadcast_to(p.deriv(derivative)(np.asarray(s, dtype=float)), np.shape(s))
                        for p in _POSITION_BASIS], axis=-1)
    return weights.astype(float)


def basis_polynomials(derivative: int = 0) -> list[np.ndarray]:
    """Power-series coefficients in s of the five weights of :func:`basis` (one array each),
    for evaluating them at a symbolic s."""
    return [p.deriv(derivative).coef for p in _POSITION_BASIS]


def bernstein(derivative: int) -> np.ndarray:
    """(d+1, 5) weights giving the Bernstein coefficients of h^r·q⁽ʳ⁾ on an interval from its data.

    q⁽ʳ⁾ is a polynomial of degree d = 4 − r in s, and on [0, 1] it lies between the smallest and
    largest of its Bernstein coefficients; bounding them (linear in the data) bounds the whole
    interval, not only the collocation points.
    """
    degree = 4 - derivative
    monomials = np.zeros((degree + 1, 5))
    for column, p in enumerate(_POSITION_BASIS):
        c = p.deriv(derivative).coef
        monomials[:len(c), column] = c
    to_bernstein = np.array([[comb(i, j) / comb(degree, j) if j <= i else 0.0 for j in range(degree + 1)]
                             for i in range(degree + 1)])
    return to_bernstein @ monomials


def collocation_fractions(intervals: int) -> np.ndarray:
    """(2N+1,) time fractions t/T of the collocation points, ordered [knots 0…N, midpoints 0…N−1]."""
    return np.concatenate([np.arange(intervals + 1), np.arange(intervals) + 0.5]) / intervals


def check_fractions(intervals: int) -> np.ndarray:
    """(4N+1,) time fractions of the check points: the collocation points, then the quarter
    points (s = ¼ of every interval, then s = ¾ of every interval)."""
    quarter = np.arange(intervals)
    return np.concatenate([collocation_fractions(intervals), (quarter + 0.25) / intervals,
                           (quarter + 0.75) / intervals])


def check_weights(intervals: int) -> np.ndarray:
    """(4N+1,) composite Simpson weights, step h/4, of the check points: ∫₀ᵀ f dt ≈
    (h/12)·Σ wⱼ f(tⱼ) with h = T/N."""
    knots = np.full(intervals + 1, 2.0)
    knots[[0, -1]] = 1.0
    return np.concatenate([knots, np.full(intervals, 2.0), np.full(2 * intervals, 4.0)])


def interval_data(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, qdd_mid: np.ndarray, h: float) -> np.ndarray:
    """The data of every interval, (N, 5, n), from knot arrays (N+1, n) and midpoint q̈ (N, n)."""
    return np.stack([q[:-1], h * qd[:-1], h**2 * qdd[:-1], h**2 * qdd_mid, h**2 * qdd[1:]], axis=1)


def evaluate(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, qdd_mid: np.ndarray, duration: float,
             t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, q, q̇, q̈) of the motion with uniform knots over [0, duration] s at times t (K,).

    Knot arrays are (N+1, n), ``qdd_mid`` (N, n); returns t (K,) and the rest (K, n). Times
    outside [0, duration] are clipped to it. Each interval is integrated from its left knot.
    """
    n_intervals = len(q) - 1
    h = duration / n_intervals
    t = np.clip(np.asarray(t, dtype=float), 0.0, duration)
    k = np.minimum((t / h).astype(int), n_intervals - 1)
    s = t / h - k
    data = interval_data(q, qd, qdd, qdd_mid, h)[k]  # (K, 5, n)
    values = [np.einsum("kd,kdn->kn", basis(s, r), data) / h**r for r in range(3)]
    return (t, *values)


def sample(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, qdd_mid: np.ndarray, duration: float,
           per_interval: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`evaluate` at ``per_interval`` uniform samples per interval plus the final knot
    (K = N·per_interval + 1)."""
    times = np.linspace(0.0, duration, (len(q) - 1) * per_interval + 1)
    return evaluate(q, qd, qdd, qdd_mid, duration, times)


@dataclass(frozen=True)
class Knots:
    """A Hermite–Simpson motion by its knot values: uniform knots over [0, duration_s] s;
    q/qd/qdd (N+1, n) at the knots, qdd_mid (N, n) at the interval midpoints."""

    duration_s: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qdd_mid: np.ndarray

    @property
    def intervals(self) -> int:
        return len(self.q) - 1

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t (K,), q, q̇, q̈ (K, n)) at times t (K,) in s."""
        return evaluate(self.q, self.qd, self.qdd, self.qdd_mid, self.duration_s, t)

    def sample(self, per_interval: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t, q, q̇, q̈) at ``per_interval`` uniform samples per interval plus the final knot."""
        return sample(self.q, self.qd, self.qdd, self.qdd_mid, self.duration_s, per_interval)

    def law_fractions(self) -> np.ndarray:
        """(2N+1,) time fractions of the NLP's own points, the collocation points."""
        return collocation_fractions(self.intervals)

    def quadrature(self) -> tuple[np.ndarray, np.ndarray]:
        """(fractions, weights) of the NLP's integral: ∫₀ᵀ f dt ≈ T Σ wⱼ f(fⱼ T) over the 4N+1
        check points (composite Simpson, step h/4)."""
        return check_fractions(self.intervals), check_weights(self.intervals) / (12 * self.intervals)

    def continuity(self) -> float:
        """Largest mismatch of q (rad or m) or q̇ (rad/s or m/s) between each interval's end and the next knot."""
        h = self.duration_s / self.intervals
        data = interval_data(self.q, self.qd, self.qdd, self.qdd_mid, h)
        ends = [np.einsum("d,kdn->kn", basis(1.0, r), data) / h**r for r in range(2)]
        return float(max(np.abs(ends[0] - self.q[1:]).max(), np.abs(ends[1] - self.qd[1:]).max()))

    def to_dict(self) -> dict:
        return {"representation": "hermite_simpson", "q": self.q.tolist(), "qd": self.qd.tolist(),
                "qdd": self.qdd.tolist(), "qdd_mid": self.qdd_mid.tolist()}

    @classmethod
    def resampled(cls, motion: Any, intervals: int, duration_s: float | None = None) -> Knots:
        """``motion`` (any with ``duration_s`` and ``evaluate``) at ``intervals`` uniform
        intervals, stretched in time to ``duration_s`` if given."""
        T = duration_s or motion.duration_s
        if isinstance(motion, Knots) and motion.intervals == intervals and motion.duration_s == T:
            return motion
        _, q, qd, qdd = motion.evaluate(np.linspace(0, motion.duration_s, 2 * intervals + 1))
        ratio = motion.duration_s / T
        return cls(duration_s=T, q=q[::2], qd=qd[::2] * ratio, qdd=qdd[::2] * ratio**2,
                   qdd_mid=qdd[1::2] * ratio**2)
