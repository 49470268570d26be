"""``zonetraj analyze``: outputs, and user errors as one line with exit status 2."""

from __future__ import annotations

import pytest

from zonetraj.cli import main
from zonetraj.zones import load_zone_analysis


def test_analyze_writes_zone_json_and_figures(tmp_path, capsys):
    out = tmp_path / "rpr3"
    assert main(["analyze", "rpr3", "--grid", "41", "--out", str(out)]) == 0
    analysis = load_zone_analysis(out / "zone.json")
    assert analysis.zone.combine == "union" and analysis.zone.grid.mask.shape == (41, 41)
    figures = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert {"zone.png", "extremal_lines.png", "surface_m11.png", "surface_k12.png"} <= set(figures)
    assert all((out / "figures" / f).stat().st_size > 10_000 for f in figures)
    captured = capsys.readouterr()
    assert "m23" in captured.out and "% of the workspace" in captured.out
    assert "extrema of m11" in captured.err  # progress on stderr


def test_score_with_weights_from_the_command_line(tmp_path):
    out = tmp_path / "score"
    assert main(["analyze", "rpr3", "--combine", "score", "--alpha", "0.4", "--weights", "m11=2,s21=1",
                 "--grid", "21", "--no-figures", "--out", str(out)]) == 0
    terms = {t.name: t.weight for t in load_zone_analysis(out / "zone.json").zone.terms}
    assert terms["m11"] == 2.0 and terms["s21"] == 1.0 and terms["m23"] == 0.0
    assert not (out / "figures").exists()


@pytest.mark.parametrize(("args", "message"), [
    (["--alpha", "0"], "alpha = 0.0 is outside (0, 1]"),
    (["--alpha", "1.2"], "outside (0, 1]"),
    (["--grid", "2"], "at least 3"),
    (["--combine", "intersection", "--alpha", "0.05"], "zone is empty"),
    (["--weights", "m11:2", "--combine", "score"], "is not NAME=NUMBER"),
    (["--measure", "gie", "--elements", "all"], "drop elements='all' (--elements all)"),
])
def test_user_errors_exit_2_with_one_line(tmp_path, capsys, args, message):
    assert main(["analyze", "rpr3", *args, "--no-figures", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("zonetraj: error: ") and message in err[-1]
    assert "Traceback" not in "\n".join(err)
    assert not (tmp_path / "x" / "zone.json").exists()


def test_missing_model_and_unknown_combination_exit_2(tmp_path, capsys):
    assert main(["analyze", str(tmp_path / "none.xml"), "--out", str(tmp_path)]) == 2
    assert "not found" in capsys.readouterr().err
    assert main(["analyze", "rpr3", "--combine", "mean", "--out", str(tmp_path)]) == 2  # argparse's check
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("zonetraj: error: zonetraj analyze: argument --combine: invalid "
                                                   "choice: 'mean'")


def test_a_zone_covering_most_of_the_workspace_is_warned_about_with_the_ways_out(tmp_path, capsys):
    assert main(["analyze", "rpr3", "--alpha", "1", "--grid", "21", "--no-figures", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert "100.00% of the workspace" in captured.out
    assert ("zonetraj: the zone covers 100.0% of the workspace (more than 60%), so it will hardly constrain a path; "
            "make it smaller with --share (e.g. --share 0.3), --alpha, --elements diagonal or --combine score"
            in captured.err)


def test_analyze_an_arm_whose_zone_has_one_joint(tmp_path):
    out = tmp_path / "planar2r"
    assert main(["analyze", "planar2r", "--grid", "51", "--out", str(out)]) == 0
    assert load_zone_analysis(out / "zone.json").zone.joints == [1]
    assert sorted(p.name for p in (out / "figures").glob("*.png")) == ["measures.png", "zone.png"]
