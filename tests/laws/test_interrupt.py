"""Ctrl-C during a TOPPRA run raises KeyboardInterrupt promptly, never a SolverError."""

from __future__ import annotations

import time

import numpy as np
import pytest

from tests.planning.interrupting import in_toppra, sigint_at
from zonetraj.laws import toppra_law

PATH = np.linspace([0.5, -0.2, -1.0], [2.5, 0.2, 1.0], 4)


def test_ctrl_c_during_toppra_raises_keyboard_interrupt_promptly(rpr3, limits):
    with sigint_at(in_toppra) as record, pytest.raises(KeyboardInterrupt):
        toppra_law(rpr3, PATH, limits, gridpoints=4000)
    assert time.perf_counter() - record["sent"] < 1.0
