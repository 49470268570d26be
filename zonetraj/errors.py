"""Exceptions of zonetraj: each says what was wrong and what to do about it.

The CLI prints ``ZonetrajError`` messages as one line and exits non-zero; anything else is a
bug and keeps its traceback.
"""

from __future__ import annotations


class ZonetrajError(Exception):
    """Base class for user-facing errors (bad input, unsupported model, failed solve)."""


class ModelError(ZonetrajError):
    """The model file cannot be read, or describes an arm zonetraj does not support."""


class InputError(ZonetrajError):
    """An argument (configuration, option, file) is malformed or out of range."""


class SolverError(ZonetrajError):
    """A numerical solver (IPOPT, TOPPRA, Ruckig, Newton) failed, or its result broke a check.

    Attributes (None where they do not apply):
        solver: ``"ipopt"``, ``"toppra"``, ``"ruckig"`` or ``"newton"``.
        status: the solver's own status (IPOPT's ``return_status``, TOPPRA's return code, …).
        iterations: how many iterations the solver ran.
        violated: the constraint group that failed most (``"effort"``, ``"zone"``, …).
    """

    def __init__(self, message: str, *, solver: str | None = None, status: str | None = None,
                 iterations: int | None = None, violated: str | None = None) -> None:
        super().__init__(message)
        self.solver = solver
        self.status = status
        self.iterations = iterations
        self.violated = violated

    def __reduce__(self):
        # Exceptions pickle as cls(*args); the fields travel as state (Dask workers raise them).
        return type(self), self.args, self.__dict__
