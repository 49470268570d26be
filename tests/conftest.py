"""Shared fixtures: the test arms and rpr3's default zone, built once per session.

Tests on the long arms (skew5, chain7) and tests that compile on a cold cache are marked
``slow``; ``python -m pytest -m "not slow"`` leaves them out."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest

from tests.profiles import PROFILE  # noqa: F401 — loads the Hypothesis profile before any test module
from zonetraj.model import Robot, load_robot
from zonetraj.zones import Zone, analyze

SHORT_ARMS = ("planar2r", "rpr3")
LONG_ARMS = ("chain7", "skew5")
# rpr3's links with armature, damping, springs and friction loss on every joint.
PASSIVE3 = Path(__file__).parent / "data" / "passive3.xml"


# The files that take longest (`python -m pytest --durations=0` on a cold cache, 2026-12-22: these
# fifteen were 1.2 of the suite's 1.7 thousand test-seconds before the cuts of that day), handed out
# first: xdist's --dist loadfile gives each worker the next file in collection order
# (--no-loadscope-reorder, pyproject.toml), so a long file collected last leaves one worker idle while
# the other finishes it. Longest processing first.
LONGEST_FIRST = ("tests/cli/test_panda.py", "tests/planning/test_guard.py", "tests/cli/test_run.py",
                 "tests/cli/test_cell.py", "tests/batch/test_runner.py", "tests/study/test_documented.py",
                 "tests/zones/test_selection.py", "tests/cli/test_layout.py", "tests/planning/test_chain7.py",
                 "tests/layout/test_outputs.py", "tests/core/test_lint.py", "tests/planning/test_planner.py",
                 "tests/laws/test_from_plans.py", "tests/layout/test_shift.py", "tests/zones/test_extrema.py")


def pytest_collection_modifyitems(config, items):
    """The files of LONGEST_FIRST first, in its order; the rest after them, in collection order."""
    rank = {name: index for index, name in enumerate(LONGEST_FIRST)}
    root = Path(config.rootpath)
    items.sort(key=lambda item: rank.get(Path(item.path).relative_to(root).as_posix(), len(rank)))


@pytest.fixture(scope="session", autouse=True)
def checkout_motor_table():
    """The motor table of this checkout's models/ (zonetraj.model.energy), not the installed
    package's: a worktree's tests see its own table."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr("zonetraj.model.energy.models_dir", lambda: Path(__file__).parents[1] / "models")
        yield


@pytest.fixture(scope="session")
def rpr3() -> Robot:
    return load_robot("rpr3")


@pytest.fixture(scope="session")
def rpr3_zone(rpr3) -> Zone:
    """rpr3's zone with the analysis defaults (union, α = 0.1, grid 101)."""
    return analyze(rpr3).zone


@pytest.fixture(scope="session")
def passive3() -> Robot:
    return load_robot(PASSIVE3)


@pytest.fixture(scope="session")
def planar2r() -> Robot:
    return load_robot("planar2r")


@pytest.fixture(scope="session")
def planar2r_zone(planar2r) -> Zone:
    """planar2r's zone with the analysis defaults: bands in the elbow angle."""
    return analyze(planar2r).zone


@pytest.fixture(scope="session",
                params=[*SHORT_ARMS, *(pytest.param(name, marks=pytest.mark.slow) for name in LONG_ARMS)])
def arm(request) -> Robot:
    """Each test arm in turn: rpr3, a planar 2R, and (slow) the awkward skew5 and the 7-joint chain7."""
    return load_robot(request.param)
