"""Fast numeric evaluation of CasADi functions, one point or a batch.

CasADi's Python call costs ~15 µs however small the function, which is more than a whole
``mj_inverse``. So each function is turned into C by CasADi's code generator, compiled once
with the system C compiler into a cache directory (keyed by the source's hash) and called
through ctypes; a batch runs as a C loop over the points. Where no compiler is available the
same interface falls back to CasADi's virtual machine (``Function.map``), with identical
results up to rounding. Processes needing the same library at once wait for one compiler run
(a lock file per library beside it in the cache).

Environment: ``ZONETRAJ_CACHE_DIR`` (default ``~/.cache/zonetraj``) holds the compiled
libraries; ``ZONETRAJ_NO_COMPILE=1`` forces the fallback; ``CC`` names the compiler. A cache
that cannot be written (read-only, full, under a file) gives way, with a warning, to a temporary
one of the process's own, deleted when it exits.
"""

from __future__ import annotations

import atexit
import ctypes
import hashlib
import logging
import os
import shutil
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import casadi as ca
import numpy as np

from zonetraj._core.files import open_locked
from zonetraj.errors import InputError

_BATCH_TEMPLATE = """
int {entry}(long long n_points, const casadi_real** inputs, const long long* in_sizes,
             casadi_real** outputs, const long long* out_sizes) {{
  const casadi_real* arg[{sz_arg}];
  casadi_real* res[{sz_res}];
  casadi_int iw[{sz_iw}];
  casadi_real w[{sz_w}];
  long long k;
  int i;
  for (i = 0; i < {sz_arg}; ++i) arg[i] = 0;
  for (i = 0; i < {sz_res}; ++i) res[i] = 0;
  for (k = 0; k < n_points; ++k) {{
    for (i = 0; i < {n_in}; ++i) arg[i] = inputs[i] + k * in_sizes[i];
    for (i = 0; i < {n_out}; ++i) res[i] = outputs[i] + k * out_sizes[i];
    if ({name}(arg, res, iw, w, 0)) return 1;
  }}
  return 0;
}}
"""


# Compiling can take a minute for a long arm's planner stages: say so (the CLI shows INFO).
_log = logging.getLogger(__name__)


def cache_dir() -> Path:
    """The cache of compiled libraries: ``ZONETRAJ_CACHE_DIR``'s, or the temporary one that
    replaced it in this process when it could not be written."""
    configured = Path(os.environ.get("ZONETRAJ_CACHE_DIR", Path.home() / ".cache" / "zonetraj"))
    return _temporary_caches.get(configured, configured)


_temporary_caches: dict[Path, Path] = {}  # a cache that could not be written → this process's own
_temporary_caches_lock = threading.Lock()


def _temporary_cache(unwritable: Path, error: OSError) -> Path:
    """This process's temporary cache instead of ``unwritable`` (made, and warned about, once)."""
    with _temporary_caches_lock:
        if unwritable not in _temporary_caches:
            folder = _temporary_caches[unwritable] = Path(tempfile.mkdtemp(prefix="zonetraj-cache-"))
            atexit.register(shutil.rmtree, folder, ignore_errors=True)
            _log.warning("cannot write the cache of compiled code %s (%s); compiling into %s, deleted at exit, "
                         "instead: set ZONETRAJ_CACHE_DIR to a writable folder to keep them", unwritable,
                         error.strerror or error, folder)
        return _temporary_caches[unwritable]


# Generated code is straight-line arithmetic: on a 117 KB element of chain7, -O1 ran as fast as
# -O2 (0.68 µs per point) and compiled in 64% of the time (-O0 was 4× slower to run). Beyond a
# few MB, compile time dominates: the Panda's 2.9 MB of B-spline stages compiled in 18.1 s of CPU
# at -O1 and 4.6 s at -O0, and its warm 16-span inside plan (B-spline, then Hermite–Simpson's
# 3.0 MB of stages) took 21.9 s of CPU at -O0 against 18.3 s at -O1 (2026-12-21, docs/planning.md,
# "Speed"): a cold plan saves 27 s for 20 % more on each warm one.
_LARGE_SOURCE_BYTES = 64_000
HUGE_SOURCE_BYTES = 2_000_000


