"""``zonetraj check``: exit 0 for a good law, 1 with the failing check named, 2 for bad input."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.laws import toppra_law
from zonetraj.model import Limits
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def files(rpr3, tmp_path_factory):
    folder = tmp_path_factory.mktemp("check")
    analysis = analyze(rpr3)
    analysis.to_json(folder / "zone.json")
    path = np.linspace([0.5, -0.45, 0.0], [2.5, 0.45, 0.0], 3)  # along the zone's q3 = 0 band
    law = toppra_law(rpr3, path, Limits.for_robot(rpr3), zone=analysis.zone)
    law.to_csv(folder / "law.csv")
    return folder, law


def test_good_law_passes_with_zone_and_plot(files, capsys):
    folder, _ = files
    code = main(["check", "rpr3", str(folder / "law.csv"), "--zone", str(folder / "zone.json"),
                 "--plot", str(folder / "law.png")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "ok   zone" in out and "all checks passed" in out
    assert (folder / "law.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_violating_law_exits_1_naming_the_check(files, tmp_path, capsys):
    _, law = files
    fast = replace(law, limits=replace(law.limits, velocity=law.limits.velocity * 0.5))
    fast.to_csv(tmp_path / "law.csv")
    assert main(["check", "rpr3", str(tmp_path / "law.csv")]) == 1
    assert "FAIL velocity limits" in capsys.readouterr().out


def test_missing_file_is_a_one_line_error(tmp_path, capsys):
    assert main(["check", "rpr3", str(tmp_path / "none.csv")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "law file" in err and "not found" in err


def test_plan_with_timing_writes_a_law_that_check_accepts(files, tmp_path, capsys):
    folder, _ = files
    out = tmp_path / "plan"
    code = main(["plan", "rpr3", "--zone", str(folder / "zone.json"), "--start", "0.5,-0.45,0",
                 "--goal", "2.5,0.45,0", "--objective", "time", "--free-time", "--intervals", "20",
                 "--timing", "toppra", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    assert "toppra law:" in capsys.readouterr().out
    assert {"law.csv", "law.json", "law.png"} <= {p.name for p in out.iterdir()}
    assert main(["check", "rpr3", str(out / "law.csv"), "--zone", str(folder / "zone.json")]) == 0
