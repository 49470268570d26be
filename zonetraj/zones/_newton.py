"""Newton's method on a box, for many starting points at once.

``evaluate(x)`` maps x of shape (N, d) to (f (N,), gradient (N, d), Hessian (N, d, d)). Every
function here runs all N starts together (one batch evaluation per iteration).

- :func:`stationary_points` is the paper's iteration H Δx = −∇f, x ← x + Δx, with safeguards:
  each step is shortened (direction kept) to a fraction of the box, a start that leaves the box is stopped (its
  stationary point, if any, lies outside; boundary extrema are found by :func:`box_extremum`), a
  singular Hessian falls back to the least-squares step (a start whose least-squares step
  vanishes while the gradient does not is STALLED: f has no stationary point it can reach), and
  a start that has not converged after ``max_iterations`` is reported as such.
- :func:`box_extremum` minimizes (or maximizes) f over the box by projected Newton: the joints at
  a bound whose gradient points outwards are held there (the face, edge or corner of the box is
  the restricted problem being solved) and the others take a Newton step with the Hessian's
  eigenvalues made positive, then a backtracking projected line search.
- :func:`classify` names a stationary point from its Hessian's eigenvalues.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]

CONVERGED, LEFT_BOX, NOT_CONVERGED = "converged", "left the box", "did not converge"
STALLED = "stalled: singular Hessian, nonzero gradient"  # no stationary point along the reachable directions
MINIMUM, MAXIMUM, SADDLE, DEGENERATE = "minimum", "maximum", "saddle", "degenerate"

# Steps are shortened to this fraction of each joint's range (the paper's iteration has no step
# control; far from a stationary point a full Newton step can jump across the workspace).
_MAX_STEP_FRACTION = 0.25
# A projected-Newton start whose line search fails with its projected gradient below this
# (relative, scaled) is at its extremum up to rounding.
_STALL_TOLERANCE = 1e-7
# Eigenvalues within this fraction of the largest |eigenvalue| count as zero.
_EIGEN_TOLERANCE = 1e-7


@dataclass
class NewtonRun:
    """Outcome per start: ``x`` (N, d) final iterates, ``status`` (N,) one of CONVERGED,
    LEFT_BOX, STALLED, NOT_CONVERGED, ``iterations`` (N,), and with ``record=True`` the iterates
    ``history`` (iterations + 1, N, d) (NaN after a start stopped)."""

    x: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    history: np.ndarray | None = None

    @property
    def converged(self) -> np.ndarray:
        return self.status == CONVERGED


def _scaled_gradient_norm(grad: np.ndarray, width: np.ndarray) -> np.ndarray:
    """max_i |∂f/∂x_i|·width_i: the change of f a gradient implies across the box."""
    return np.abs(grad * width).max(axis=-1)


def _newton_step(grad: np.ndarray, hess: np.ndarray) -> np.ndarray:
    """Δx with H Δx = −∇f; least-squares (pseudo-inverse) where H is singular."""
    step = np.empty_like(grad)
    cond = np.linalg.cond(hess)
    regular = np.isfinite(cond) & (cond < 1e12)
    if regular.any():
        step[regular] = np.linalg.solve(hess[regular], -grad[regular][..., None])[..., 0]
    for i in np.flatnonzero(~regular):
        step[i] = np.linalg.lstsq(hess[i], -grad[i], rcond=1e-12)[0]
    return step


def _limit(step: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Steps (N, d) shortened as a whole (direction kept) to at most _MAX_STEP_FRACTION·width."""
    ratio = (np.abs(step) / (_MAX_STEP_FRACTION * width)).max(axis=1)
    return step / np.maximum(ratio, 1.0)[:, None]


def stationary_points(evaluate: Evaluate, starts: np.ndarray, lower: np.ndarray, upper: np.ndarray, *,
                      scale: float, tolerance: float = 1e-11, max_iterations: int = 60,
                      record: bool = False) -> NewtonRun:
    """Points with ∇f = 0 inside the box [lower, upper] (each (d,)), from starts (N, d).

    Converged when the scaled gradient (see :func:`_scaled_gradient_norm`) is ≤ tolerance·scale
    and the last step is ≤ tolerance·width; ``scale`` is a typical |f| (its units).
    """
    x = np.array(starts, dtype=float)
    width = upper - lower
    count = len(x)
    status = np.full(count, NOT_CONVERGED, dtype=object)
    iterations = np.zeros(count, dtype=int)
    active = np.ones(count, dtype=bool)
    history = [x.copy()] if record else None
    for _ in range(max_iterations):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        _, grad, hess = evaluate(x[idx])
        step = _limit(_newton_step(grad, hess), width)
        small_gradient = _scaled_gradient_norm(grad, width) <= tolerance * scale
        small_step = (np.abs(step) <= tolerance * width).all(axis=1)
        done = small_gradient & small_step
        status[idx[done]] = CONVERGED
        stalled = small_step & ~small_gradient
        status[idx[stalled]] = STALLED
        done |= stalled
        moving = idx[~done]
        x[moving] += step[~done]
        iterations[moving] += 1
        left = moving[((x[moving] < lower - 1e-9 * width) | (x[moving] > upper + 1e-9 * width)).any(axis=1)]
        status[left] = LEFT_BOX
        active[idx[done]] = False
        active[left] = False
        if history is not None:  # recording
            snapshot = np.full_like(x, np.nan)
            snapshot[moving] = x[moving]
            history.append(snapshot)
    return NewtonRun(x, status, iterations, np.array(history) if record else None)


