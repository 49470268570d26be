"""Compiled functions and their cache, used from concurrent threads."""

from __future__ import annotations

import ctypes
import errno
import logging
import os
import pathlib
import subprocess
import threading
from concurrent.futures import ThreadPoolExecutor

import casadi as ca
import numpy as np
import pytest

from zonetraj._core import compiled
from zonetraj._core.compiled import NumericFunction, cache_dir, cached_libraries, cached_library
from zonetraj.errors import InputError

SOURCE = "double zt_twice(double x) { return 2 * x; }\n"


def test_concurrent_builds_of_one_key_compile_it_once_and_all_get_the_whole_library(tmp_path, monkeypatch):
    # Test or Dask workers on a cold cache need the same stages at once: one runs the compiler, the
    # others wait for its library on the key's lock; none sees a partial file or leaves build files.
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    builders = 8
    arrived, arrivals, compiles = threading.Event(), [], []
    open_locked, run = compiled.open_locked, subprocess.run

    def counting_lock(path, *, wait):
        arrivals.append(path)
        if len(arrivals) == builders:
            arrived.set()
        return open_locked(path, wait=wait)

    def compile_once_all_arrived(*args, **kwargs):  # so every other builder asks while this one compiles
        compiles.append(args)
        arrived.wait(timeout=120)  # without a lock nobody arrives: the compile count below fails
        return run(*args, **kwargs)

    monkeypatch.setattr(compiled, "open_locked", counting_lock)
    monkeypatch.setattr(subprocess, "run", compile_once_all_arrived)
    with ThreadPoolExecutor(max_workers=builders) as pool:
        libraries = list(pool.map(lambda _: cached_library("zt_test_twice", lambda: SOURCE), range(builders)))
    assert len(compiles) == 1 and len(arrivals) == builders
    assert len(set(libraries)) == 1 and libraries[0] is not None
    twice = ctypes.CDLL(str(libraries[0])).zt_twice
    twice.restype, twice.argtypes = ctypes.c_double, [ctypes.c_double]
    assert twice(1.25) == 2.5
    assert sorted(path.name for path in cache_dir().iterdir()) == [f".{libraries[0].name}.lock", libraries[0].name]


def test_single_point_calls_from_threads_see_only_their_own_inputs():
    # One-point calls reuse preallocated buffers; threads must not share them.
    q = ca.SX.sym("q", 6)
    function = NumericFunction(ca.Function("zt_test_mix", [q], [ca.vertcat(ca.sin(q) * ca.sum1(ca.cos(q)), q)]))
    inputs = np.random.default_rng(5).normal(size=(8, 400, 6))
    expected = [[function(x)[0] for x in thread_inputs] for thread_inputs in inputs]
    with ThreadPoolExecutor(max_workers=len(inputs)) as pool:
        results = list(pool.map(lambda thread_inputs: [function(x)[0] for x in thread_inputs], inputs))
    assert all(np.array_equal(a, b) for got, want in zip(results, expected) for a, b in zip(got, want))


def test_a_build_is_announced_and_a_failed_one_warns_and_falls_back(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    caplog.set_level(logging.INFO, logger="zonetraj")
    assert cached_library("zt_test_announced", lambda: SOURCE) is not None
    assert [r.levelno for r in caplog.records] == [logging.INFO, logging.INFO]
    assert "generating and compiling zt_test_announced" in caplog.records[0].getMessage()
    caplog.clear()
    monkeypatch.setenv("CC", "false")  # a compiler that always fails
    assert cached_library("zt_test_failing", lambda: SOURCE) is None
    assert caplog.records[-1].levelno == logging.WARNING
    assert "compiling zt_test_failing failed" in caplog.records[-1].getMessage()


def _mixed_function():
    """A nonsymmetric 3×2 matrix output and a vector output, from two inputs."""
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2)
    matrix = ca.horzcat(ca.sin(x) * y[0], x**2 + y[1])
    return ca.Function("zt_test_shapes", [x, y], [matrix, ca.vertcat(ca.cos(x[0]) * y, x[2])])


