"""Pickling of objects that cache derived state.

Dask workers receive robots and zones pickled. Their ``functools.cached_property`` values are
derived — CasADi symbolic graphs, handles of compiled libraries — and either do not pickle or
need not travel: they are left out and rebuilt on first use after unpickling (the compiled
libraries are found again in the on-disk cache).
"""

from __future__ import annotations

import functools


class PicklesWithoutCaches:
    """Mixin: pickle the instance's attributes except its cached properties' values."""

    def __getstate__(self) -> dict:
        cached = {name for klass in type(self).__mro__ for name, attribute in vars(klass).items()
                  if isinstance(attribute, functools.cached_property)}
        return {name: value for name, value in self.__dict__.items() if name not in cached}
