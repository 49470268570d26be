"""Ctrl-C during a TOPPRA run raises KeyboardInterrupt promptly (inside TOPPRA, before it
ends), never a SolverError."""

from __future__ import annotations

import numpy as np
import pytest

from tests.planning.interrupting import in_toppra, raised_in, sigint_at
from zonetraj.laws import toppra_law

PATH = np.linspace([0.5, -0.2, -1.0], [2.5, 0.2, 1.0], 4)


def test_ctrl_c_during_toppra_raises_keyboard_interrupt_promptly(rpr3, limits):
    with sigint_at(in_toppra) as record, pytest.raises(KeyboardInterrupt) as caught:
        toppra_law(rpr3, PATH, limits, gridpoints=4000)
    assert "sent" in record
    assert raised_in(caught, in_toppra)  # promptness as an event: TOPPRA had not finished
