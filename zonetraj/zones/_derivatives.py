"""Gradients and Hessians of the elements: the paper's trace formulas, and the batch evaluator.

Every element is a sum of traces e = Σ_k tr(D_a A · H_k · D_b Aᵀ) with A = A_{0,k}(q) and D_a the
partial derivative by the multi-index a: m_ij has a = (i), b = (j); s_ij has a = (i), b = (j, j);
k_ih has a = (i), b = (j, l) for the pair h ↔ (j, l). The product rule gives the paper's
formulas (6)–(8),

    ∂e/∂q_s = Σ_k tr(D_{a+s} A H D_bᵀ) + tr(D_a A H D_{b+s}ᵀ),

and their second-derivative counterparts (up to fourth derivatives of A),

    ∂²e/∂q_s∂q_t = Σ_k tr(D_{a+s+t} H D_bᵀ) + tr(D_{a+s} H D_{b+t}ᵀ) + tr(D_{a+t} H D_{b+s}ᵀ)
                   + tr(D_a H D_{b+s+t}ᵀ).

:class:`TraceDerivatives` builds those. Where the derivatives run hot (Newton's iteration over
many starts) :class:`ElementDerivatives` compiles, per element, whichever of the two forms has
fewer instructions after common-subexpression elimination: CasADi's automatic differentiation
of the folded element, or the trace formulas. Measured: for rpr3 AD wins by far (277 vs 1,894
instructions for all values, gradients and Hessians: folding removed the trigonometric
identities the traces carry); for skew5's m12 the traces win (13,779 vs 16,599). The tests check
that both forms give the same numbers.
"""

from __future__ import annotations

import functools
import os
from concurrent.futures import ThreadPoolExecutor

import casadi as ca
import numpy as np

from zonetraj._core.compiled import NumericFunction
from zonetraj.model.dynamics import Dynamics, trace_product
from zonetraj.zones.elements import Element

# Above this many instructions for all elements together, one compiled function per element is
# cheaper than evaluating every element's Hessian at every Newton iterate of every other one.
_COMBINED_INSTRUCTIONS = 20_000


def _multi_indices(element: Element, dynamics: Dynamics) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """(a, b) with e = Σ_k tr(D_a A H D_bᵀ), 0-based joint indices."""
    row, column = element.index
    if element.matrix == "M":
        return (row,), (column,)
    if element.matrix == "S":
        return (row,), (column, column)
    return (row,), dynamics.pairs[column]


class TraceDerivatives:
    """The elements and their derivatives by the trace formulas, from derivatives of A_{0,k}."""

    def __init__(self, dynamics: Dynamics) -> None:
        self.dynamics = dynamics
        self._massive = [(k, link.pseudo_inertia) for k, link in enumerate(dynamics.robot.links) if link.mass > 0]

    @functools.lru_cache(maxsize=None)
    def derivative(self, link: int, multi_index: tuple[int, ...]) -> ca.SX:
        """∂^|a| A_{0,link} / ∂q_a (4×4) for a sorted multi-index a (cached; () gives A itself)."""
        if not multi_index:
            return self.dynamics.transforms[link]
        lower = self.derivative(link, multi_index[:-1])
        s = multi_index[-1]
        return ca.reshape(ca.jacobian(ca.vec(lower), self.dynamics.q[s]), 4, 4)

    def _term(self, a: tuple[int, ...], b: tuple[int, ...]) -> ca.SX:
        total = ca.SX(0)
        for k, h in self._massive:
            left, right = self.derivative(k, tuple(sorted(a))), self.derivative(k, tuple(sorted(b)))
            if left.nnz() and right.nnz():
                total += trace_product(left, h, right)
        return total

    def value(self, element: Element) -> ca.SX:
        """The element by its trace formula (2)–(4), unfolded; a diagonal element of M gets its
        joint's armature (a constant, so the derivatives need none)."""
        row, column = element.index
        armature = self.dynamics.armature[row] if element.matrix == "M" and row == column else 0.0
        return self._term(*_multi_indices(element, self.dynamics)) + armature

    def gradient(self, element: Element) -> ca.SX:
        """(n, 1) gradient of the element by the trace formulas (6)–(8)."""
        a, b = _multi_indices(element, self.dynamics)
        return ca.vertcat(*[self._term(a + (s,), b) + self._term(a, b + (s,)) for s in range(self.dynamics.n)])

    def hessian(self, element: Element) -> ca.SX:
        """(n, n) Hessian of the element by the second-derivative trace formulas."""
        a, b = _multi_indices(element, self.dynamics)
        n = self.dynamics.n
        hess = ca.SX.zeros(n, n)
        for s in range(n):
            for t in range(s, n):
                hess[s, t] = (self._term(a + (s, t), b) + self._term(a + (s,), b + (t,))
                              + self._term(a + (t,), b + (s,)) + self._term(a, b + (s, t)))
                hess[t, s] = hess[s, t]
        return hess


class ElementDerivatives:
    """Values, gradients and Hessians of elements at batches of configurations, in compiled C.

    ``evaluate(i, q)`` with q of shape (N, n) returns (value (N,), gradient (N, n), Hessian
    (N, n, n)) of ``elements[i]``, by automatic differentiation of the folded expressions.
    """

    def __init__(self, dynamics: Dynamics, elements: list[Element]) -> None:
        self.q = dynamics.q
        self.n = dynamics.n
        self.elements = elements
        self._traces = TraceDerivatives(dynamics)
        parts = [self._parts(e) for e in elements]
        size = sum(ca.Function("zt_size", [self.q], list(p)).n_instructions() for p in parts)
        self._combined = size <= _COMBINED_INSTRUCTIONS
        if self._combined:
            self._all = self._compile("zt_element_derivatives", [ca.vertcat(*c) for c in zip(*parts)])
        else:
            # The C compiler runs outside the GIL: compile the elements on all cores at once.
            with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
                self._single = list(pool.map(lambda ip: self._compile(f"zt_element_{ip[0]}", list(ip[1])),
                                             enumerate(parts)))

    def _parts(self, element: Element) -> tuple[ca.SX, ...]:
        """(e, ∇eᵀ (1, n), ∇²e (n, n)) in the smaller of the AD and trace forms."""
        hess, grad = ca.hessian(element.expr, self.q)
        forms = [ca.cse([element.expr, grad.T, hess])]
        # The trace form costs ~0.06 s of symbolic work per element of a 5-joint arm; for elements
        # of one or two joints (rpr3, planar2r) AD was the smaller in every case measured.
        if len(element.depends_on) > 2:
            traces = self._traces
            forms.append(ca.cse([traces.value(element), traces.gradient(element).T, traces.hessian(element)]))
        return tuple(min(forms, key=lambda f: ca.Function("zt_size", [self.q], f).n_instructions()))

    def _compile(self, name: str, outputs: list[ca.SX]) -> NumericFunction:
        return NumericFunction(ca.Function(name, [self.q], outputs))

    def evaluate(self, index: int, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q = np.atleast_2d(q)
        if self._combined:
            values, grads, hessians = self._all(q)
            m, n = len(self.elements), self.n
            return (values.reshape(-1, m)[:, index], grads.reshape(-1, m, n)[:, index],
                    hessians.reshape(-1, m, n, n)[:, index])
        value, grad, hess = self._single[index](q)
        return value.reshape(-1), grad.reshape(-1, self.n), hess.reshape(-1, self.n, self.n)