def _optimization(source: str, unoptimized_above: int) -> str:
    if len(source) > unoptimized_above:
        return "-O0"
    return "-O1" if len(source) > _LARGE_SOURCE_BYTES else "-O2"


def _compiler() -> str | None:
    if os.environ.get("ZONETRAJ_NO_COMPILE") == "1":
        return None
    return os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")


def cached_library(key: str, make_source: Callable[[], str], unoptimized_above: int = HUGE_SOURCE_BYTES) -> Path | None:
    """The shared library named ``key`` in the cache, compiled from ``make_source()`` (called only
    when it is not there yet) and written atomically; None when compilation is off or fails.
    ``key`` must identify the source (a digest of it, or of what it is generated from);
    A source longer than ``unoptimized_above`` characters compiles at -O0 (below, at -O1 or -O2)."""
    return cached_libraries({key: make_source}, unoptimized_above)[key]


def cached_libraries(sources: dict[str, Callable[[], str]],
                     unoptimized_above: int = HUGE_SOURCE_BYTES) -> dict[str, Path | None]:
    """:func:`cached_library` for several keys at once: the missing sources are made here, one
    after the other (making one may be CasADi symbolic work, which is not thread-safe), each
    compiled as soon as it is made, one C compiler per core."""
    compiler = _compiler()
    if compiler is None:
        return dict.fromkeys(sources)
    tag = hashlib.sha256(compiler.encode()).hexdigest()[:8]
    paths = {key: cache_dir() / f"{key}_{tag}.so" for key in sources}
    libraries: dict[str, Path | None] = dict(paths)
    missing = {key: library for key, library in paths.items() if not library.exists()}
    if not missing:
        return libraries
    # The compiler runs outside the GIL: threads keep every core busy.
    with ThreadPoolExecutor(max_workers=min(len(missing), os.cpu_count() or 1)) as pool:
        builds = {}
        for key, library in missing.items():
            lock = _build_lock(library)
            try:
                if library.exists():  # another process built it while this one waited for the lock
                    _release(lock)
                    continue
                _log.info("generating and compiling %s (once; cached in %s)", key, library.parent)
                source = sources[key]()
            except BaseException:
                _release(lock)
                raise
            builds[key] = pool.submit(_build_and_release, lock, compiler, key, library, source, unoptimized_above)
        for key, build in builds.items():
            libraries[key] = build.result()
    return libraries


def _build_lock(library: Path) -> int | None:
    """A descriptor holding an exclusive lock on ``.NAME.lock`` beside ``library`` while it is
    made: processes needing the same library at once (test or Dask workers on one machine) wait
    for the first one's compiler instead of running their own. None when the cache cannot be
    written (each process then compiles its own, as below)."""
    try:
        library.parent.mkdir(parents=True, exist_ok=True)
        return open_locked(library.with_name(f".{library.name}.lock"), wait=True)
    except OSError:
        return None


def _release(lock: int | None) -> None:
    if lock is not None:
        os.close(lock)


def _build_and_release(lock: int | None, compiler: str, key: str, library: Path, source: str,
                       unoptimized_above: int) -> Path | None:
    try:
        return _build(compiler, key, library, source, unoptimized_above)
    finally:
        _release(lock)


def _build(compiler: str, key: str, library: Path, source: str, unoptimized_above: int) -> Path | None:
    """Compile ``source`` into ``library``, or into the same name in a temporary cache when
    ``library``'s folder cannot be written; the library, or None (with a warning) when the
    compiler fails or neither cache can be written."""
    try:
        return library if _compiled_into(compiler, key, library, source, unoptimized_above) else None
    except OSError as exc:
        if library.parent in _temporary_caches.values():
            _log.warning("cannot write the temporary cache %s either (%s); evaluating %s in CasADi's virtual "
                         "machine instead", library.parent, exc.strerror or exc, key)
            return None
        return _build(compiler, key, _temporary_cache(library.parent, exc) / library.name, source, unoptimized_above)


