"""``zonetraj plan``: files written, Cartesian endpoints, user errors without tracebacks."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.zones import analyze


@pytest.fixture(scope="module")
def zone_file(rpr3, tmp_path_factory):
    path = tmp_path_factory.mktemp("zone") / "zone.json"
    analyze(rpr3).to_json(path)
    return path


def test_plan_writes_json_csv_and_figure(zone_file, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["plan", "rpr3", "--zone", str(zone_file), "--start", "0,-0.2,-1", "--goal", "3,-0.2,1",
                 "--duration", "2", "--intervals", "20", "--out", str(out)])
    assert code == 0
    data = json.loads((out / "plan.json").read_text())
    for field in ("mode", "objective", "objective_value", "energy_J", "solver", "max_violation", "violations",
                  "time_law", "path", "motion", "duration_s", "zone_time_fraction"):
        assert field in data
    assert data["solver"]["status"] == "Solve_Succeeded" and data["solver"]["iterations"] > 0
    assert data["solver"]["representation"] == data["motion"]["representation"] == "bspline"
    assert len(data["motion"]["control_points"]) == 20 + 3  # 20 knot spans of a cubic
    assert len(data["time_law"]["t"]) == 41 and np.shape(data["time_law"]["tau"]) == (41, 3)
    table = np.loadtxt(out / "path.csv", delimiter=",", skiprows=1)
    assert table.shape == (201, 1 + 4 * 3)
    np.testing.assert_allclose(table[-1, 1:4], [3, -0.2, 1], atol=1e-9)
    assert (out / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob(".*"))  # no temporary files left behind
    assert "inside / energy" in capsys.readouterr().out


def test_both_starts_are_run_when_asked(zone_file, tmp_path):
    """--starts direct,coarse: the plan says which start won and the other's objective (the
    default's direct start alone says neither)."""
    code = main(["plan", "rpr3", "--zone", str(zone_file), "--start", "0,-0.2,-1", "--goal", "3,-0.2,1",
                 "--duration", "2", "--intervals", "20", "--starts", "direct,coarse", "--out", str(tmp_path)])
    assert code == 0
    start_from = json.loads((tmp_path / "plan.json").read_text())["solver"]["start_from"]
    assert "of two starts" in start_from, start_from


def test_cartesian_endpoints_are_solved_and_reported(zone_file, tmp_path, capsys):
    # the tool at q = (0.7, -0.3, 1.2), whose other elbow solution lies in the zone
    code = main(["plan", "rpr3", "--zone", str(zone_file), "--start-xyz", "0.291542,0.245562,1.466020",
                 "--site", "tool", "--goal", "3,-0.2,1", "--mode", "free", "--duration", "2",
                 "--intervals", "20", "--out", str(tmp_path)])
    assert code == 0
    err = capsys.readouterr().err
    assert "2 solution(s); chose the one inside the zone" in err
    start = json.loads((tmp_path / "plan.json").read_text())["start"]
    np.testing.assert_allclose(start, [0.7, 0.0624, np.pi - 1.2], atol=1e-3)


@pytest.mark.parametrize("arguments, message", [
    (["--start", "0,-0.2,-1", "--goal", "3,0.9,1", "--duration", "2"], "outside the joint box"),
    (["--start", "0,-0.2,nan", "--goal", "3,-0.2,1", "--duration", "2"], "finite"),
    (["--start-xyz", "3,0,1", "--site", "tool", "--goal", "3,-0.2,1", "--duration", "2"], "cannot reach"),
    (["--goal", "3,-0.2,1", "--duration", "2"], "exactly one of --start"),
    (["--start", "0,-0.2,-1", "--goal", "3,-0.2,1", "--duration", "2", "--starts", "direct,warm"],
     "unknown start 'warm'"),
])
def test_user_errors_exit_2_with_one_line(zone_file, tmp_path, capsys, arguments, message):
    code = main(["plan", "rpr3", "--zone", str(zone_file), *arguments, "--out", str(tmp_path / "never")])
    assert code == 2
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if line.startswith("zonetraj: error:")]
    assert len(errors) == 1 and message in errors[0] and "Traceback" not in err
    assert not (tmp_path / "never").exists()


