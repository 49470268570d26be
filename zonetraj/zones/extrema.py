"""Extrema of one element over the workspace box, and the extrema of its modulus.

Only the joints the element depends on are searched (the others do not change it): the
reported points carry NaN for those joints, which makes an extremal set that is a line or a
plane in joint space (m23's maximum along the whole line q3 = −π/2, say) explicit. The search:

1. starts on a coarse grid over the element's joints (d ≤ 3) or a scrambled Sobol sample
   (d ≥ 4, where a grid does not fit);
2. the stationary points inside the box by the paper's Newton iteration from those starts,
   classified by their Hessian's eigenvalues;
3. the minimum and the maximum over the box by projected Newton from the best starts, which
   solves the restricted problem on whichever face, edge or corner the extremum lies;
4. the moduli max|e|, min|e| by the paper's rule (:func:`moduli`); where e changes sign,
   min|e| = 0 is attained on the zero level set, which is sampled by bisection between starts
   of opposite sign.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from zonetraj.errors import SolverError
from zonetraj.zones._newton import NOT_CONVERGED, box_extremum, classify, stationary_points

ElementEvaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]

_GRID_STARTS = {1: 41, 2: 15, 3: 7}  # starts per axis on the coarse grid, by dimension
_SOBOL_STARTS_LOG2 = 8  # 256 starts for d ≥ 4
_BOX_STARTS = 32  # projected-Newton starts per sense (min, max) beyond d = 2
_SAME_POINT = 1e-6  # points closer than this (in box-normalized coordinates) are one point
_SAME_VALUE = 1e-9  # values within this fraction of the element's scale are equal
_MAX_SET_POINTS = 24  # sample points kept per extremal set
_MAX_STATIONARY = 48  # stationary points kept per element (a degenerate curve of them is sampled)
_SEED = 20140101


@dataclass
class StationaryPoint:
    """∇e = 0 inside the box: ``q`` (n,) with NaN for the joints e does not depend on, ``value``,
    ``kind`` (minimum, maximum, saddle, degenerate) and the Hessian's ``hessian_eigenvalues``
    over the joints e depends on (ascending)."""

    q: np.ndarray
    value: float
    kind: str
    hessian_eigenvalues: np.ndarray


@dataclass
class ElementExtrema:
    """The extrema of e and |e| over the box. Point arrays are (k, n) with NaN for the joints e
    does not depend on; ``abs_min_on_zero_set`` is True when min|e| = 0 on a level set (e changes
    sign), whose samples are then ``abs_argmin_points``. ``failed_starts`` counts Newton starts
    that did not converge (their results are not used)."""

    min: float
    max: float
    abs_min: float
    abs_max: float
    argmin_points: np.ndarray
    argmax_points: np.ndarray
    abs_argmin_points: np.ndarray
    abs_argmax_points: np.ndarray
    abs_min_on_zero_set: bool
    stationary_points: list[StationaryPoint]
    failed_starts: int

    @property
    def argmin(self) -> np.ndarray:
        """(n,) one configuration where the minimum is attained (NaN: any value)."""
        return self.argmin_points[0]

    @property
    def argmax(self) -> np.ndarray:
        """(n,) one configuration where the maximum is attained (NaN: any value)."""
        return self.argmax_points[0]


def constant_extrema(value: float, n: int) -> ElementExtrema:
    """The extrema of an element that is ``value`` everywhere: attained at any configuration."""
    anywhere = np.full((1, n), np.nan)
    low, high = moduli(value, value)
    return ElementExtrema(value, value, low, high, anywhere, anywhere, anywhere, anywhere, False, [], 0)


def moduli(u_min: float, u_max: float) -> tuple[float, float]:
    """(min|e|, max|e|) from min e and max e over a connected box: the paper's rule, with its
    garbled third case corrected (method.md §2)."""
    if u_min >= 0:
        return u_min, u_max
    if u_max <= 0:
        return -u_max, -u_min
    return 0.0, max(u_max, -u_min)


def _starts(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    d = lower.size
    if d in _GRID_STARTS:
        axes = [np.linspace(lo, hi, _GRID_STARTS[d]) for lo, hi in zip(lower, upper)]
        return np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
    return lower + sobol(d, _SOBOL_STARTS_LOG2) * (upper - lower)


@functools.cache  # every element with d joints starts from the same points
def sobol(d: int, log2_count: int) -> np.ndarray:
    """(2**log2_count, d) scrambled Sobol points in the unit cube, fixed seed (deterministic;
    read-only: the same array is returned to every caller)."""
    from scipy.stats import qmc  # imported here: scipy.stats takes 0.5 s to import, short arms never need it

    points = qmc.Sobol(d, scramble=True, seed=_SEED).random_base2(log2_count)
    points.flags.writeable = False
    return points


def _distinct(points: np.ndarray, lower: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Indices of points that are not within _SAME_POINT of an earlier kept one (normalized)."""
    unit = (points - lower) / width
    # Close points are neighbours in the order of the first coordinate: compare each kept point
    # only with its window there (twice as wide, so rounding at its edges loses no neighbour).
    order = np.argsort(unit[:, 0], kind="stable")
    first = unit[order, 0]
    start = np.searchsorted(first, first - 2 * _SAME_POINT, "left")
    stop = np.searchsorted(first, first + 2 * _SAME_POINT, "right")
    position = np.empty(len(unit), dtype=int)
    position[order] = np.arange(len(unit))
    kept: list[int] = []
    covered = np.zeros(len(unit), dtype=bool)
    for i in range(len(unit)):
        if not covered[i]:  # no kept point is close: keep it, and cover the points close to it
            kept.append(i)
            window = order[start[position[i]]:stop[position[i]]]
            covered[window[np.abs(unit[window] - unit[i]).max(axis=1) <= _SAME_POINT]] = True
    return np.array(kept, dtype=int)


