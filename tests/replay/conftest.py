"""Laws to replay: TOPPRA and the planner's own (NLP) law on rpr3 and on passive3."""

from __future__ import annotations

import numpy as np
import pytest

from tests.laws.ellipse_zone import CURVED
from zonetraj.laws import plan_law, toppra_law
from zonetraj.model import Limits
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan

START, GOAL = np.array([0.5, -0.3, -1.0]), np.array([2.5, 0.3, 1.0])


def toppra(robot, path=CURVED, **limits):
    return toppra_law(robot, path, Limits.for_robot(robot, **limits), gridpoints=200)


def nlp(robot, mode="free"):
    """The energy-optimal plan's own time law (IPOPT), T = 2 s, N = 20."""
    result = plan(robot, START, GOAL, mode=mode, objective="energy", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=20)))
    return plan_law(robot, result, "nlp")


@pytest.fixture(scope="session")
def rpr3_toppra(rpr3):
    """A time-optimal law on a curved path (q2 reverses at its middle)."""
    return toppra(rpr3)


@pytest.fixture(scope="session")
def passive3_toppra(passive3):
    return toppra(passive3)
