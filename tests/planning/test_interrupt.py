"""Ctrl-C during an IPOPT solve stops it: KeyboardInterrupt within a second, never a
SolverError (CasADi's own handling would end the solve as NonIpopt_Exception_Thrown), the
SIGINT handler restored, and the command line exits 130 with one line and writes nothing."""

from __future__ import annotations

import signal
import time

import numpy as np
import pytest

from tests.planning.interrupting import in_ipopt, sigint_at
from zonetraj.cli import main
from zonetraj.errors import SolverError
from zonetraj.planning import TranscriptionOptions, plan

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
TRANSCRIPTION = TranscriptionOptions(intervals=30)
# Ctrl-C to KeyboardInterrupt, s: an IPOPT iteration on rpr3 takes milliseconds.
PROMPT_S = 1.0


def free_plan(rpr3):
    return plan(rpr3, START, GOAL, mode="free", duration_s=2.0, transcription=TRANSCRIPTION)


def test_ctrl_c_during_a_solve_raises_keyboard_interrupt_promptly(rpr3):
    with sigint_at(in_ipopt) as record, pytest.raises(KeyboardInterrupt):
        free_plan(rpr3)
    assert time.perf_counter() - record["sent"] < PROMPT_S
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert free_plan(rpr3).solver_status == "Solve_Succeeded"  # no interrupt left pending


def test_a_loop_that_skips_solver_failures_still_stops_on_ctrl_c(rpr3):
    solved = []
    with sigint_at(in_ipopt), pytest.raises(KeyboardInterrupt):
        for _ in range(20):
            try:
                solved.append(free_plan(rpr3))
            except SolverError:
                continue
    assert len(solved) < 20


def test_the_plan_command_exits_130_with_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["plan", "rpr3", "--mode", "free", "--start", ",".join(map(str, START)), "--goal",
            ",".join(map(str, GOAL)), "--duration", "2", "--intervals", "30", "--out", str(out)]
    with sigint_at(in_ipopt) as record:
        status = main(argv)
    assert "sent" in record
    assert status == 130
    assert capsys.readouterr().err.splitlines()[-1] == "zonetraj: interrupted"
    assert not out.exists() or not any(out.rglob("*"))
