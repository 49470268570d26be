"""The `zonetraj` command: main job, model info, model generation, and one-line user errors."""

from __future__ import annotations

import subprocess
import sys

import pytest

from zonetraj.cli import main
from zonetraj.model import load_robot


def test_info_prints_model_and_matrices_of_default_arm(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "robot 'rpr3': 3 joints" in out
    for label in ("M(q)", "S(q)", "K(q)", "G(q)"):
        assert label in out


@pytest.mark.slow
def test_info_loads_a_long_built_in_arm_by_name(capsys):
    assert main(["info", "chain7"]) == 0
    assert "robot 'chain7': 7 joints" in capsys.readouterr().out


def test_info_at_given_configuration(capsys):
    assert main(["info", "planar2r", "--q", "0.1,0.2"]) == 0
    assert "at q = [0.1 0.2]" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["info", "nothing.xml"], "model 'nothing.xml' not found"),
    (["info", "rpr3", "--q", "1,2"], "--q has 2 values but rpr3 has 3 joints"),
    (["info", "rpr3", "--q", "1,x,3"], "is not a comma-separated list of numbers"),
    (["info", "rpr3", "--q", "1,nan,3"], "must be finite numbers"),
    (["make-model", "rpr3", "--l3", "0", "--out", "x.xml"], "l3 = 0.0 must be a positive"),
])
def test_user_errors_are_one_line_with_status_2(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_make_model_writes_a_loadable_arm(tmp_path, capsys):
    out = tmp_path / "arm.xml"
    assert main(["make-model", "rpr3", "--l3", "0.7", "--payload", "2", "--out", str(out)]) == 0
    robot = load_robot(out)
    assert robot.links[2].mass == pytest.approx(2.0)
    assert robot.links[2].com[0] == pytest.approx(0.7)


def test_console_script_exit_status():
    done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "info", "missing.xml"], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.startswith("zonetraj: error: model 'missing.xml' not found")


@pytest.mark.slow
def test_compiling_on_a_cold_cache_is_announced_on_stderr(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ZONETRAJ_CACHE_DIR", str(tmp_path / "cache"))
    assert main(["info", "planar2r"]) == 0
    err = capsys.readouterr().err
    assert "zonetraj: generating and compiling" in err and "zonetraj: compiled" in err