def _compiled_into(compiler: str, key: str, library: Path, source: str, unoptimized_above: int) -> bool:
    """Compile ``source`` into ``library``; False (with a warning) when the compiler fails,
    OSError when the cache cannot be written."""
    started = time.perf_counter()
    library.parent.mkdir(parents=True, exist_ok=True)
    # A private build directory beside the cache: processes and threads compiling the same key
    # at once never share a partial file, and the rename onto the cache name is atomic.
    with tempfile.TemporaryDirectory(dir=library.parent, prefix=".build-") as tmp:
        c_file = Path(tmp) / "source.c"
        c_file.write_text(source)
        partial = Path(tmp) / "lib.so"
        level = _optimization(source, unoptimized_above)
        done = subprocess.run([compiler, level, "-shared", "-fPIC", "-o", str(partial), str(c_file)],
                              capture_output=True, text=True)
        if done.returncode != 0:
            _log.warning("compiling %s failed (%s); evaluating it in CasADi's virtual machine instead",
                         key, (done.stderr.strip().splitlines() or ["no message"])[-1])
            return False
        os.replace(partial, library)  # never a half-written library
    _log.info("compiled %s (%d kB of C at %s) in %.1f s", key, len(source) // 1000, level,
              time.perf_counter() - started)
    return True


def generated_source(functions: list[ca.Function], name: str) -> str:
    """C source of ``functions`` (one file, no header) from CasADi's code generator."""
    with tempfile.TemporaryDirectory() as tmp:
        generator = ca.CodeGenerator(f"{name}.c", {"with_header": False, "casadi_int": "long long"})
        for function in functions:
            generator.add(function)
        generator.generate(tmp + os.sep)
        return (Path(tmp) / f"{name}.c").read_text()


def _batch_entry(function: ca.Function, entry: str) -> str:
    """C of ``entry``, a loop calling ``function`` at each of n_points (the calling convention of
    :class:`BatchEntry`)."""
    return _BATCH_TEMPLATE.format(entry=entry, name=function.name(), n_in=function.n_in(), n_out=function.n_out(),
                                  sz_arg=max(function.sz_arg(), 1), sz_res=max(function.sz_res(), 1),
                                  sz_iw=max(function.sz_iw(), 1), sz_w=max(function.sz_w(), 1))


def batch_source(functions: list[ca.Function], name: str) -> str:
    """C source of ``functions`` (dense inputs and outputs, distinct names), each with its batch
    entry ``<function name>_batch``: one library that :class:`BatchEntry` calls into."""
    return generated_source(functions, name) + "".join(_batch_entry(f, f"{f.name()}_batch") for f in functions)


