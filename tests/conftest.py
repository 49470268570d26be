"""Shared fixtures: the built-in and test arms, loaded once per session."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest

from zonetraj.robot import MODELS_DIR, Robot, load_robot

ARMS = {"rpr3": "rpr3", "planar2r": MODELS_DIR / "planar2r.xml", "skew5": MODELS_DIR / "skew5.xml",
        "chain7": MODELS_DIR / "chain7.xml"}


@pytest.fixture(scope="session")
def rpr3() -> Robot:
    return load_robot("rpr3")


@pytest.fixture(scope="session", params=sorted(ARMS))
def arm(request) -> Robot:
    """Each test arm in turn: rpr3, a planar 2R, the awkward skew5 and the 7-joint chain7."""
    return load_robot(ARMS[request.param])