def test_zone_of_another_model_is_refused(rpr3, tmp_path, capsys):
    from zonetraj.model import load_robot

    other = tmp_path / "zone.json"
    analyze(load_robot("planar2r")).to_json(other)
    code = main(["plan", "rpr3", "--zone", str(other), "--start", "0,-0.2,-1", "--goal", "3,-0.2,1",
                 "--duration", "2", "--out", str(tmp_path / "never")])
    assert code == 2
    assert "was analyzed for model" in capsys.readouterr().err


def test_without_a_duration_the_plan_takes_the_studys_rule_and_says_so(rpr3, tmp_path, capsys):
    from zonetraj.model import Limits
    from zonetraj.study import pair_duration

    start, goal = np.array([0.0, -0.2, -1.0]), np.array([3.0, -0.2, 1.0])
    code = main(["plan", "rpr3", "--mode", "naive", "--start", "0,-0.2,-1", "--goal", "3,-0.2,1",
                 "--intervals", "20", "--out", str(tmp_path)])
    assert code == 0
    expected = pair_duration(rpr3, start, goal, Limits.for_robot(rpr3))
    [line] = [line for line in capsys.readouterr().err.splitlines() if "the study's rule" in line]
    assert f"T = {expected:.6g} s" in line and "2× the shortest T" in line
    assert json.loads((tmp_path / "plan.json").read_text())["duration_s"] == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("arguments, flag", [
    (["--mode", "inside"], "--zone DIR/zone.json"),
    (["--mode", "outside"], "--zone DIR/zone.json"),
    (["--mode", "line", "--representation", "hermite_simpson"], "--representation bspline"),
    (["--mode", "free", "--objective", "time", "--duration", "2"], "drop --duration"),
    (["--mode", "free", "--free-time"], "drop --free-time"),
    (["--mode", "free", "--velocity-limit", "1,0,1"], "--velocity-limit 1,0,1 must be positive"),
    (["--mode", "free", "--energy-weight", "-1"], "--energy-weight"),
])
def test_errors_the_planner_would_raise_name_the_cli_flag(tmp_path, capsys, arguments, flag):
    code = main(["plan", "rpr3", "--start", "0,-0.2,-1", "--goal", "3,-0.2,1", *arguments,
                 "--out", str(tmp_path / "never")])
    assert code == 2
    err = capsys.readouterr().err
    [error] = [line for line in err.splitlines() if line.startswith("zonetraj: error:")]
    assert flag in error and "Traceback" not in err
    for python_advice in ("zone=", "duration_s", "SolverOptions(", "limits.", "load_zone", "representation '"):
        assert python_advice not in error
    assert not (tmp_path / "never").exists()


def test_a_failed_law_leaves_the_plan_written_and_exits_1(zone_file, tmp_path, capsys, monkeypatch):
    from zonetraj.laws import from_plans

    # The law made against a hundredth of the plan's velocity limits: its own check fails, for real.
    made = from_plans.nlp_law
    monkeypatch.setattr(from_plans, "nlp_law", lambda robot, plan, limits, **kw: made(
        robot, plan, dataclasses.replace(limits, velocity=limits.velocity / 100), **kw))
    out = tmp_path / "out"
    code = main(["plan", "rpr3", "--zone", str(zone_file), "--start", "0,-0.2,-1", "--goal", "3,-0.2,1",
                 "--duration", "2", "--intervals", "20", "--timing", "nlp", "--out", str(out)])
    assert code == 1
    assert json.loads((out / "plan.json").read_text())["solver"]["status"] == "Solve_Succeeded"
    assert not (out / "law.csv").exists()
    last = capsys.readouterr().err.splitlines()[-1]
    assert last.startswith("zonetraj: the nlp law failed, none written: ") and "FAIL velocity limits" in last
    worst = float(last.split("worst ")[1].split()[0])
    assert worst > 1 + 1e-6 and "(bound 1.000001)" in last
