"""The arms shipped with zonetraj: the MJCF files of the repository's ``models/``, installed as
the package data ``zonetraj.models`` and loaded by their names (``"rpr3"``, ``"chain7"``, …)."""

from __future__ import annotations

import functools
import importlib.resources
from pathlib import Path

from zonetraj.errors import ModelError


@functools.cache
def models_dir() -> Path:
    """The folder of the built-in MJCF files (in a source checkout: its ``models/``)."""
    return Path(str(importlib.resources.files("zonetraj.models")))


def builtin_models() -> list[str]:
    """The names of the built-in arms, sorted: the stems of ``models/*.xml``."""
    return sorted(path.stem for path in models_dir().glob("*.xml"))


def builtin_model_path(name: str) -> Path:
    """The MJCF file of the built-in arm ``name`` (ModelError listing the names if there is none)."""
    path = models_dir() / f"{name}.xml"
    if not path.is_file():
        raise ModelError(f"no built-in arm {name!r}: use one of {', '.join(builtin_models())}")
    return path
