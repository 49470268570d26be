"""ruff and mypy, as pyproject.toml configures them (the versions its test extra pins), find
nothing: ruff on the whole tree (package, scripts, tests, docs' scripts), mypy on the package."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from mypy import api

ROOT = Path(__file__).resolve().parents[2]


def test_ruff_finds_nothing():
    done = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--output-format", "concise", "."],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, f"ruff check found:\n{done.stdout}{done.stderr}"


def test_mypy_finds_nothing(tmp_path_factory, monkeypatch):
    """A cold cache of this session's own (about 15 s of CPU): nothing left from another run or
    another checkout can hide an error."""
    monkeypatch.chdir(ROOT)  # mypy finds the package here, not an installed copy
    cache = tmp_path_factory.mktemp("mypy_cache")
    stdout, stderr, status = api.run(["--config-file", str(ROOT / "pyproject.toml"), "--cache-dir", str(cache)])
    assert status == 0, f"mypy found:\n{stdout}{stderr}"
