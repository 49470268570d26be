"""Checks of the public API's arguments: each returns the value in its working type or raises
:class:`~zonetraj.errors.InputError` naming the argument, what it got and what it needs.

Strings are refused where numbers are expected even when they would convert (``"3"``): a
string there is almost always a path or a command-line value passed on unparsed.
"""

from __future__ import annotations

from numbers import Integral, Real
from typing import Any, TypeVar

import numpy as np

from zonetraj.errors import InputError

# The longest duration accepted, s: laws are sampled at 1 ms, so 1e4 s is 10⁷ samples (about
# 1 GB for 3 joints), and the planner's free final time is bounded far below it.
MAX_DURATION_S = 1e4

Choice = TypeVar("Choice", bound=str)  # a Literal's values: choice() gives back that Literal


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def real(value: Any, what: str, *, positive: bool = False, maximum: float | None = None) -> float:
    """``value`` as a finite float (``positive``: > 0; at most ``maximum``)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Real):
        raise InputError(f"{what} must be a number, got {type(value).__name__} {_shown(value)}")
    number = float(value)
    if not np.isfinite(number) or (positive and number <= 0):
        raise InputError(f"{what} = {_shown(value)} must be a {'positive ' if positive else ''}finite number")
    if maximum is not None and number > maximum:
        raise InputError(f"{what} = {number:g} is larger than {maximum:g}: give at most {maximum:g}")
    return number


def duration(value: Any, what: str = "duration_s") -> float:
    """A duration in s: positive, finite and at most :data:`MAX_DURATION_S`."""
    return real(value, what, positive=True, maximum=MAX_DURATION_S)


def integer(value: Any, what: str, *, minimum: int) -> int:
    """``value`` as an int ≥ ``minimum`` (bools refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Integral):
        raise InputError(f"{what} must be an integer, got {type(value).__name__} {_shown(value)}")
    if value < minimum:
        raise InputError(f"{what} = {value} must be an integer ≥ {minimum}")
    return int(value)


def vector(value: Any, what: str, length: int, names: list[str] | None = None) -> np.ndarray:
    """``value`` as a finite float array of shape (``length``,); ``names`` name the entries in
    the message (e.g. the joints)."""
    if isinstance(value, (str, bytes)):
        raise InputError(f"{what} must be {length} numbers, got the string {_shown(value)}; parse it first "
                         "(e.g. [float(v) for v in text.split(',')])")
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be {length} numbers, got {type(value).__name__} {_shown(value)}") from None
    if array.shape != (length,):
        of = f" ({', '.join(names)})" if names else ""
        raise InputError(f"{what} must have {length} values{of}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{what} {array.tolist()} contains NaN or inf: give finite values")
    return array


def instance(value: Any, kind: type | tuple[type, ...], what: str, hint: str = "") -> Any:
    """``value`` itself if it is a ``kind``; ``hint`` says how to make one."""
    if not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
        raise InputError(f"{what} must be a {names}, got {type(value).__name__} {_shown(value)}"
                         + (f": {hint}" if hint else ""))
    return value


def choice(value: Any, choices: tuple[Choice, ...], what: str) -> Choice:
    """``value`` if it is one of ``choices``."""
    if not isinstance(value, str) or value not in choices:
        raise InputError(f"{what} {_shown(value)} is not one of {', '.join(choices)}")
    return value
