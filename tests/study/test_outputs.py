"""Writing a study whose every step failed: the failures are rows and the report's list, and
every file is still written."""

from __future__ import annotations

import json

import pytest

from zonetraj.model import Limits, load_robot
from zonetraj.planning import MODES
from zonetraj.study import StudyOptions, draw_pairs, read_metrics, run_study
from zonetraj.study.outputs import write_study
from zonetraj.study.render import arm_model


@pytest.fixture(scope="module")
def failed(rpr3, rpr3_zone, tmp_path_factory):
    """Effort limits below gravity's: no straight line keeps them, so no pair gets a duration."""
    weak = Limits.for_robot(rpr3, effort=0.1)
    study = run_study(rpr3, rpr3_zone, draw_pairs(rpr3, rpr3_zone, 2, seed=1), pairs_source="drawn from seed 1",
                      options=StudyOptions(limits=weak))
    out = tmp_path_factory.mktemp("failed")
    return study, out, write_study(study, out)


def test_a_failed_pair_is_reported_not_dropped(failed):
    study, out, _ = failed
    rows = read_metrics(out / "metrics.csv")
    assert len(rows) == 2 * len(MODES) * 2
    assert all(r["failed_stage"] == "duration" and r["law"] is None and r["energy_J"] is None for r in rows)
    assert all(r["error"].startswith("the straight line stays beyond the limits") for r in rows)
    assert len(study.failures) == 2 * len(MODES)
    report = (out / "report.md").read_text()
    assert "2 of 2 pairs had a failed step" in report
    failures = report.split("## Failures")[1]
    assert failures.count("| duration |") == len(rows)
    assert json.loads((out / "study.json").read_text())["settings"]["durations_s"] == [None, None]


def test_every_file_is_written_and_nothing_half(failed):
    _, out, written = failed
    assert {p.relative_to(out).as_posix() for p in written} >= {"metrics.csv", "pairs.csv", "study.json",
                                                               "report.md", "report.html", "figures/distributions.png",
                                                               "figures/ratios.png"}
    assert all(p.is_file() for p in written)
    assert not list(out.rglob("*.tmp")) and not (out / "pairs").exists()


def test_the_video_shows_the_arm_as_loaded_a_urdf_with_its_gripper_locked():
    """The renderer's child process rebuilds the robot's own MuJoCo model — a URDF without its
    meshes (MuJoCo cannot open them), the gripper locked — not the raw file."""
    robot = load_robot("panda")
    assert robot.locked  # the fingers
    model = arm_model(robot.path, robot.locked)
    assert model.nq == model.nv == robot.n
    assert [model.joint(j).name for j in range(model.njnt)] == robot.joint_names
