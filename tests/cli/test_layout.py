"""`zonetraj layout`: bad input is one line and status 2 with nothing written; a tiny region
(two moves, three candidates ranked, the best and the given one run in full with 2-point
fronts) runs end to end into every file, and a rerun takes every task from the store."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.layout.spec import read_layout

TINY = """name = "tiny"
takt_s = 4.0
[arm]
model = "rpr3"
tool = "tool"
[points.home]
q = [0.7, -0.1, -1.7]
[points.pick]
xyz = [0.44, 0.26, 0.54]
[cycle]
moves = ["home", "pick", "home"]
dwell_s = 0.2
[layout]
x = [0.0, 0.05]
y = [0.0, 0.0]
yaw = [0.0, 0.0]
grid = [2, 1, 1]
budget = 3
confirm = 1
points = 2
recheck = 0
"""


def _cell(tmp_path: Path, old: str = "", new: str = "") -> Path:
    path = tmp_path / "tiny.toml"
    path.write_text(TINY.replace(old, new), encoding="utf-8")
    return path


@pytest.mark.parametrize("old, new, message", [
    ("budget = 3", "budget = 1", "[layout] budget: 1 is below the grid's 2 candidates"),
    ("x = [0.0, 0.05]", "x = [0.05, 0.0]", "[layout] x: [0.05, 0] has lo > hi"),
    ("[layout]", "[placement]", "unknown table or key 'placement'"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, old, new, message):
    out = tmp_path / "out"
    assert main(["layout", str(_cell(tmp_path, old, new)), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err
    assert not out.exists()


@pytest.mark.slow  # a whole layout search or cell run
def test_a_tiny_region_end_to_end(tmp_path, capsys):
    cell, out = _cell(tmp_path), tmp_path / "out"
    assert main(["layout", str(cell), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    summary = json.loads((out / "layout.json").read_text(encoding="utf-8"))
    with open(out / "layout.csv", newline="", encoding="utf-8") as handle:
        table = list(csv.DictReader(handle))
    rows = summary["rows"]
    assert len(table) == len(rows) >= 3
    assert [r["source"] for r in rows][:2] == ["given", "grid"]  # the given pose (0, 0, 0) is the grid's first
    assert sum(r["planned"] for r in rows) <= summary["budget"]
    assert any(r["source"] == "refine" for r in rows)  # the refinement got the budget's last plan
    energies = [float(r["cycle_energy_J"]) for r in table if r["cycle_energy_J"]]
    confirmed = [r for r in rows if r["confirmed_energy_J"] is not None]
    ranked_best = min(rows, key=lambda r: r["cycle_energy_J"] if r["cycle_energy_J"] is not None else np.inf)
    assert ranked_best in confirmed and rows[0] in confirmed and len(confirmed) <= 2  # the top 1 and the given
    best = summary["placements"]["best"]
    assert best["confirmed_energy_J"] == min(r["confirmed_energy_J"] for r in confirmed)
    placed = read_layout(out / "best_cell.toml").cell.mounting
    assert placed.base_xyz == pytest.approx((best["x"], best["y"], 0.0))
    assert placed.base_rpy == pytest.approx((0.0, 0.0, np.radians(best["yaw_deg"])))
    assert (out / "figures" / "heatmaps.png").stat().st_size > 0
    assert "data:image/png;base64" in (out / "report.html").read_text(encoding="utf-8")
    assert f"{best['confirmed_energy_J']:.4g} J by the full cell run" in printed
    assert (out / "best_cell" / "cell.json").is_file()
    assert all(c["count"] == len(energies) for c in summary["correlations"])
    attempts = sorted((tmp_path / "out.tasks" / "attempts").iterdir())
    assert len(attempts) == len(rows) + len(confirmed)  # one task per candidate, one per full run

    first = (out / "layout.csv").read_text(encoding="utf-8")  # a rerun takes every task from the store
    assert main(["layout", str(cell), "--out", str(out)]) == 0
    assert sorted((tmp_path / "out.tasks" / "attempts").iterdir()) == attempts  # nothing planned again
    assert (out / "layout.csv").read_text(encoding="utf-8") == first
