"""The compile cache under concurrent builds of one library."""

from __future__ import annotations

import ctypes
import subprocess
import threading
from concurrent.futures import ThreadPoolExecutor

from zonetraj.compiled import cached_library, cache_dir

SOURCE = "double zt_twice(double x) { return 2 * x; }\n"


def test_concurrent_builds_of_one_key_all_get_the_whole_library(tmp_path, monkeypatch):
    # Dask workers on a cold cache compile the same stages at once; none may see a partial file,
    # fail on another's rename, or leave build files behind.
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    builders = 8
    all_compiled, run = threading.Barrier(builders), subprocess.run

    def compile_then_wait(*args, **kwargs):  # every builder finishes compiling, then all store at once
        done = run(*args, **kwargs)
        all_compiled.wait()
        return done

    monkeypatch.setattr(subprocess, "run", compile_then_wait)
    with ThreadPoolExecutor(max_workers=builders) as pool:
        libraries = list(pool.map(lambda _: cached_library("zt_test_twice", lambda: SOURCE), range(builders)))
    assert len(set(libraries)) == 1 and libraries[0] is not None
    twice = ctypes.CDLL(str(libraries[0])).zt_twice
    twice.restype, twice.argtypes = ctypes.c_double, [ctypes.c_double]
    assert twice(1.25) == 2.5
    assert [path.name for path in cache_dir().iterdir()] == [libraries[0].name]
