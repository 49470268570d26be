"""A batch task's digest, which decides whether a resumed study reuses a stored result: it
changes with every input, the contents of its model and zone files and every setting of its
StudyOptions included."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from zonetraj.batch.tasks import Task
from zonetraj.model import Limits
from zonetraj.planning import SolverOptions, TranscriptionOptions
from zonetraj.study import StudyOptions

PASSIVE3 = Path(__file__).parents[1] / "data" / "passive3.xml"  # with joint damping
LIMITS = Limits(velocity=np.ones(3), acceleration=np.ones(3), jerk=np.full(3, np.inf), effort=np.ones(3))
# Per setting of StudyOptions, a value other than the task's: the digest must follow each.
CHANGED = {"timings": ("nlp", "toppra"), "transcription": TranscriptionOptions(intervals=20),
           "solver": SolverOptions(max_cpu_time_s=30.0), "limits": dataclasses.replace(LIMITS, effort=np.full(3, 2.0)),
           "duration_s": 2.0, "duration_factor": 3.0, "replay": False, "ruckig_tolerance": 1e-2,
           "from_free_joints": 3}


def make_task(tmp_path) -> Task:
    model, zone = tmp_path / "model.xml", tmp_path / "zone.json"
    model.write_text(PASSIVE3.read_text())
    zone.write_text('{"level": 0.1}\n')
    options = StudyOptions(timings=("nlp",), limits=LIMITS, solver=SolverOptions(max_cpu_time_s=60.0))
    return Task(id="v-p01-inside", variant="v", pair="p01", mode="inside", model=str(model), zone=str(zone),
                start=(0.5, 0.3, 0.0), goal=(2.5, -0.22, 1.5), options=options, params=())


def test_the_digest_is_the_same_for_the_same_inputs(tmp_path):
    assert make_task(tmp_path).key == make_task(tmp_path).key


def test_editing_the_model_file_changes_the_digest(tmp_path):
    """A damping edit in place: same path, other dynamics; a stale result must not be reused."""
    task = make_task(tmp_path)
    before = task.key
    model = tmp_path / "model.xml"
    text = model.read_text()
    assert 'damping="' in text
    model.write_text(text.replace('damping="', 'damping="1', 1))
    assert dataclasses.replace(task).key != before


def test_editing_the_zone_file_or_a_field_changes_the_digest(tmp_path):
    task = make_task(tmp_path)
    before = task.key
    (tmp_path / "zone.json").write_text('{"level": 0.2}\n')
    assert dataclasses.replace(task).key != before
    assert dataclasses.replace(task, start=(0.5, 0.3, 0.1)).key != dataclasses.replace(task).key


def test_the_changed_settings_cover_every_option():
    assert CHANGED.keys() == {f.name for f in dataclasses.fields(StudyOptions)}


@pytest.mark.parametrize("name", CHANGED)
def test_changing_any_setting_changes_the_digest(tmp_path, name):
    task = make_task(tmp_path)
    changed = dataclasses.replace(task, options=dataclasses.replace(task.options, **{name: CHANGED[name]}))
    assert changed.options.to_dict()[name] != task.options.to_dict()[name]  # a change indeed
    assert changed.key != task.key