def _zero_set(evaluate_value: Callable[[np.ndarray], np.ndarray], points: np.ndarray,
              values: np.ndarray) -> np.ndarray:
    """Sample points of {e = 0}: bisection between spread-out points where e > 0 and the nearest
    point where e < 0 to each, and the other way round (the box is convex: each segment stays in
    it, and pairing from both sides finds the crossings on every side of a small cap)."""
    def pairs(source: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        keep = np.linspace(0, len(source) - 1, min(len(source), _MAX_SET_POINTS // 2)).astype(int)
        source = source[keep]
        nearest = ((source[:, None, :] - target[None, :, :]) ** 2).sum(axis=2).argmin(axis=1)
        return source, target[nearest]

    positive, negative = points[values > 0], points[values < 0]
    from_positive, to_negative = pairs(positive, negative)
    from_negative, to_positive = pairs(negative, positive)
    a, b = np.concatenate([from_positive, to_positive]), np.concatenate([to_negative, from_negative])
    for _ in range(60):
        middle = 0.5 * (a + b)
        above = evaluate_value(middle) > 0
        a = np.where(above[:, None], middle, a)
        b = np.where(above[:, None], b, middle)
    return 0.5 * (a + b)


def element_extrema(evaluate: ElementEvaluate, bounds: np.ndarray, depends_on: tuple[int, ...]) -> ElementExtrema:
    """Extrema of one non-constant element.

    Args:
        evaluate: q (N, n) → (e (N,), ∇e (N, n), ∇²e (N, n, n)).
        bounds: (n, 2) workspace box, rad or m.
        depends_on: the joints e depends on (nonempty).
    """
    n = bounds.shape[0]
    joints = np.array(depends_on, dtype=int)
    lower, upper = bounds[joints, 0], bounds[joints, 1]
    width = upper - lower
    base = bounds.mean(axis=1)

    def full(x: np.ndarray) -> np.ndarray:
        q = np.tile(base, (len(x), 1))
        q[:, joints] = x
        return q

    def reduced(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        value, grad, hess = evaluate(full(x))
        return value, grad[:, joints], hess[:, joints][:, :, joints]

    def embed(x: np.ndarray) -> np.ndarray:
        q = np.full((len(x), n), np.nan)
        q[:, joints] = x
        return q

    starts = _starts(lower, upper)
    values, _, _ = reduced(starts)
    scale = max(float(np.abs(values).max()), 1e-300)

    interior = stationary_points(reduced, starts, lower, upper, scale=scale)
    found = interior.x[interior.converged]
    found = found[_distinct(found, lower, width)][:_MAX_STATIONARY] if len(found) else found
    stationary: list[StationaryPoint] = []
    if len(found):
        f_found, _, h_found = reduced(found)
        for x, f, h in zip(found, f_found, h_found):
            eig = np.linalg.eigvalsh(h)
            stationary.append(StationaryPoint(embed(x[None])[0], float(f), classify(eig), eig))

    failed = int((interior.status == NOT_CONVERGED).sum())
    candidates_x, candidates_f = [starts, found], [values, np.array([p.value for p in stationary])]
    for maximize in (False, True):
        order = np.argsort(-values if maximize else values)
        chosen = starts if len(joints) <= 2 else starts[order[:_BOX_STARTS]]
        run = box_extremum(reduced, chosen, lower, upper, maximize=maximize, scale=scale)
        failed += int((~run.converged).sum())
        if not run.converged.any():
            raise SolverError(f"projected Newton for the {'maximum' if maximize else 'minimum'} did not converge "
                              f"from any of {len(chosen)} starts (status: {run.status[0]}); the element may not be "
                              "smooth on the box — report this model", solver="newton", status=str(run.status[0]))
        candidates_x.append(run.x[run.converged])
        candidates_f.append(reduced(run.x[run.converged])[0])
    xs, fs = np.concatenate(candidates_x), np.concatenate(candidates_f)

    def attaining(target: float) -> np.ndarray:
        near = np.flatnonzero(np.abs(fs - target) <= _SAME_VALUE * scale)
        points = xs[near][np.argsort(np.abs(fs[near] - target), kind="stable")]
        return embed(points[_distinct(points, lower, width)][:_MAX_SET_POINTS])

    u_min, u_max = float(fs.min()), float(fs.max())
    argmin, argmax = attaining(u_min), attaining(u_max)
    abs_min, abs_max = moduli(u_min, u_max)
    on_zero_set = u_min < 0 < u_max
    if on_zero_set:
        distinct = _distinct(xs, lower, width)  # the candidates hold points of both signs
        zeros = _zero_set(lambda x: reduced(x)[0], xs[distinct], fs[distinct])
        abs_argmin = embed(zeros[_distinct(zeros, lower, width)])
    else:
        abs_argmin = argmin if u_min >= 0 else argmax
    if abs(u_max - (-u_min)) <= _SAME_VALUE * scale:
        abs_argmax = np.concatenate([argmax, argmin])
    else:
        abs_argmax = argmax if u_max > -u_min else argmin
    return ElementExtrema(u_min, u_max, abs_min, abs_max, argmin, argmax, abs_argmin, abs_argmax,
                          on_zero_set, stationary, failed)
