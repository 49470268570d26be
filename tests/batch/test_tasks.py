"""A batch task's digest, which decides whether a resumed study reuses a stored result: it
changes with every input, the contents of its model and zone files included."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from zonetraj.batch.tasks import Task

PASSIVE3 = Path(__file__).parents[1] / "data" / "passive3.xml"  # with joint damping


def make_task(tmp_path) -> Task:
    model, zone = tmp_path / "model.xml", tmp_path / "zone.json"
    model.write_text(PASSIVE3.read_text())
    zone.write_text('{"level": 0.1}\n')
    return Task(id="v-p01-inside", variant="v", pair="p01", mode="inside", model=str(model), zone=str(zone),
                start=(0.5, 0.3, 0.0), goal=(2.5, -0.22, 1.5), limits={}, duration_factor=2.0, duration_s=None,
                timings=("nlp",), representation="bspline", intervals=None, max_time_s=60.0, params=())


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
    assert dataclasses.replace(task, duration_factor=3.0).key != dataclasses.replace(task).key
