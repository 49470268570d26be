"""Compiled functions and their cache, used from concurrent threads."""

from __future__ import annotations

import ctypes
import logging
import subprocess
import threading
from concurrent.futures import ThreadPoolExecutor

import casadi as ca
import numpy as np

from zonetraj._core.compiled import NumericFunction, cached_library, cache_dir

SOURCE = "double zt_twice(double x) { return 2 * x; }\n"


def test_concurrent_builds_of_one_key_all_get_the_whole_library(tmp_path, monkeypatch):
    # Dask workers on a cold cache compile the same stages at once; none may see a partial file,
    # fail on another's rename, or leave build files behind.
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    builders = 8
    all_compiled, run = threading.Barrier(builders, timeout=120), subprocess.run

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
