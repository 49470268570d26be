"""Ctrl-C during an IPOPT solve stops it: IPOPT ends at the iteration after the signal with
User_Requested_Stop, KeyboardInterrupt follows, never a SolverError (CasADi's own handling would
end the solve as NonIpopt_Exception_Thrown), the SIGINT handler is restored, and the command line
exits 130 with one line and writes nothing."""

from __future__ import annotations

import signal

import numpy as np
import pytest

from tests.planning.interrupting import (
    in_ipopt,
    in_planning_solve,
    ipopt_iterations,
    last_ipopt_stats,
    raised_in,
    sigint_at,
)
from zonetraj.cli import main
from zonetraj.errors import SolverError
from zonetraj.planning import PlanOptions, TranscriptionOptions, plan

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
TRANSCRIPTION = TranscriptionOptions(intervals=30)


def free_plan(rpr3):
    return plan(rpr3, START, GOAL, mode="free", duration_s=2.0, options=PlanOptions(transcription=TRANSCRIPTION))


def test_ctrl_c_during_a_solve_stops_ipopt_at_its_next_iteration(rpr3, monkeypatch):
    """Promptness as events, whatever the machine's load: IPOPT's iteration callback saw the
    signal at the first iteration after it was sent (or the one under way), asked IPOPT to stop,
    and IPOPT stopped there."""
    iterations = ipopt_iterations(monkeypatch)
    with sigint_at(in_ipopt, snapshot=lambda: len(iterations)) as record, pytest.raises(KeyboardInterrupt) as caught:
        free_plan(rpr3)
    stats = last_ipopt_stats()
    assert stats["return_status"] == "User_Requested_Stop"
    assert raised_in(caught, in_planning_solve)
    assert True in iterations
    stopped_at = iterations.index(True)
    assert stopped_at == len(iterations) - 1  # IPOPT iterated no further
    assert record["sent"] <= stopped_at <= record["sent"] + 1
    assert stats["iter_count"] == stopped_at  # the callback's calls are iterations 0, 1, …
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
