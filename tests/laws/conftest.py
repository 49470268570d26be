"""Fixtures of the motion-law tests."""

from __future__ import annotations

import pytest

from zonetraj.model import Limits


@pytest.fixture(scope="module")
def limits(rpr3):
    """rpr3's default limits."""
    return Limits.for_robot(rpr3)
