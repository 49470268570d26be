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
    """A numerical solver (IPOPT, TOPPRA, Ruckig, Newton) failed; the message carries its status."""
