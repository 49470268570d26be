"""Output files and folders: atomic writes, and output folders replaced as a whole.

A file is written to a temporary name beside it (``.NAME.TOKEN.tmp``) and renamed onto it, so
no reader ever sees half a file. The temporary file is created with the umask's permissions and
held under an ``flock`` while it is written, so the next write to the same name removes only the
leftovers of killed writes (unlocked), never the temporary file of a write still under way in
another process. Text is encoded as UTF-8 with ``backslashreplace``: a path that is not UTF-8
(read by Python as lone surrogates) is written as ``\udcff`` instead of failing after the work.

An output folder (a command's ``--out``) is built in a temporary sibling (``.NAME.TOKEN.tmp/``)
and swapped in when the command ends, so it never holds files of an earlier run beside new ones,
and a run that fails before the end leaves the previous results untouched. A folder that holds
anything but a previous output of the same command is refused, never replaced. While a command
builds it, it holds an ``flock`` on ``.NAME.lock`` beside it: a second command into the same
folder is refused at once (it would otherwise delete the first's staging folder as a leftover,
or race it in the swap). A symbolic link as ``--out`` is followed: the output replaces the
link's target and the link stays (renaming the link would replace it by a folder, and a staging
folder beside the link could be on another file system than the target).

Figures are built with matplotlib's object API (``matplotlib.figure.Figure``), not pyplot: no
global figure registry or backend choice, so figures can be drawn headless and in several
threads at once (pyplot is not thread-safe), and importing zonetraj leaves the user's backend
alone.
"""

from __future__ import annotations

import contextlib
import fcntl
import io
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from zonetraj.errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _temporary_sibling(path: Path) -> Path:
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")


