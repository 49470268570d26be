"""``zonetraj run``: the main job on the paper's arm, and its user errors."""

from __future__ import annotations

import json

from zonetraj.cli import main
from zonetraj.planning import MODES


def test_run_writes_the_whole_pipeline(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "--grid", "41", "--intervals", "20", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for mode in MODES:
        assert (out / mode / "plan.json").is_file() and (out / mode / "law.csv").is_file()
        assert mode in printed
    report = json.loads((out / "comparison.json").read_text())
    assert [m["mode"] for m in report["modes"]] == list(MODES)
    assert (out / "zone.json").is_file() and (out / "comparison.png").stat().st_size > 10_000
    assert any((out / "figures").glob("*.png"))


def test_run_rejects_a_bad_start(tmp_path, capsys):
    assert main(["run", "--start", "1,2", "--out", str(tmp_path / "x")]) == 2
    assert "--start has 2 values but rpr3 has 3 joints" in capsys.readouterr().err
