"""``zonetraj check``: exit 0 for a good law, 1 with the failing check named, 2 for bad input."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.laws import MotionLaw, toppra_law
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


def test_violating_given_limits_exits_1_naming_the_check(files, capsys):
    folder, law = files
    half = ",".join(map(repr, (law.limits.velocity * 0.5).tolist()))
    assert main(["check", "rpr3", str(folder / "law.csv"), "--velocity-limit", half]) == 1
    out = capsys.readouterr().out
    assert "FAIL velocity limits" in out and "limits the model's, with --velocity-limit" in out


def test_the_limits_are_the_models_not_the_sidecars_which_differing_is_a_warning(rpr3, files, tmp_path, capsys):
    """A law at twice rpr3's velocity limits (the TOPPRA law run twice as fast: q̇ × 2, q̈ × 4,
    τ by inverse dynamics) whose sidecar claims 100× limits: it fails against the model's."""
    _, law = files
    model = Limits.for_robot(rpr3)
    claimed = Limits(**{kind: getattr(model, kind) * 100 for kind in ("velocity", "acceleration", "jerk", "effort")})
    fast = MotionLaw.from_samples(rpr3, (law.t / 2, law.q, 2 * law.qd, 4 * law.qdd), method=law.method,
                                  limits=claimed)
    assert fast.check(rpr3, claimed).ok  # within what its sidecar says
    fast.to_csv(tmp_path / "law.csv")
    assert main(["check", "rpr3", str(tmp_path / "law.csv")]) == 1
    out = capsys.readouterr().out
    assert "FAIL velocity limits" in out and "limits the model's" in out
    warning = [line for line in out.splitlines() if line.startswith("warning: the sidecar's limits differ")]
    assert len(warning) == 1 and f"velocity q1 {100 * model.velocity[0]:.4g} vs {model.velocity[0]:.4g}" in warning[0]
    law.to_csv(tmp_path / "same.csv")  # the sidecar's limits are the model's: no warning
    assert main(["check", "rpr3", str(tmp_path / "same.csv")]) == 0
    assert "warning" not in capsys.readouterr().out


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
