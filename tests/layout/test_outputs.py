"""The layout's files for a one-candidate search: best_cell.toml reads back as the placed cell,
best_cell/ is the best candidate's full cell run, and report.html embeds its GIF (cycle.gif)
when MuJoCo can render, or says why not when rendering is forced off."""

from __future__ import annotations

import base64
import re

import numpy as np
import pytest

from zonetraj.cells.spec import read_cell
from zonetraj.layout.candidates import LayoutContext, assess, confirm_candidate, given_pose, placed_cell, rank_candidate
from zonetraj.layout.outputs import BEST_CELL, BEST_RUN, best_cell_text, write_layout
from zonetraj.layout.spec import read_layout

CELL = """name = "tiny"
takt_s = "minimum"
mode = "inside"
[arm]
model = "rpr3"
tool = "tool"
base_xyz = [0.02, 0.0, 0.0]
[points.home]
q = [0.7, -0.1, -1.7]
[points.pick]
xyz = [0.44, 0.26, 0.54]
[cycle]
moves = ["home", "pick", "home"]
[layout]
x = [0.0, 0.04]
y = [0.0, 0.0]
yaw = [0.0, 0.0]
shift_z = [0.0, 0.01]
grid = [1, 1, 1, 1, 1, 1]
budget = 1
points = 2
recheck = 0
confirm = 1
"""


def _layout_run(tmp_path, name):
    """The given placement ranked, run in full and written: (layout, its row, the output folder)."""
    path = tmp_path / "cell.toml"
    path.write_text(CELL, encoding="utf-8")
    layout = read_layout(path)
    context = LayoutContext.build(layout, tmp_path / "model.xml")
    row = dict(assess(context, given_pose(layout.cell)), source="given", on_grid=True)
    row.update(rank_candidate(context, row))
    folder = tmp_path / f"{name}.cell"
    row.update(confirm_candidate(layout, row, folder), cell_folder=str(folder))
    out = tmp_path / name
    write_layout(layout, [row], out)
    return layout, row, out


def _embedded_gifs(report: str) -> list[bytes]:
    return [base64.b64decode(data) for data in re.findall(r'src="data:image/gif;base64,([^"]+)"', report)]


@pytest.mark.slow  # a whole layout search or cell run
def test_the_report_embeds_the_best_cells_gif(tmp_path):
    layout, row, out = _layout_run(tmp_path, "rendered")
    if row["gif"] is not None and not row["gif"]["written"] and "no offscreen OpenGL" in row["gif"]["why_not"]:
        pytest.skip(row["gif"]["why_not"])  # no GL stack on this machine: the other test covers the report
    gif = (out / BEST_RUN / "cycle.gif").read_bytes()
    assert gif[:6] in (b"GIF87a", b"GIF89a")
    assert _embedded_gifs((out / "report.html").read_text(encoding="utf-8")) == [gif]
    assert (out / BEST_RUN / "cell.json").is_file()
    written = read_cell(out / BEST_CELL)
    placed = placed_cell(layout, given_pose(layout.cell))
    assert written.mounting == placed.mounting and written.points == placed.points


@pytest.mark.slow  # a whole layout search or cell run
def test_without_rendering_the_report_says_why(tmp_path, monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "no-such-backend")
    _, row, out = _layout_run(tmp_path, "unrendered")
    assert row["gif"]["written"] is False
    report = (out / "report.html").read_text(encoding="utf-8")
    assert not _embedded_gifs(report) and not (out / BEST_RUN / "cycle.gif").exists()
    assert f"No GIF of the best cell: {row['gif']['why_not']}" in report and "no-such-backend" in report


def test_best_cell_toml_carries_the_shift(tmp_path):
    path = tmp_path / "cell.toml"
    path.write_text(CELL, encoding="utf-8")
    layout = read_layout(path)
    pose = np.array([0.03, 0.0, 10.0, 0.0, 0.0, 0.01])
    (tmp_path / "best.toml").write_text(best_cell_text(CELL, placed_cell(layout, pose)), encoding="utf-8")
    written = read_cell(tmp_path / "best.toml")
    assert written.points["pick"].xyz == (0.44, 0.26, 0.54 + 0.01)
    assert written.points["home"] == layout.cell.points["home"]
    assert written.mounting.base_xyz == (0.03, 0.0, 0.0)
    assert written.mounting.base_rpy[2] == pytest.approx(np.radians(10.0), abs=1e-15)