def test_outputs_keep_their_shapes_on_every_path_and_are_fresh_arrays(monkeypatch):
    function = _mixed_function()
    rng = np.random.default_rng(2)
    xs, ys = rng.normal(size=(5, 3)), rng.normal(size=(5, 2))
    expected = [[np.array(o.full()) for o in function(x, y)] for x, y in zip(xs, ys)]
    compiled = NumericFunction(function)
    monkeypatch.setenv("ZONETRAJ_NO_COMPILE", "1")
    interpreted = NumericFunction(function)
    assert compiled.compiled and not interpreted.compiled
    for numeric in (compiled, interpreted):
        batch_matrix, batch_vector = numeric(xs, ys)
        for k, (matrix, vector) in enumerate(expected):
            for inputs in ((xs[k], ys[k]), (list(xs[k]), ys[k].tolist())):  # arrays (the fast path), lists
                got_matrix, got_vector = numeric(*inputs)
                np.testing.assert_allclose(got_matrix, matrix, rtol=1e-14, atol=1e-15)
                np.testing.assert_allclose(got_vector, vector.ravel(), rtol=1e-14, atol=1e-15)
            np.testing.assert_allclose(batch_matrix[k], matrix, rtol=1e-14, atol=1e-15)
            np.testing.assert_allclose(batch_vector[k], vector.ravel(), rtol=1e-14, atol=1e-15)
    first, _ = compiled(xs[0], ys[0])
    kept = first.copy()
    compiled(xs[1], ys[1])  # the next call must not write into the arrays already returned
    assert np.array_equal(first, kept)
    with pytest.raises(InputError, match="does not fit"):
        compiled(xs[0][:2], ys[0])


def test_several_libraries_compile_at_once_and_come_from_the_cache_next_time(tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    caplog.set_level(logging.INFO, logger="zonetraj")
    sources = {f"zt_test_scale{k}": (lambda k=k: f"double zt_scale(double x) {{ return {k} * x; }}\n")
               for k in range(3)}
    libraries = cached_libraries(sources)
    assert len([r for r in caplog.records if "compiled zt_test_scale" in r.getMessage()]) == 3
    for k, key in enumerate(sources):
        scale = ctypes.CDLL(str(libraries[key])).zt_scale
        scale.restype, scale.argtypes = ctypes.c_double, [ctypes.c_double]
        assert scale(1.5) == 1.5 * k
    caplog.clear()
    made = []
    assert cached_libraries({key: (lambda key=key: made.append(key) or "") for key in sources}) == libraries
    assert made == [] and not caplog.records  # found in the cache: no source made, nothing compiled


def _twice(library) -> float:
    twice = ctypes.CDLL(str(library)).zt_twice
    twice.restype, twice.argtypes = ctypes.c_double, [ctypes.c_double]
    return twice(1.25)


@pytest.mark.parametrize("fault", ["under a file", "full"])
def test_an_unwritable_cache_gives_way_to_a_temporary_one_with_one_warning(tmp_path, monkeypatch, caplog, fault):
    # Read-only by chmod does not stop root; a path under a regular file fails as it would, and a
    # full disk is a write that raises ENOSPC.
    (tmp_path / "file").write_text("")
    cache = tmp_path / "file" / "cache" if fault == "under a file" else tmp_path / "cache"
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(cache))
    if fault == "full":
        write_text = pathlib.Path.write_text

        def full(self, *args, **kwargs):
            if cache in self.parents:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return write_text(self, *args, **kwargs)

        monkeypatch.setattr(pathlib.Path, "write_text", full)
    caplog.set_level(logging.INFO, logger="zonetraj")
    libraries = [cached_library(f"zt_test_fallback{k}", lambda: SOURCE) for k in range(2)]
    assert all(library.parent == cache_dir() != cache for library in libraries)
    assert [_twice(library) for library in libraries] == [2.5, 2.5]
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and warnings[0].startswith(f"cannot write the cache of compiled code {cache}")
    # Nothing half-written: at most the empty files of the keys' build locks.
    assert not cache.exists() or all(path.name.endswith(".so.lock") and path.stat().st_size == 0
                                     for path in cache.iterdir())
