"""`zonetraj export`: writes the law's JointTrajectory (status 0), and refuses bad input with one
line and status 2, writing nothing."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
import yaml

from zonetraj.cli import main
from zonetraj.laws import joint_trajectory, load_law

VERSION_1 = Path(__file__).parents[1] / "data" / "law_v1.csv"


@pytest.fixture
def law_file(tmp_path, rpr3):
    """law.csv + law.json of rpr3 (format version 2) in a folder of its own."""
    folder = tmp_path / "law"
    folder.mkdir()
    replace(load_law(VERSION_1), joint_names=rpr3.joint_names, robot_name=rpr3.name).to_csv(folder / "law.csv")
    return folder / "law.csv"


@pytest.mark.parametrize("name, parse, dt", [("trajectory.yaml", yaml.safe_load, None),
                                              ("trajectory.json", json.loads, None),
                                              ("trajectory.yml", yaml.safe_load, "0.002")])
def test_export_writes_the_message(law_file, tmp_path, capsys, name, parse, dt):
    out = tmp_path / "out" / name
    argv = ["export", str(law_file), "--format", "joint-trajectory", "--out", str(out)]
    assert main(argv + (["--dt", dt] if dt else [])) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    expected = joint_trajectory(load_law(law_file), None if dt is None else float(dt))
    assert parse(out.read_text(encoding="utf-8")) == expected


def test_a_version_1_file_exports_with_placeholder_names(tmp_path, capsys):
    shutil.copy(VERSION_1, tmp_path / "law.csv")
    shutil.copy(VERSION_1.with_suffix(".json"), tmp_path / "law.json")
    assert main(["export", str(tmp_path / "law.csv"), "--out", str(tmp_path / "t.json")]) == 0
    assert "names no joints" in capsys.readouterr().out
    assert json.loads((tmp_path / "t.json").read_text())["joint_names"] == ["joint1", "joint2", "joint3"]


def _corrupt(law_file: Path) -> Path:
    law_file.write_text(law_file.read_text().replace(",", ";", 3))
    return law_file


@pytest.mark.parametrize("argv, message", [
    (lambda law, out: [str(law.with_name("none.csv")), "--out", str(out)], "not found"),
    (lambda law, out: [str(_corrupt(law)), "--out", str(out)], "line 1"),
    (lambda law, out: [str(law), "--out", str(out.with_suffix(".txt"))],
     "trajectory.txt: the file name must end in .yaml, .yml, .json"),
    (lambda law, out: [str(law), "--out", str(out), "--format", "csv"], "argument --format: invalid choice"),
    (lambda law, out: [str(law), "--out", str(out), "--dt", "0"], "argument --dt: 0 must be a positive number"),
    (lambda law, out: [str(law), "--out", str(out), "--dt", "fast"], "argument --dt: 'fast' is not a number"),
    (lambda law, out: [str(law), "--out", str(out), "--dt", "5"], "dt = 5.0 s must be in"),
    (lambda law, out: [str(law), "--out", str(law.parent)], "is a folder: give a file name"),
    (lambda law, out: [str(law)], "the following arguments are required: --out"),
])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(law_file, tmp_path, capsys, argv, message):
    out = tmp_path / "out" / "trajectory.yaml"
    before = sorted(tmp_path.rglob("*"))
    assert main(["export", *argv(law_file, out)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith("zonetraj: error: ") and message in err, err
    assert sorted(tmp_path.rglob("*")) == before
