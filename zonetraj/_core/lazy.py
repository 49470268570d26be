"""A package's public names, each imported from its module on first use (PEP 562).

The laws pull in toppra (which imports matplotlib.pyplot) and SciPy, the study everything
after them: imported eagerly, they made every ``zonetraj`` command wait about a second more
than MuJoCo and CasADi take to import before it could even refuse a bad argument.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, exports: Mapping[str, tuple[str, ...]]
                 ) -> tuple[list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """``(__all__, __getattr__, __dir__)`` for the package named ``package`` whose public names
    are ``exports`` (module name → the names it defines). A name is imported from its module the
    first time it is asked for, then kept in the package's namespace."""
    module_of = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str) -> Any:
        if name not in module_of:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module_of[name]), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *module_of})

    return sorted(module_of), __getattr__, __dir__
