"""Values, gradients and Hessians of the elements at batches of configurations, in compiled C.

Newton's iteration (:mod:`zonetraj.zones._newton`) evaluates one element's (e, ∇e, ∇²e) at
many starts at once. Each element gets its own C function, by CasADi's automatic
differentiation of the folded element after common-subexpression elimination. The paper's trace
formulas (6)–(8) give the same derivatives (the tests check it) but were the larger form for
every element of UR5, the Panda and chain7 and saved 4 % of skew5's instructions, for 5–10× the
symbolic time (docs/zones.md, Speed), so the analysis does not build them.

The element functions are compiled _ELEMENTS_PER_LIBRARY to a C file, the files at once on all
cores, at -O0: on the Panda's elements -O0 compiled 2.5× faster than -O1 and ran 1.3× slower,
and a library per element spent most of its time starting the compiler. Each library is cached
under a digest of its elements' expressions and of the code that generates it, so a warm run
loads it without differentiating anything.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
from pathlib import Path

import casadi as ca
import numpy as np

from zonetraj._core import compiled
from zonetraj._core.compiled import BatchEntry, NumericFunction, batch_source, cached_libraries
from zonetraj.model.dynamics import Dynamics
from zonetraj.zones.elements import Element

_ELEMENTS_PER_LIBRARY = 32
_UNOPTIMIZED_ABOVE = 0  # every element library at -O0 (module docstring)
# What turns expressions into a library besides the expressions: CasADi and the two modules.
_GENERATOR = hashlib.sha256(b"".join([ca.__version__.encode(),  # type: ignore[attr-defined]  # casadi's stubs omit it
                                      Path(__file__).read_bytes(),
                                      Path(compiled.__file__).read_bytes()])).hexdigest()


def element_function(element: Element, q: ca.SX, name: str) -> ca.Function:
    """q (n, 1) → (e (1, 1), ∇eᵀ (1, n), ∇²e (n, n)), dense, by automatic differentiation."""
    hess, grad = ca.hessian(element.expr, q)
    return ca.Function(name, [q], [ca.densify(x) for x in ca.cse([element.expr, grad.T, hess])])


class ElementDerivatives:
    """``evaluate(i, q)`` with q of shape (N, n) returns (value (N,), gradient (N, n), Hessian
    (N, n, n)) of ``elements[i]``."""

    def __init__(self, dynamics: Dynamics, elements: list[Element]) -> None:
        self.q = dynamics.q
        self.n = dynamics.n
        self.elements = elements
        chunks = [range(start, min(start + _ELEMENTS_PER_LIBRARY, len(elements)))
                  for start in range(0, len(elements), _ELEMENTS_PER_LIBRARY)]
        keys = [f"zt_elements_{self._digest(chunk)}" for chunk in chunks]
        libraries = cached_libraries({key: functools.partial(self._source, chunk) for key, chunk in zip(keys, chunks)},
                                     _UNOPTIMIZED_ABOVE)
        self._evaluators: list[BatchEntry | NumericFunction] = []
        for key, chunk in zip(keys, chunks):
            library = libraries[key]
            if library is None:  # no compiler: CasADi's virtual machine
                self._evaluators += [NumericFunction(f, (True, True, True)) for f in self._functions(chunk)]
                continue
            loaded = ctypes.CDLL(str(library))
            self._evaluators += [BatchEntry(loaded, f"zt_element_{k}_batch", elements[i].name, [self.n],
                                            [1, self.n, self.n * self.n]) for k, i in enumerate(chunk)]

    def _digest(self, chunk: range) -> str:
        expressions = ca.Function("zt_chunk", [self.q], [self.elements[i].expr for i in chunk]).serialize()
        return hashlib.sha256((_GENERATOR + expressions).encode()).hexdigest()[:20]

    def _source(self, chunk: range) -> str:
        """The C source of the chunk's library (made only when the cache lacks it)."""
        return batch_source(self._functions(chunk), "zt_elements")

    def _functions(self, chunk: range) -> list[ca.Function]:
        """The chunk's element functions, named by their place in it (the library depends only
        on the chunk's expressions)."""
        return [element_function(self.elements[i], self.q, f"zt_element_{k}") for k, i in enumerate(chunk)]

    def evaluate(self, index: int, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q = np.ascontiguousarray(np.atleast_2d(q), dtype=float)
        value, grad, hess = self._evaluators[index](q)
        # CasADi's matrices are column-major: transpose back to H[s, t].
        return value.reshape(-1), grad.reshape(-1, self.n), np.swapaxes(hess.reshape(-1, self.n, self.n), 1, 2)
