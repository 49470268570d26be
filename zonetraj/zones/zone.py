"""The zone: where in joint space the moduli of the elements are near their minima.

For each non-constant element e, with a_e = min|e| and b_e = max|e| over the workspace box, the
normalized modulus is

    n_e(q) = (|e(q)| − a_e) / (b_e − a_e)        ∈ [0, 1] on the box,

and the combined score is min_e n_e (``union``, the paper's Fig. 13), max_e n_e
(``intersection``) or Σ w_e n_e / Σ w_e (``score``). The zone is {q in the box : score(q) ≤ α}.

The smooth constraint g(q) ≤ 0 for the planner replaces |e| by √(e² + (ε (b_e − a_e))²) (no kink
at e = 0; over-estimates n_e by at most ε) and min/max by log-mean-exp / log-sum-exp with
sharpness β (over-estimating them by at most ln(m)/β for m elements). So

    score(q) − α  ≤  g(q)  ≤  score(q) − α + band,     band = ε (+ ln(m)/β for union/intersection):

g ≤ 0 implies q is in the zone, and g and the exact membership agree wherever the score is not
within ``band`` below α. g is in units of the normalized modulus.

Membership has one criterion, the exact score ≤ α: ``contains``, ``distance_outside`` (score − α
above 0), the grid mask and the samples all use it. g is only the planner's certificate: a motion
with g ≤ 0 throughout is inside; endpoints in the boundary layer −margin < g with score ≤ α are
inside but cannot carry that certificate, and the planner moves them (planning/zone_modes.py).

The zone is held as one of two representations of the same set: a boolean ``grid`` mask over
the zone's joints (when the grid fits in memory), or a ``samples`` set (Sobol points with their
membership, for long arms). Both derive from the exact score; g and ``contains`` need neither.

The same class holds the study's control regions (:mod:`zonetraj.zones.controls`): a term may be
``near_max`` (n_e = (b_e − |e|) / (b_e − a_e), 0 at the modulus's maximum; its smooth modulus is
√(e² + (ε (b_e − a_e))²) − ε (b_e − a_e), which under-estimates |e| by at most ε (b_e − a_e), so
n_e is again over-estimated by at most ε), and a zone may be a ``complement``: the set score > α,
with the certificate

    g_c(q) = band − g(q),     α − score(q)  ≤  g_c(q)  ≤  α − score(q) + band,

the same bracket with the excess α − score: g_c ≤ 0 implies score ≥ α (outside the zone; a point
of score exactly α, a set of measure zero, is the zone's), and the planner's outside constraint
g_c ≥ margin + band implies g ≤ −margin, inside the zone.
"""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass
from typing import Literal, Protocol, TypeVar, get_args

import casadi as ca
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj._core.pickling import PicklesWithoutCaches
from zonetraj.errors import InputError

Combination = Literal["union", "intersection", "score"]
COMBINATIONS: tuple[Combination, ...] = get_args(Combination)
Symbolic = TypeVar("Symbolic", ca.SX, ca.MX)  # g's expression is of its argument's kind
DEFAULT_SHARPNESS = 100.0  # β of the smooth min/max, per unit of normalized modulus
DEFAULT_SMOOTHING = 0.01  # ε of the smooth modulus, as a fraction of b_e − a_e


@dataclass(frozen=True)
class ZoneTerm:
    """One element's part in the zone: its ``name``, min|e| ``abs_min``, max|e| ``abs_max`` (over
    the box, in the element's units), its ``weight`` in the ``score`` combination and whether it
    marks the modulus's maximum instead of its minimum (``near_max``)."""

    name: str
    abs_min: float
    abs_max: float
    weight: float = 1.0
    near_max: bool = False  # n_e measured from the maximum of |e| down (module docstring)


