"""The same plan, byte for byte, on an idle machine and on one whose cores are all busy: the
solves are capped by IPOPT's iterations and CPU time, never by wall time."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from zonetraj.planning import PlanOptions, TranscriptionOptions, plan

START, GOAL = np.array([0.5, 0.3, 0.0]), np.array([2.5, -0.22, 1.5])
SPIN = "while True: pass"


def planned_bytes(rpr3, folder) -> bytes:
    result = plan(rpr3, START, GOAL, mode="free", duration_s=2.0,
                  options=PlanOptions(transcription=TranscriptionOptions(intervals=30)))
    result.write(folder)
    return (folder / "plan.json").read_bytes()


def test_a_plan_beside_cpu_burning_processes_is_the_plan_of_an_idle_machine(rpr3, tmp_path):
    idle = planned_bytes(rpr3, tmp_path / "idle")
    burners = [subprocess.Popen([sys.executable, "-c", SPIN]) for _ in range(os.cpu_count() or 1)]
    try:
        loaded = planned_bytes(rpr3, tmp_path / "loaded")
        assert all(burner.poll() is None for burner in burners)  # they were spinning throughout
    finally:
        for burner in burners:
            burner.kill()
            burner.wait()
    assert loaded == idle
