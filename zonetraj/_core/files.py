"""Output files and folders: atomic writes, and output folders replaced as a whole.

A file is written to a temporary name beside it (``.NAME.TOKEN.tmp``) and renamed onto it, so
no reader ever sees half a file. The temporary file is created by its writer, with the umask's
permissions, so a killed process leaves at most a partly written one, never a hidden empty
placeholder; the next write to the same name removes such leftovers.

An output folder (a command's ``--out``) is built in a temporary sibling (``.NAME.TOKEN.tmp/``)
and swapped in when the command ends, so it never holds files of an earlier run beside new ones,
and a run that fails before the end leaves the previous results untouched. A folder that holds
anything but a previous output of the same command is refused, never replaced.

Figures are built with matplotlib's object API (``matplotlib.figure.Figure``), not pyplot: no
global figure registry or backend choice, so figures can be drawn headless and in several
threads at once (pyplot is not thread-safe), and importing zonetraj leaves the user's backend
alone.
"""

from __future__ import annotations

import contextlib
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


def _remove_leftovers(path: Path) -> None:
    """Delete the temporary siblings of ``path`` a killed process left behind."""
    for stale in path.parent.glob(f".{path.name}.*.tmp"):
        if stale.is_dir() and not stale.is_symlink():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            stale.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` for the block to write (it does not exist yet); renamed
    onto ``path`` when the block ends without an exception, deleted otherwise. Creates the
    parent folder and removes temporary files of earlier killed writes to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_leftovers(path)
    tmp = _temporary_sibling(path)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_atomically(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_bytes_atomically(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def check_output_file(path: str | Path, what: str) -> Path:
    """``path`` as a file that can be written: not a folder, its parent a folder or creatable.

    Raises:
        InputError: naming ``what`` (e.g. ``"--out"``), the problem and the fix.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{what} {path} is a folder: give a file name")
    _check_creatable(path.parent, what, path)
    return path


def check_output_folder(path: str | Path, what: str, marker: str) -> Path:
    """``path`` as an output folder a command may replace: absent (and creatable), empty, or a
    previous output of the same command (it holds ``marker``, e.g. ``"plan.json"``).

    Raises:
        InputError: ``path`` is a file, cannot be created, or holds other files.
    """
    path = Path(path)
    if path.is_dir():
        if any(path.iterdir()) and not (path / marker).is_file():
            raise InputError(f"{what} {path} is a folder with other files in it (no {marker}), which would be "
                             "replaced: give a new or empty folder")
        return path
    if path.exists() or path.is_symlink():
        raise InputError(f"{what} {path} is a file: give a folder name")
    _check_creatable(path.parent, what, path)
    return path


def _check_creatable(folder: Path, what: str, target: Path) -> None:
    existing = folder
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"{what} {target}: {existing} is a file, not a folder: give a path in a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{what} {target}: cannot write in {existing} (permission denied): give a writable place")


@contextlib.contextmanager
def output_folder(path: str | Path, what: str, marker: str) -> Iterator[Path]:
    """A fresh temporary folder to write a command's output into, which replaces ``path`` as a
    whole when the block ends without an exception (and is deleted otherwise).

    ``path`` is checked first (:func:`check_output_folder`); temporary folders of earlier
    killed runs into ``path`` are removed. The swap is two renames: for a moment between them
    ``path`` is absent, never a mix of old and new files.
    """
    path = check_output_folder(path, what, marker)
    created = [parent for parent in path.parents if not parent.exists()]
    path.parent.mkdir(parents=True, exist_ok=True)
    _remove_leftovers(path)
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
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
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
