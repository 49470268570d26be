"""Tables of a TOML input file (a study, a cell) checked key by key: each problem is one
:class:`~zonetraj.errors.InputError` naming the file, the table, the key and what is allowed."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from zonetraj._core import checks
from zonetraj.errors import InputError


class Key:
    """A key's place in the file, for messages: ``study.toml: [variants] grid.payload``."""

    def __init__(self, path: Path, table: str, key: str = "") -> None:
        self.path, self.table, self.key = path, table, key

    def __truediv__(self, key: str | int) -> Key:
        """The key ``key`` (a name, or an array index) inside this one."""
        sub = f"{self.key}[{key}]" if isinstance(key, int) else (f"{self.key}.{key}" if self.key else key)
        return Key(self.path, self.table, sub)

    def __str__(self) -> str:
        return f"{self.path}: [{self.table}]" + (f" {self.key}" if self.key else "")

    def error(self, problem: str) -> InputError:
        return InputError(f"{self}: {problem}")


def table(data: dict, key: Key, allowed: dict[str, str], required: tuple[str, ...] = ()) -> dict:
    """``data`` checked to be a table with only ``allowed`` keys (name → what it is) and every
    ``required`` one."""
    if not isinstance(data, dict):
        raise key.error(f"must be a table, got {type(data).__name__} {data!r}")
    unknown = [name for name in data if name not in allowed]
    if unknown:
        raise (key / unknown[0]).error(f"unknown key; allowed: {', '.join(allowed)}")
    missing = [name for name in required if name not in data]
    if missing:
        raise (key / missing[0]).error(f"missing: give {allowed[missing[0]]}")
    return data


def string(value: Any, key: Key, what: str) -> str:
    if not isinstance(value, str) or not value:
        raise key.error(f"must be a non-empty string ({what}), got {value!r}")
    return value


def array(value: Any, key: Key, what: str) -> list:
    if not isinstance(value, list) or not value:
        raise key.error(f"must be a non-empty array ({what}), got {value!r}")
    return value


def position(value: Any, key: Key) -> tuple[float, float, float]:
    items = array(value, key, "x, y, z in m")
    if len(items) != 3:
        raise key.error(f"must be 3 numbers x, y, z in m, got {value!r}")
    x, y, z = (checks.real(v, str(key / k)) for k, v in enumerate(items))
    return x, y, z



def read_toml(path: Path, what: str, fix: str) -> dict[str, Any]:
    """The TOML file ``path`` (``what`` it is, e.g. "the study file"; ``fix``: what to give
    instead, e.g. "a STUDY.toml") parsed.

    Raises:
        InputError: it cannot be read or is not valid TOML.
    """
    try:
        return tomllib.loads(path.read_text(encoding="utf-8-sig"))  # a byte-order mark, as CSV readers
    except OSError as exc:
        raise InputError(f"{path}: cannot read {what} ({exc.strerror}): give {fix}") from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"{path}: not valid TOML ({exc}): fix its syntax") from None