class BatchEntry:
    """The batch entry point ``entry`` of a loaded library, evaluating the function ``name``:
    inputs (N, size) → outputs (N, size) (flat, CasADi's column-major order for matrices)."""

    def __init__(self, library: ctypes.CDLL, entry: str, name: str, in_sizes: list[int], out_sizes: list[int]) -> None:
        self._call = getattr(library, entry)
        self._call.restype = ctypes.c_int
        self._call.argtypes = [ctypes.c_longlong, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
        self.name = name
        self.out_sizes = out_sizes
        self._in_sz = _pointer((ctypes.c_longlong * len(in_sizes))(*in_sizes))
        self._out_sz = _pointer((ctypes.c_longlong * len(out_sizes))(*out_sizes))

    def raw(self, n_points: int | ctypes.c_longlong, input_pointers: ctypes.c_void_p | ctypes.Array,
            output_pointers: ctypes.c_void_p | ctypes.Array) -> None:
        """Evaluate at n_points given pointer tables to contiguous float64 buffers."""
        if self._call(n_points, input_pointers, self._in_sz, output_pointers, self._out_sz):
            raise FloatingPointError(f"{self.name} failed to evaluate")

    def __call__(self, *inputs: np.ndarray) -> list[np.ndarray]:
        """Outputs (N, size) at the N points of the C-contiguous float64 inputs (N, size)."""
        n_points = len(inputs[0])
        outputs = [np.empty((n_points, size)) for size in self.out_sizes]
        self.raw(n_points, (ctypes.c_void_p * len(inputs))(*[a.ctypes.data for a in inputs]),
                 (ctypes.c_void_p * len(outputs))(*[o.ctypes.data for o in outputs]))
        return outputs


def _compile(function: ca.Function) -> BatchEntry | None:
    """Generate, compile (cached) and load ``function`` with a batch loop; None without a compiler."""
    if _compiler() is None:
        return None
    source = generated_source([function], function.name()) + _batch_entry(function, "zt_batch")
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    library = cached_library(f"{function.name()}_{digest}", lambda: source)
    if library is None:
        return None
    in_sizes = [function.nnz_in(i) for i in range(function.n_in())]
    return BatchEntry(ctypes.CDLL(str(library)), "zt_batch", function.name(), in_sizes,
                      [function.nnz_out(i) for i in range(function.n_out())])


def _pointer(table: ctypes.Array) -> ctypes.c_void_p:
    """``table`` as a c_void_p (which keeps it alive): ctypes passes it ~0.4 µs faster per call
    than converting the array each time."""
    return ctypes.cast(table, ctypes.c_void_p)


_ONE_POINT = ctypes.c_longlong(1)


class _SingleCallBuffers:
    """Input and output arrays of one point, with the pointer tables the batch entry takes.
    A matrix output's buffer is a Fortran-ordered (rows, cols) array, CasADi's own layout, so
    a copy of it is the result (no reshaping per call)."""

    def __init__(self, in_sizes: list[int], out_shapes: list[tuple[int, int]],
                 vector_outputs: tuple[bool, ...]) -> None:
        self.inputs = [np.zeros(s) for s in in_sizes]
        self.outputs = [np.zeros(r * c) if vector else np.zeros((r, c), order="F")
                        for (r, c), vector in zip(out_shapes, vector_outputs)]
        self.input_pointers = _pointer((ctypes.c_void_p * len(self.inputs))(*[b.ctypes.data for b in self.inputs]))
        self.output_pointers = _pointer((ctypes.c_void_p * len(self.outputs))(*[b.ctypes.data for b in self.outputs]))


class NumericFunction:
    """A CasADi function of dense vector inputs, evaluated at one point or at a batch.

    Call with one array per input, each of shape (size,) for one point or (N, size) for N
    points (inputs may mix both: single points are broadcast). Outputs are returned with their
    matrix shape (rows, cols), or (rows,) for those flagged in ``vector_outputs`` (default:
    every column output), with a leading N axis for a batch.
    """

    def __init__(self, function: ca.Function, vector_outputs: tuple[bool, ...] | None = None) -> None:
        for i in range(function.n_in()):
            if function.size2_in(i) != 1:
                raise ValueError(f"input {i} of {function.name()} must be a column vector")
        inputs = function.mx_in()
        dense_outputs = [ca.densify(o) for o in function.call(inputs)]
        self.function = ca.Function(function.name(), inputs, dense_outputs).expand()
        self.in_sizes = [self.function.size1_in(i) for i in range(self.function.n_in())]
        self.out_shapes = [self.function.size_out(i) for i in range(self.function.n_out())]
        self.vector_outputs = vector_outputs or tuple(c == 1 for _, c in self.out_shapes)
        self._lib = _compile(self.function)
        self._threads = threading.local()

    @property
    def compiled(self) -> bool:
        """True when evaluation runs in compiled C, False on CasADi's virtual machine."""
        return self._lib is not None

    def _single_call_buffers(self) -> _SingleCallBuffers:
        # Preallocated buffers and pointer tables make a one-point call a few copies and one C call;
        # one set per thread, as the C call runs without the GIL.
        try:
            return self._threads.buffers
        except AttributeError:
            self._threads.buffers = _SingleCallBuffers(self.in_sizes, self.out_shapes, self.vector_outputs)
            return self._threads.buffers

    def __call__(self, *inputs: np.ndarray) -> tuple[np.ndarray, ...]:
        if self._lib is not None and len(inputs) == len(self.in_sizes):
            # One point given as arrays of the inputs' sizes, the common case (the planner, the
            # replay, the model's own calls): straight into the buffers, one C call, copies out.
            # Inlined (no helper calls): this path is ~1.5 µs, 0.5 of it ctypes' own call.
            try:
                buffers = self._threads.buffers
            except AttributeError:
                buffers = self._single_call_buffers()
            for x, buf in zip(inputs, buffers.inputs):
                if type(x) is not np.ndarray or x.shape != buf.shape:
                    break  # the general path below (the buffers are scratch space)
                buf[:] = x
            else:
                lib = self._lib
                if lib._call(_ONE_POINT, buffers.input_pointers, lib._in_sz, buffers.output_pointers, lib._out_sz):
                    raise FloatingPointError(f"{lib.name} failed to evaluate")
                return tuple([b.copy() for b in buffers.outputs])
        if len(inputs) != len(self.in_sizes):
            raise TypeError(f"{self.function.name()} takes {len(self.in_sizes)} inputs, got {len(inputs)}")
        arrays = [x if type(x) is np.ndarray and x.dtype == np.float64 else np.asarray(x, dtype=float)
                  for x in inputs]
        for a, size in zip(arrays, self.in_sizes):
            if a.ndim not in (1, 2) or a.shape[-1] != size:
                raise InputError(f"{self.function.name()}: an input of shape {a.shape} does not fit: give "
                                 f"({size},) for one point or (N, {size}) for N points")
        batch = [a.shape[0] for a in arrays if a.ndim == 2]
        if not batch:
            return self._call_single(arrays)
        n_points = batch[0]
        if any(b != n_points for b in batch):
            raise InputError(f"{self.function.name()}: batch sizes differ ({batch}): give every batched input "
                             "the same N, or single points (n,) that are broadcast")
        stacked = [np.ascontiguousarray(np.broadcast_to(a, (n_points, a.shape[-1]))) for a in arrays]
        return self._call_batch(stacked, n_points)

    def _shape(self, flat: np.ndarray, shape: tuple[int, int], vector: bool, lead: tuple[int, ...]) -> np.ndarray:
        rows, cols = shape
        if vector:
            return flat.reshape(*lead, rows * cols)
        # CasADi stores matrices column-major.
        return np.swapaxes(flat.reshape(*lead, cols, rows), -1, -2)

    def _call_single(self, arrays: list[np.ndarray]) -> tuple[np.ndarray, ...]:
        if self._lib is not None:
            return self(*[a.reshape(size) for a, size in zip(arrays, self.in_sizes)])  # the one-point path
        outs = self.function.call([ca.DM(a) for a in arrays])
        flats = [np.asarray(o.full()).ravel(order="F") for o in outs]
        return tuple(self._shape(f, s, v, ()) for f, s, v in zip(flats, self.out_shapes, self.vector_outputs))

    def _call_batch(self, arrays: list[np.ndarray], n_points: int) -> tuple[np.ndarray, ...]:
        if self._lib is None:
            mapped = self.function.map(n_points, "serial")
            outs = mapped.call([ca.DM(a.T) for a in arrays])
            flats = [np.asarray(o.full()).T.reshape(n_points, -1) for o in outs]
        else:
            flats = self._lib(*arrays)
        return tuple(self._shape(f, s, v, (n_points,))
                     for f, s, v in zip(flats, self.out_shapes, self.vector_outputs))