@dataclass
class ZoneGrid:
    """The zone on a grid: ``axes`` (one 1-D array per zone joint, rad or m) and ``mask``
    (bool, shape (len(axes[0]), len(axes[1]), …), indexing "ij"): True inside."""

    axes: list[np.ndarray]
    mask: np.ndarray

    def points(self) -> np.ndarray:
        """(N, d) grid points in the zone joints' coordinates, in the mask's C order."""
        mesh = np.meshgrid(*self.axes, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1)


@dataclass
class ZoneSamples:
    """The zone on a point sample: ``points`` (N, d) in the zone joints' coordinates and
    ``inside`` (N,) bool."""

    points: np.ndarray
    inside: np.ndarray


@dataclass(frozen=True)
class Smoothing:
    """The smooth constraint's parameters (module docstring): ``sharpness`` β of the soft min/max,
    per unit of normalized modulus, and ``modulus`` ε of the smooth |e|, a fraction of b_e − a_e."""

    sharpness: float = DEFAULT_SHARPNESS
    modulus: float = DEFAULT_SMOOTHING


class ZoneLike(Protocol):
    """What a motion law needs of a zone: its parameters and exact membership (:class:`Zone`
    provides it; so can any region a user defines). Its parameters are read only, so a Zone's
    narrower ``combine`` (a :data:`Combination`) fits."""

    @property
    def alpha(self) -> float: ...

    @property
    def combine(self) -> str: ...

    @property
    def joints(self) -> list[int]: ...

    def contains(self, q: np.ndarray) -> bool | np.ndarray:
        """Membership of q (n,) → bool or (N, n) → (N,) bool."""

    def distance_outside(self, q: np.ndarray) -> float | np.ndarray:
        """0 exactly where ``contains`` is True, else how far outside (the zone's own units), for
        q (n,) or (N, n)."""


