"""The `zonetraj` command: main job, model info, model generation, and one-line user errors."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from zonetraj.cli import main
from zonetraj.model import Limits, load_robot
from zonetraj.model.kinematics import point_function

DATA = Path(__file__).parents[1] / "data"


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


def test_version_is_the_installed_distributions(capsys):
    import importlib.metadata

    import zonetraj

    done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "--version"], capture_output=True, text=True)
    assert done.returncode == 0
    package = Path(zonetraj.__file__).resolve().parent
    assert done.stdout == f"zonetraj {importlib.metadata.version('zonetraj')} ({package})\n"


def test_version_from_a_source_tree_that_is_not_installed_reads_its_pyproject(monkeypatch):
    import importlib.metadata
    import tomllib

    import zonetraj
    import zonetraj.cli

    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "version", missing)
    pyproject = Path(zonetraj.__file__).resolve().parents[1] / "pyproject.toml"
    declared = tomllib.loads(pyproject.read_text())["project"]["version"]
    assert zonetraj.cli.version().startswith(f"zonetraj {declared} (source tree, not installed)")


def _numbers(text):
    return [float(v) for v in re.findall(r"[-+]?\d+\.\d+", text)]


def test_info_prints_every_limit_with_its_unit_and_source(rpr3, capsys):
    assert main(["info", "rpr3"]) == 0
    out = capsys.readouterr().out
    limits = Limits.for_robot(rpr3)
    rows = {line.split()[0]: line for line in out.split("limits (", 1)[1].splitlines()[2:2 + rpr3.n]}
    for j, joint in enumerate(rpr3.joints):
        slide = joint.type == "slide"
        row = rows[joint.name]
        lo, hi = joint.range
        assert f"[{lo:+.4f}, {hi:+.4f}] {'m' if slide else 'rad'} model" in row
        assert f"{limits.velocity[j]:.4g} {'m/s' if slide else 'rad/s'} default" in row
        assert f"{limits.acceleration[j]:.4g} {'m/s²' if slide else 'rad/s²'} default" in row
        assert f"{limits.jerk[j]:.4g} {'m/s³' if slide else 'rad/s³'} default" in row
        assert f"{limits.effort[j]:.4g} {'N' if slide else 'N·m'} model" in row


def test_info_of_a_urdf_names_its_limits_and_the_last_links_frame(capsys):
    robot = load_robot(DATA / "two_link.urdf")
    assert main(["info", str(DATA / "two_link.urdf")]) == 0
    out = capsys.readouterr().out
    for j, name in enumerate(robot.joint_names):
        row = next(line for line in out.split("limits (", 1)[1].splitlines() if line.split()[:1] == [name])
        assert row.count("URDF") == 3  # range, velocity, effort
        assert f"{robot.velocity_limits[j]:.4g} rad/s URDF" in row and f"{robot.effort_limits[j]:.4g} N·m URDF" in row
    assert "tool point 'fore' (frame of the last link 'fore'; no site 'tool')" in out and "sites: none" in out


def test_info_gives_the_tool_position_by_zonetraj_kinematics(rpr3, capsys):
    """The printed tool site (MuJoCo's forward kinematics) is where zonetraj's A matrices put it."""
    q = np.array([0.7, -0.3, 1.2])
    assert main(["info", "rpr3", "--q", "0.7,-0.3,1.2"]) == 0
    out = capsys.readouterr().out
    [tool_line] = [line for line in out.splitlines() if line.startswith("tool point 'tool' (site)")]
    printed = np.array(_numbers(tool_line.split("m:", 1)[1])).reshape(2, 3)
    point = point_function(rpr3, "tool")
    for at, shown in zip([np.zeros(3), q], printed):
        np.testing.assert_allclose(shown, np.asarray(point(at)[0]).ravel(), atol=5e-5)  # 4 decimals printed
    [site_row] = [line for line in out.splitlines() if line.split()[:2] == ["tool", "link3"]]
    np.testing.assert_allclose(np.array(_numbers(site_row)).reshape(2, 3), printed, atol=0)
