"""A solve's iteration and CPU-time caps, and advice that matches each IPOPT status's cause."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.errors import InputError, SolverError
from zonetraj.model import Limits
from zonetraj.planning import PlanOptions, SolverOptions, TranscriptionOptions, plan

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
TRANSCRIPTION = TranscriptionOptions(intervals=30)
TINY_CAP_S = 0.02  # a few IPOPT iterations of rpr3 at 30 spans


def failure(rpr3, **options) -> SolverError:
    with pytest.raises(SolverError) as caught:
        plan(rpr3, START, GOAL, mode="free", duration_s=2.0,
             options=PlanOptions(transcription=TRANSCRIPTION, **options))
    return caught.value


def test_a_solve_stops_at_its_cpu_time_cap_with_that_status_and_advice(rpr3):
    error = failure(rpr3, solver=SolverOptions(max_cpu_time_s=TINY_CAP_S))
    assert error.status == "Maximum_CpuTime_Exceeded" and error.solver == "ipopt"
    assert "--max-cpu-time" in str(error) and "max_cpu_time_s" in str(error)


def test_an_explicit_ipopt_max_cpu_time_wins_over_the_cap(rpr3):
    result = plan(rpr3, START, GOAL, mode="free", duration_s=2.0,
                  options=PlanOptions(transcription=TRANSCRIPTION,
                                      solver=SolverOptions(max_cpu_time_s=TINY_CAP_S, ipopt={"max_cpu_time": 600.0})))
    assert result.solver_status == "Solve_Succeeded"


@pytest.mark.parametrize("value", [0, -1.0, float("nan"), float("inf"), "3", True])
def test_a_cpu_time_cap_that_is_not_a_positive_number_is_refused(value):
    with pytest.raises(InputError, match="max_cpu_time_s"):
        SolverOptions(max_cpu_time_s=value)


@pytest.mark.parametrize("value", [0, -1, 2.5, "3", True])
def test_an_iteration_cap_that_is_not_a_positive_integer_is_refused(value):
    with pytest.raises(InputError, match="max_iterations"):
        SolverOptions(max_iterations=value)


@pytest.mark.parametrize("solver", [SolverOptions(max_iterations=3), SolverOptions(ipopt={"max_iter": 3})])
def test_running_out_of_iterations_advises_more_iterations(rpr3, solver):
    error = failure(rpr3, solver=solver)
    assert error.status == "Maximum_Iterations_Exceeded" and error.iterations == 3
    assert "--max-iterations" in str(error) and "max_iterations" in str(error) and "relax" not in str(error)


def test_an_infeasible_problem_advises_relaxing_the_limits_or_a_longer_duration(rpr3):
    error = failure(rpr3, limits=Limits.for_robot(rpr3, velocity=0.3))  # 2 rad of q1 in 2 s at 0.3 rad/s
    assert error.status == "Infeasible_Problem_Detected"
    assert "relax the limits" in str(error) and "lengthen the duration" in str(error)
    assert "--max-cpu-time" not in str(error) and "max_iterations" not in str(error)


def test_the_plan_command_reports_the_cap_in_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    status = main(["plan", "rpr3", "--mode", "free", "--start", ",".join(map(str, START)), "--goal",
                   ",".join(map(str, GOAL)), "--duration", "2", "--intervals", "30", "--max-iterations", "3",
                   "--out", str(out)])
    assert status == 1  # a failed solve, not bad input
    last = capsys.readouterr().err.splitlines()[-1]
    assert last.startswith("zonetraj: error: IPOPT failed (Maximum_Iterations_Exceeded)") and "--max-iterations" in last
    assert not out.exists() or not any(out.rglob("*"))