class Zone(PicklesWithoutCaches):
    """The zone of a robot (see the module docstring for the definition), or a region built the
    same way (a control of the study: other terms, or the complement).

    Attributes:
        alpha: the level α in (0, 1].
        combine: ``"union"``, ``"intersection"`` or ``"score"``.
        joints: 0-based indices of the joints the zone depends on (the others are free).
        terms: the elements that make the zone, with their moduli ranges and weights.
        elements_function: CasADi Function q (n, 1) → the terms' element values (m, 1).
        measured: the grid or the samples the zone was measured on (None while it is built).
        smooth: β and ε of the smooth constraint.
        complement: the region is score > α, the box without the zone of the same terms and α.
        n: the number of joints of the robot (the function's input); q arguments are full
            configurations (n,) or (N, n).
    """

    def __init__(self, *, alpha: float, combine: Combination, joints: list[int], terms: list[ZoneTerm],
                 elements_function: ca.Function, measured: ZoneGrid | ZoneSamples | None = None,
                 smooth: Smoothing = Smoothing(), complement: bool = False) -> None:
        self.alpha = alpha
        self.combine = combine
        self.joints = list(joints)
        self.terms = list(terms)
        self.elements_function = elements_function
        self.measured = measured
        self.smooth = smooth
        self.complement = complement
        self.n = int(elements_function.size1_in(0))
        near_max = np.array([t.near_max for t in terms], dtype=bool)
        self._low = np.array([t.abs_max if t.near_max else t.abs_min for t in terms])
        self._range = np.where(near_max, -1.0, 1.0) * np.array([t.abs_max - t.abs_min for t in terms])
        self._weights = np.array([t.weight for t in terms])

    @property
    def measured_on(self) -> ZoneGrid | ZoneSamples:
        """The grid or the samples the fraction was measured on (ValueError for a zone still
        being built, which has neither)."""
        if self.measured is None:
            raise ValueError("the zone has neither its grid nor its samples yet")
        return self.measured

    @property
    def grid(self) -> ZoneGrid | None:
        """The grid mask the zone was measured on, or None."""
        return self.measured if isinstance(self.measured, ZoneGrid) else None

    @property
    def samples(self) -> ZoneSamples | None:
        """The sample set the zone was measured on, or None."""
        return self.measured if isinstance(self.measured, ZoneSamples) else None

    @property
    def fraction(self) -> float:
        """Fraction of the workspace box inside the zone: of the grid's points or the samples."""
        held = self.measured_on
        return float(np.mean(held.mask if isinstance(held, ZoneGrid) else held.inside))

    @property
    def band(self) -> float:
        """Largest g(q) − (score(q) − α), in normalized-modulus units (see the module docstring)."""
        if self.combine == "score":
            return self.smooth.modulus
        return self.smooth.modulus + np.log(len(self.terms)) / self.smooth.sharpness

    # --- exact membership ------------------------------------------------------------------

    @functools.cached_property
    def _numeric(self) -> NumericFunction:
        return NumericFunction(self.elements_function)

    def element_values(self, q: np.ndarray) -> np.ndarray:
        """The terms' element values e(q): (m,) for q (n,), (N, m) for q (N, n)."""
        return self._numeric(self._check(q))[0]

    def normalized(self, q: np.ndarray) -> np.ndarray:
        """n_e(q) for each term: (m,) for q (n,), (N, m) for q (N, n)."""
        return (np.abs(self.element_values(q)) - self._low) / self._range  # near_max: both signs flip

    def combined(self, normalized: np.ndarray) -> np.ndarray:
        """The combination of normalized moduli (…, m) → (…): min, max or weighted mean."""
        if self.combine == "union":
            return normalized.min(axis=-1)
        if self.combine == "intersection":
            return normalized.max(axis=-1)
        return normalized @ self._weights / self._weights.sum()

    def score(self, q: np.ndarray) -> float | np.ndarray:
        """Combined normalized modulus at q (n,) → float or (N, n) → (N,): 0 where the elements'
        moduli are at their minima; the zone is score ≤ α."""
        s = self.combined(self.normalized(q))
        return float(s) if np.ndim(s) == 0 else s

    def excess(self, q: np.ndarray) -> float | np.ndarray:
        """How far q lies beyond the region's level, ≤ 0 exactly inside: score − α, or for a
        complement the next float above α minus the score (≤ 0 exactly where score > α); for q
        (n,) → float or (N, n) → (N,)."""
        score = np.asarray(self.score(q))
        e = np.nextafter(self.alpha, np.inf) - score if self.complement else score - self.alpha
        return float(e) if np.ndim(e) == 0 else e

    def contains(self, q: np.ndarray) -> bool | np.ndarray:
        """Exact membership, score(q) ≤ α (a complement: > α): bool for q (n,), (N,) bool array
        for q (N, n)."""
        inside = np.asarray(self.excess(q)) <= 0
        return bool(inside) if inside.ndim == 0 else inside

    def distance_outside(self, q: np.ndarray) -> float | np.ndarray:
        """max(excess(q), 0): how far the combined normalized modulus lies beyond the level, for
        q (n,) → float or (N, n) → (N,). 0 exactly where ``contains`` is True (the same
        comparison), positive exactly where it is False."""
        d = np.maximum(np.asarray(self.excess(q)), 0.0)
        return float(d) if np.ndim(d) == 0 else d

    def contains_path(self, path: np.ndarray) -> bool:
        """True when every configuration of a sampled path (N, n) lies inside."""
        return bool(np.all(self.contains(np.atleast_2d(path))))

    # --- connectivity ------------------------------------------------------------------------

    @functools.cached_property
    def _parts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """Labels (M,) of the connected parts of the grid mask at its inside points (M, d), and
        the axes' spans (d,); None for a zone held as samples (no neighbourhood to follow)."""
        if self.grid is None:
            return None
        from scipy import ndimage  # imported lazily: scipy.ndimage is slow to import

        mask = self.grid.mask
        labels, _ = ndimage.label(mask, structure=np.ones((3,) * mask.ndim))  # diagonal neighbours connect
        inside = mask.ravel()
        spans = np.array([axis[-1] - axis[0] for axis in self.grid.axes])
        return labels.ravel()[inside], self.grid.points()[inside], np.where(spans > 0, spans, 1.0)

    def _nearest_inside(self, parts: tuple[np.ndarray, np.ndarray, np.ndarray], q: np.ndarray,
                        part: int | None = None) -> int:
        labels, points, spans = parts
        distance = (((points - np.asarray(q, dtype=float)[self.joints]) / spans) ** 2).sum(axis=1)
        if part is not None:
            distance = np.where(labels == part, distance, np.inf)
        return int(np.argmin(distance))

    def part(self, q: np.ndarray) -> int | None:
        """The connected part of the zone nearest q (n,): a label of the grid mask's parts
        (neighbours along axes and diagonals connect); None for a zone held as samples.

        A motion that stays inside the zone cannot leave its part, so endpoints in different
        parts make ``inside`` planning infeasible."""
        parts = self._parts
        if parts is None:
            return None
        return int(parts[0][self._nearest_inside(parts, q)])

    def nearest_in_part(self, part: int, q: np.ndarray) -> np.ndarray:
        """q (n,) with the zone's joints moved to the grid point of ``part`` nearest to it
        (range-normalized distance); the other joints are kept."""
        parts = self._parts
        if parts is None:
            raise InputError("the zone is held as samples, which have no grid parts: use a zone on a grid "
                             "(fewer zone joints or a smaller --grid)")
        moved = np.array(q, dtype=float)
        moved[self.joints] = parts[1][self._nearest_inside(parts, q, part)]
        return moved

    # --- the smooth constraint -------------------------------------------------------------

    def g_expr(self, q: Symbolic) -> Symbolic:
        """Smooth scalar g(q), ≤ 0 only inside the zone (a complement: g_c, module docstring); q is
        the full (n, 1) configuration (SX or MX)."""
        values = self.elements_function(q)
        offset = self.smooth.modulus * np.abs(self._range)
        # near_max terms (negative range) take √(e² + c²) − c ≤ |e|: n_e is over-estimated either way
        smooth_abs = ca.sqrt(values**2 + ca.DM(offset**2)) - ca.DM(np.where(self._range < 0, offset, 0.0))
        normalized = (smooth_abs - ca.DM(self._low)) / ca.DM(self._range)
        beta, m = self.smooth.sharpness, len(self.terms)
        if self.combine == "score":
            combined = ca.dot(ca.DM(self._weights / self._weights.sum()), normalized)
        elif self.combine == "union":
            # log-mean-exp soft minimum, shifted by the exact minimum for floating-point range;
            # the shift cancels exactly, so the result is smooth in q.
            low = ca.mmin(normalized)
            combined = low - ca.log(ca.sum1(ca.exp(-beta * (normalized - low))) / m) / beta
        else:
            high = ca.mmax(normalized)
            combined = high + ca.log(ca.sum1(ca.exp(beta * (normalized - high)))) / beta
        g = combined - self.alpha
        return self.band - g if self.complement else g

    @functools.cached_property
    def g_function(self) -> ca.Function:
        """CasADi Function q (n, 1) → g (1, 1), SX."""
        q = ca.SX.sym("q", self.n)
        return ca.Function("zt_zone_g", [q], [self.g_expr(q)])

    @functools.cached_property
    def digest(self) -> str:
        """SHA-256 of the serialized g: identifies the zone's smooth constraint by content."""
        return hashlib.sha256(self.g_function.serialize().encode()).hexdigest()

    @functools.cached_property
    def _numeric_g(self) -> NumericFunction:
        return NumericFunction(self.g_function)

    def g(self, q: np.ndarray) -> float | np.ndarray:
        """Numeric g at q (n,) → float or (N, n) → (N,)."""
        value = self._numeric_g(self._check(q))[0]
        return float(value[0]) if np.ndim(q) == 1 else value.reshape(-1)


    def _check(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (self.n,) or q.ndim > 2:
            raise InputError(f"q of shape {q.shape} does not fit: give ({self.n},) for one configuration or "
                             f"(N, {self.n}) for N")
        return q