def box_extremum(evaluate: Evaluate, starts: np.ndarray, lower: np.ndarray, upper: np.ndarray, *,
                 maximize: bool, scale: float, tolerance: float = 1e-11, max_iterations: int = 100) -> NewtonRun:
    """Local minima (or maxima) of f over the box from starts (N, d), by projected Newton.

    Converged when the projected gradient is ≤ tolerance·scale (scaled as in
    :func:`stationary_points`); the result lies in the box, possibly on a face, edge or corner.
    """
    sign = -1.0 if maximize else 1.0
    x = np.clip(np.array(starts, dtype=float), lower, upper)
    width = upper - lower
    count, d = x.shape
    status = np.full(count, NOT_CONVERGED, dtype=object)
    iterations = np.zeros(count, dtype=int)
    active = np.ones(count, dtype=bool)
    f, grad, hess = (sign * v for v in evaluate(x))
    for _ in range(max_iterations):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        xi, gi, hi = x[idx], grad[idx], hess[idx]
        held = _held(xi, gi, lower, upper)
        projected = np.where(held, 0.0, gi)
        done = _scaled_gradient_norm(projected, width) <= tolerance * scale
        status[idx[done]] = CONVERGED
        active[idx[done]] = False
        idx, xi, gi, hi, held = idx[~done], xi[~done], gi[~done], hi[~done], held[~done]
        residual = _scaled_gradient_norm(projected[~done], width)
        if idx.size == 0:
            break
        # Newton direction on the free joints with |eigenvalues| (floored): a descent direction.
        free = (~held).astype(float)
        reduced = hi * free[:, :, None] * free[:, None, :] + np.eye(d) * held[:, :, None]
        values, vectors = np.linalg.eigh(reduced)
        floor = np.maximum(np.abs(values).max(axis=1, keepdims=True) * 1e-8, 1e-300)
        values = np.maximum(np.abs(values), floor)
        direction = -np.einsum("nij,nj,nkj,nk->ni", vectors, 1.0 / values, vectors, gi * free)
        direction = _limit(direction, width)
        accepted = np.zeros(idx.size, dtype=bool)
        t = 1.0
        for _ in range(40):
            trial_idx = np.flatnonzero(~accepted)
            if trial_idx.size == 0:
                break
            trial = np.clip(xi[trial_idx] + t * direction[trial_idx], lower, upper)
            ft, gt, ht = (sign * v for v in evaluate(trial))
            decrease = np.einsum("ni,ni->n", gi[trial_idx], trial - xi[trial_idx])
            ok = ft <= f[idx[trial_idx]] + 1e-4 * decrease + 1e-15 * scale
            take = trial_idx[ok]
            accepted[take] = True
            x[idx[take]], f[idx[take]], grad[idx[take]], hess[idx[take]] = trial[ok], ft[ok], gt[ok], ht[ok]
            t *= 0.5
        iterations[idx] += 1
        # A failed line search means rounding dominates: converged if the gradient is nearly
        # zero there, otherwise reported as not converged.
        stuck = ~accepted
        status[idx[stuck]] = np.where(residual[stuck] <= _STALL_TOLERANCE * scale, CONVERGED, NOT_CONVERGED)
        active[idx[stuck]] = False
    # Out of iterations: Newton converges only linearly onto a degenerate extremum (a ridge, as the
    # Kinova's k18 maxima, whose projected gradient stalls near 3e-11 of the scale); at the
    # extremum up to rounding by the same test as a failed line search.
    idx = np.flatnonzero(active)
    residual = _scaled_gradient_norm(np.where(_held(x[idx], grad[idx], lower, upper), 0.0, grad[idx]), width)
    status[idx] = np.where(residual <= _STALL_TOLERANCE * scale, CONVERGED, NOT_CONVERGED)
    return NewtonRun(x, status, iterations)


def _held(x: np.ndarray, grad: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """(N, d) True where x sits on a bound that the (sign-adjusted) gradient pushes against."""
    tight = 1e-12 * (upper - lower)
    return ((x <= lower + tight) & (grad > 0)) | ((x >= upper - tight) & (grad < 0))


def classify(eigenvalues: np.ndarray) -> str:
    """MINIMUM (all eigenvalues > 0), MAXIMUM (all < 0), SADDLE (both signs) or DEGENERATE
    (a zero eigenvalue, relative to the largest |eigenvalue|, and no sign change)."""
    eigenvalues = np.asarray(eigenvalues, dtype=float)
    if eigenvalues.size == 0:
        return DEGENERATE
    tol = _EIGEN_TOLERANCE * max(np.abs(eigenvalues).max(), 1e-300)
    positive, negative = (eigenvalues > tol).sum(), (eigenvalues < -tol).sum()
    if positive and negative:
        return SADDLE
    if positive == eigenvalues.size:
        return MINIMUM
    if negative == eigenvalues.size:
        return MAXIMUM
    return DEGENERATE
