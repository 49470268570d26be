"""`zonetraj cell`: bad input is one line and status 2 with nothing written; the rpr3 example
runs end to end (few front points) into a closed, replayed cycle with every file."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.laws import load_law

EXAMPLE = Path(__file__).parents[2] / "models" / "cells" / "rpr3_pick_place.toml"


def _changed(tmp_path: Path, old: str, new: str) -> Path:
    text = EXAMPLE.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "cell.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


@pytest.mark.parametrize("make, extra, message", [
    (lambda tmp: _changed(tmp, 'mode = "inside"', 'mode = "around"'), [], "mode 'around' is not one of inside, free"),
    (lambda tmp: _changed(tmp, "xyz = [0.44, 0.26, 0.54]", "xyz = [3.0, 0.0, 0.0]"), [],
     "[points.pick] xyz: 'tool' cannot reach [3.0, 0.0, 0.0] m"),
    (lambda tmp: _changed(tmp, "q = [0.7, -0.1, -1.7]", "q = [0.7, -0.1]"), [], "[points.home] q must have 3 values"),
    (lambda tmp: _changed(tmp, "q = [0.7, -0.1, -1.7]", "q = [0.7, -0.9, -1.7]"), [],
     "joint 'q2' = -0.9 is outside its range"),
    (lambda tmp: _changed(tmp, "q = [0.7, -0.1, -1.7]", "q = [0.7, 0.45, 1.0]"), [],
     "[points.home] is not inside the zone"),
    (lambda tmp: _changed(tmp, "takt_s = 9.0", "takt_s = 2.0"), [], "takt 2 s is below the cycle's minimum"),
    (lambda tmp: EXAMPLE, ["--span", "1.01"], "--span 1.01 must exceed 1.05"),
    (lambda tmp: EXAMPLE, ["--recheck", "3"], "--recheck 3 must be at most --points 2"),
    (lambda tmp: tmp / "none.toml", [], "cannot read the cell file"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, make, extra, message):
    out = tmp_path / "out"
    assert main(["cell", str(make(tmp_path)), "--out", str(out), "--points", "2", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("zonetraj: error: ") and message in err[-1], err[-1]
    assert not out.exists()


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    """The rpr3 example run once, with few front points and no re-check, its figures and the mode comparison:
    (its folder, what it printed). About a minute of CPU: slow, the quick tier's cells are
    tests/cells/."""
    out = tmp_path_factory.mktemp("cell") / "cell"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        argv = ["cell", str(EXAMPLE), "--out", str(out), "--points", "2", "--recheck", "0", "--compare-modes"]
        assert main(argv) == 0
    return out, printed.getvalue()


@pytest.mark.slow
def test_the_rpr3_example_end_to_end(example):
    out, printed = example
    assert "ended where it started" in printed
    summary = json.loads((out / "cell.json").read_text())
    for name in ("pareto.csv", "cycle.csv", "cycle.json", "cycle.trajectory.yaml", "replay/replay.json"):
        assert (out / name).is_file(), name
    assert sorted(p.name for p in (out / "moves").glob("*.csv")) == [f"{m['name']}.csv" for m in summary["moves"]]
    law = load_law(out / "cycle.csv")
    assert np.array_equal(law.q[0], law.q[-1])
    strategies = summary["strategies"]
    takt = summary["takt"]["takt_s"]
    for strategy in strategies.values():  # every strategy fills the takt, to the laws' whole periods
        assert strategy["cycle_duration_s"] == pytest.approx(takt, abs=len(strategy["segments"]) * law.dt)
    assert law.duration_s == pytest.approx(strategies["energy_optimal"]["cycle_duration_s"])
    optimal = strategies["energy_optimal"]["cycle_energy_J"]
    assert optimal < strategies["speed_override"]["cycle_energy_J"]
    assert optimal < strategies["time_optimal_wait"]["cycle_energy_J"]
    assert summary["replay"]["closes"] and not summary["replay"]["failures"]
    assert max(summary["replay"]["closure_error"]) <= summary["replay"]["goal_tolerance"]
    rows = (out / "pareto.csv").read_text().splitlines()
    modes = [row.split(",")[1] for row in rows[1:]]  # the cell's mode and, compared, the other's
    assert rows[0] == "move,mode,duration_s,energy_J"
    assert modes.count("inside") == modes.count("free") == 2 * len(summary["moves"]) == len(modes) / 2


@pytest.mark.slow
def test_the_report_and_the_mode_comparison(example):
    out, _ = example
    summary = json.loads((out / "cell.json").read_text())
    assert summary["mode_comparison"]["run"] and summary["mode_comparison"]["mode"] == "free"
    html = (out / "report.html").read_text()
    for figure in ("gantt", "fronts", "energy", "tool_path"):
        assert (out / "figures" / f"{figure}.png").is_file()
    assert "The zone mode" in html and html.count("data:image/png;base64") >= 4
    assert summary["figures"]["gif"]["written"] == (out / "cycle.gif").is_file()
