"""Ctrl-C during an IPOPT solve.

CasADi polls Python's signal handlers while it evaluates the NLP; the KeyboardInterrupt that
the default handler raises there is caught by CasADi, and IPOPT ends as an ordinary failure
(``NonIpopt_Exception_Thrown``), so the interrupt would turn into a SolverError. During a solve
(:func:`deferred_sigint`) SIGINT therefore only records itself; :class:`StopOnInterrupt`, IPOPT's
iteration callback, ends the solve at the next iteration (``User_Requested_Stop``), and the
block then hands the interrupt to the handler that was in place — by default, KeyboardInterrupt.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator, Sequence

import casadi as ca

_pending = threading.Event()  # a SIGINT arrived during a deferred block
_depth = 0  # nested deferred blocks of the main thread


def _record(signum: int, frame: object) -> None:
    _pending.set()


def interrupted() -> bool:
    """Whether a SIGINT arrived during the current deferred block."""
    return _pending.is_set()


@contextlib.contextmanager
def deferred_sigint() -> Iterator[None]:
    """Run the block with SIGINT recorded rather than handled, then hand a recorded one to the
    previous handler (the default raises KeyboardInterrupt). Only the main thread receives
    signals; in other threads, or under an ignored or OS-default SIGINT, the block runs as is."""
    global _depth
    if threading.current_thread() is not threading.main_thread() or _depth:
        yield
        return
    previous = signal.getsignal(signal.SIGINT)
    if not callable(previous):
        yield
        return
    _pending.clear()
    signal.signal(signal.SIGINT, _record)
    _depth += 1
    try:
        yield
    finally:
        _depth -= 1
        signal.signal(signal.SIGINT, previous)
        if _pending.is_set():
            _pending.clear()
            previous(signal.SIGINT, None)


class StopOnInterrupt(ca.Callback):
    """IPOPT's iteration callback for an NLP with ``n_x`` variables, ``n_g`` residuals and
    ``n_p`` parameters: it asks IPOPT to stop once a SIGINT was recorded (:func:`interrupted`).
    The solver keeps a reference only: the owner must keep this object alive."""

    def __init__(self, n_x: int, n_g: int, n_p: int) -> None:
        super().__init__()
        self._sizes = {"x": n_x, "f": 1, "g": n_g, "lam_x": n_x, "lam_g": n_g, "lam_p": n_p}
        self.construct("zt_stop_on_interrupt", {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._sizes[ca.nlpsol_out(i)], 1)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(1, 1)

    def eval(self, arg: Sequence[ca.DM]) -> list[float]:
        return [1.0 if interrupted() else 0.0]
