"""``zonetraj replay``: writes replay.json, replay.csv and replay.png; exit 1 with the failure
named when a law does not replay; one-line errors with status 2 for bad input."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from tests.replay.conftest import toppra
from zonetraj.cli import main
from zonetraj.model import load_robot
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def files(rpr3, tmp_path_factory):
    folder = tmp_path_factory.mktemp("replay")
    law = toppra(rpr3)
    law.to_csv(folder / "law.csv")
    analyze(rpr3, grid=41).to_json(folder / "zone.json")
    return folder, law


@pytest.mark.parametrize("mode", ["inverse", "track"])
def test_replay_writes_its_files_and_passes_a_good_law(files, tmp_path, capsys, mode):
    folder, law = files
    out = tmp_path / mode
    code = main(["replay", "rpr3", str(folder / "law.csv"), "--mode", mode, "--zone", str(folder / "zone.json"),
                 "--out", str(out)])
    printed = capsys.readouterr().out
    assert code == 0, printed
    assert printed.rstrip().endswith("replay within its tolerances") and "in the zone" in printed
    summary = json.loads((out / "replay.json").read_text())
    assert summary["mode"] == mode and summary["failures"] == [] and summary["law"] == str(folder / "law.csv")
    assert summary["metrics"]["energy_J"] == pytest.approx(law.energy_J, rel=1e-3)
    with (out / "replay.csv").open() as handle:
        rows = list(csv.reader(handle))
    assert rows[0][:4] == ["t", "q_ref1", "q_ref2", "q_ref3"] and rows[0][-1] == "tau3"
    reference = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(reference[:, 1:4], np.array([np.interp(reference[:, 0], law.t, law.q[:, j])
                                                            for j in range(3)]).T, atol=1e-6)
    assert (out / "replay.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_law_beyond_the_actuators_exits_1_naming_the_saturation(rpr3, tmp_path, capsys):
    toppra(rpr3, velocity=10.0, acceleration=100.0, effort=1.6 * rpr3.effort_limits).to_csv(tmp_path / "law.csv")
    assert main(["replay", "rpr3", str(tmp_path / "law.csv"), "--mode", "track", "--out", str(tmp_path / "out")]) == 1
    printed = capsys.readouterr().out
    assert "track replay: the actuators saturated for" in printed
    assert json.loads((tmp_path / "out" / "replay.json").read_text())["saturated_time_s"] > 0


def test_gains_from_the_command_line_reach_the_replay(files, tmp_path, capsys):
    folder, _ = files
    assert main(["replay", "rpr3", str(folder / "law.csv"), "--mode", "track", "--controller", "pd",
                 "--kp", "900,2000,300", "--kd", "40", "--timestep", "0.0005", "--out", str(tmp_path)]) == 0, \
        capsys.readouterr().out
    summary = json.loads((tmp_path / "replay.json").read_text())
    assert summary["controller"] == "pd" and summary["kp"] == [900, 2000, 300] and summary["kd"] == [40, 40, 40]
    assert summary["timestep_s"] == 0.0005


@pytest.mark.parametrize("extra, message", [
    (["--kp", "1,2"], "--kp has 2 values: give one, or one per joint (3)"),
    (["--mode", "track", "--kp", "x"], "--kp 'x' is not a comma-separated list of numbers"),
    (["--kp=-1"], "(--kp) must be finite and ≥ 0"),
])
def test_bad_options_are_one_line_errors(files, tmp_path, capsys, extra, message):
    folder, _ = files
    assert main(["replay", "rpr3", str(folder / "law.csv"), "--mode", "track", *extra, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_bad_inputs_are_one_line_errors_with_status_2(files, tmp_path, capsys):
    folder, _ = files
    planar = tmp_path / "planar"
    analyze(load_robot("planar2r"), grid=21).to_json(planar / "zone.json")
    cases = [(["replay", "rpr3", str(tmp_path / "none.csv")], "law file"),
             (["replay", "planar2r", str(folder / "law.csv")], "the law has 3 joints but planar2r has 2"),
             (["replay", "rpr3", str(folder / "law.csv"), "--zone", str(planar / "zone.json")],
              "is the zone of an arm with 2 joints, rpr3 has 3")]
    for argv, message in cases:
        assert main([*argv, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("zonetraj: error: ") and message in err, err
    assert not (tmp_path / "out").exists()  # nothing written
