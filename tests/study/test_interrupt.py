"""Ctrl-C during a study stops it: the study does not record it as a failed step, and the
``run`` command exits 130 with one line and leaves no temporary files."""

from __future__ import annotations

import pytest

from tests.planning.interrupting import in_ipopt, in_planning_solve, in_toppra, raised_in, sigint_at
from zonetraj.cli import main
from zonetraj.planning import TranscriptionOptions
from zonetraj.study import StudyObserver, StudyOptions, default_endpoints, draw_pairs, run_study
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def zone(rpr3):
    return analyze(rpr3, grid=61).zone


@pytest.mark.parametrize("moment", [in_ipopt, in_toppra], ids=["planning", "timing"])
def test_ctrl_c_stops_a_study_instead_of_failing_a_step(rpr3, zone, moment):
    pairs = draw_pairs(rpr3, zone, 3, seed=1)
    steps = []

    class Steps(StudyObserver):
        def stage_started(self, pair, mode, stage):
            steps.append(("started", pair, mode, str(stage)))

        def stage_finished(self, pair, mode, stage, seconds):
            steps.append(("finished", pair, mode, str(stage)))

        def finished(self):
            steps.append(("study finished",))

    with sigint_at(moment) as record, pytest.raises(KeyboardInterrupt) as caught:
        run_study(rpr3, zone, pairs, pairs_source="test",
                  options=StudyOptions(transcription=TranscriptionOptions(intervals=20)),
                  observers=[Steps()])
    assert "sent" in record
    # Promptness as events: raised within the step interrupted (an IPOPT solve ends the interrupt
    # at its next iteration), and no step began after it.
    assert raised_in(caught, in_planning_solve if moment is in_ipopt else moment)
    # The first pair's stage was interrupted (told as ended), nothing ran on, the study was told its end.
    assert steps[-1] == ("study finished",)
    assert steps[-2][0] == "finished" and steps[-2][1:] == steps[-3][1:] and steps[-3][0] == "started"
    assert steps[-2][1] == pairs[0].name


def test_the_run_command_exits_130_with_one_line(tmp_path, capsys, rpr3, zone):
    start, goal = default_endpoints(rpr3, zone)
    out = tmp_path / "run"
    argv = ["run", "rpr3", "--grid", "61", "--start", ",".join(map(str, start)), "--goal",
            ",".join(map(str, goal)), "--intervals", "20", "--out", str(out)]
    with sigint_at(in_ipopt) as record:
        status = main(argv)
    assert "sent" in record
    assert status == 130
    assert capsys.readouterr().err.splitlines()[-1] == "zonetraj: interrupted"
    assert not list(out.rglob("*.tmp")) and not (out / "pairs").exists() and not (out / "report.md").exists()