def _followed(path: Path) -> Path:
    """``path``, or the target of the symbolic link it is (links of links followed; a loop of
    links stays a link)."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def open_locked(path: Path, *, wait: bool) -> int:
    """A descriptor of the file ``path`` (created if absent, umask permissions) under an
    exclusive ``flock``; BlockingIOError when another open file holds it and ``wait`` is false."""
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX if wait else fcntl.LOCK_EX | fcntl.LOCK_NB)
            held = os.fstat(fd)
            current = os.stat(path)
        except FileNotFoundError:  # its holder removed the file as this opened it: take a new one
            os.close(fd)
            continue
        except BaseException:
            os.close(fd)
            raise
        if (held.st_dev, held.st_ino) == (current.st_dev, current.st_ino):
            return fd
        os.close(fd)  # locked a file removed meanwhile, and another took its name: try again


def _remove_leftovers(path: Path, *, folders: bool) -> None:
    """Delete the temporary files of ``path`` that killed writes left behind (those whose lock
    no live writer holds) and, with ``folders`` (only under the folder's lock), its temporary
    folders."""
    for stale in path.parent.glob(f".{path.name}.*.tmp"):
        if stale.is_dir() and not stale.is_symlink():
            if folders:
                shutil.rmtree(stale, ignore_errors=True)
            continue
        try:
            fd = os.open(stale, os.O_RDONLY | os.O_NOFOLLOW)
        except OSError:
            continue  # gone already, or not a leftover of ours
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            stale.unlink(missing_ok=True)
        except BlockingIOError:
            pass  # a write under way in another process
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` for the block to write (an empty file, locked against
    other processes' clean-up); renamed onto ``path`` when the block ends without an exception,
    deleted otherwise. Follows ``path`` if it is a symbolic link (the link's target is
    written), creates the parent folder and removes temporary files of earlier killed writes
    to ``path``. An OSError of the block without a file name (a ``write`` on a full disk), or
    naming the temporary file, names ``path`` instead: what could not be written."""
    path = _followed(Path(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_leftovers(path, folders=False)
    tmp = _temporary_sibling(path)
    fd = open_locked(tmp, wait=True)
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as exc:
        if exc.filename in (None, str(tmp)):
            exc.filename = str(path)
        raise
    finally:
        tmp.unlink(missing_ok=True)
        os.close(fd)


def write_atomically(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8; a lone surrogate, a path that is not UTF-8, as ``\\udcNN``) to
    ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8", errors="backslashreplace")
    return Path(path)


def write_bytes_atomically(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def check_output_file(path: str | Path, what: str) -> Path:
    """``path`` as a file that can be written (the target of a symbolic link): not a folder, its
    parent a folder or creatable.

    Raises:
        InputError: naming ``what`` (e.g. ``"--out"``), the problem and the fix.
    """
    path = _followed(Path(path))
    _refuse_a_loop(path, what)
    if path.is_dir():
        raise InputError(f"{what} {path} is a folder: give a file name")
    _check_creatable(path.parent, what, path)
    return path


def check_output_folder(path: str | Path, what: str, marker: str) -> Path:
    """``path`` (the target of a symbolic link) as an output folder a command may replace:
    absent (and creatable), empty, or a previous output of the same command (it holds
    ``marker``, e.g. ``"plan.json"``).

    Raises:
        InputError: ``path`` is a file, cannot be created, or holds other files.
    """
    path = _followed(Path(path))
    _refuse_a_loop(path, what)
    if path.is_dir():
        if any(path.iterdir()) and not (path / marker).is_file():
            raise InputError(f"{what} {path} is a folder with other files in it (no {marker}), which would be "
                             "replaced: give a new or empty folder")
        return path
    if path.exists():
        raise InputError(f"{what} {path} is a file: give a folder name")
    _check_creatable(path.parent, what, path)
    return path


def _refuse_a_loop(path: Path, what: str) -> None:
    if path.is_symlink():  # still a link once followed: the links loop
        raise InputError(f"{what} {path} is a symbolic link that loops: give a folder or a link to one")


def _check_creatable(folder: Path, what: str, target: Path) -> None:
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"{what} {target}: {existing} is a file, not a folder: give a path in a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{what} {target}: cannot write in {existing} (permission denied): give a writable place")


@contextlib.contextmanager
def _writing(path: Path, what: str) -> Iterator[None]:
    """Hold the lock of the output folder ``path`` (``.NAME.lock`` beside it, with this process's
    id) for the block; refuse when another command holds it."""
    lock = path.with_name(f".{path.name}.lock")
    try:
        fd = open_locked(lock, wait=False)
    except BlockingIOError:
        try:
            holder = f"pid {int(lock.read_text())}"
        except (OSError, ValueError):  # its holder has just finished, or not written its id yet
            holder = "pid unknown"
        raise InputError(f"{what} {path} is being written by another zonetraj command ({holder}); wait for it or "
                         f"choose another {what}") from None
    try:
        os.ftruncate(fd, 0)  # a killed command's lock file holds its id
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        lock.unlink(missing_ok=True)  # while held: whoever opened it meanwhile sees it gone and takes a new one
        os.close(fd)


@contextlib.contextmanager
def output_folder(path: str | Path, what: str, marker: str) -> Iterator[Path]:
    """A fresh temporary folder to write a command's output into, which replaces ``path`` (the
    target of a symbolic link) as a whole when the block ends without an exception (and is
    deleted otherwise).

    ``path`` is checked first (:func:`check_output_folder`), and again under its lock (module
    docstring), which the block holds: a second command into ``path`` meanwhile is refused
    with an InputError naming this one's process id. Temporary folders of earlier killed runs
    into ``path`` are removed. The swap is two renames: for a moment between them ``path`` is
    absent, never a mix of old and new files.
    """
    path = check_output_folder(path, what, marker)
    created = [parent for parent in path.parents if not parent.exists()]
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        with _writing(path, what):
            check_output_folder(path, what, marker)  # another command may have finished into it since
            _remove_leftovers(path, folders=True)
            staging = _temporary_sibling(path)
            staging.mkdir()  # mode 0o777 less the umask, as the folder itself would get
            try:
                yield staging
                if path.is_dir():
                    retired = _temporary_sibling(path)
                    path.rename(retired)
                    staging.rename(path)
                    shutil.rmtree(retired)
                else:
                    staging.rename(path)
            except BaseException as exc:
                shutil.rmtree(staging, ignore_errors=True)
                if isinstance(exc, OSError) and str(exc.filename).startswith(str(staging)):
                    exc.filename = str(path) + str(exc.filename)[len(str(staging)):]  # the name the user gave
                raise
    except BaseException:
        for parent in created:  # innermost first: a failed command leaves no empty folders behind
            with contextlib.suppress(OSError):
                parent.rmdir()
        raise


def png_bytes(fig: Figure) -> bytes:
    """``fig`` as PNG bytes, drawn as :func:`save_png` draws it (for embedding in a report)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    return buffer.getvalue()


def save_png(fig: Figure, path: str | Path) -> Path:
    """Write ``fig`` to ``path`` as a PNG atomically and return the path."""
    return write_bytes_atomically(path, png_bytes(fig))
