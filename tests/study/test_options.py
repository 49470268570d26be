"""StudyOptions: a bad setting is one InputError line naming it when the options are made; one
mode without a T plans at the pair's own, as the comparison does; the study refuses to skip
its replays."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.model import Limits
from zonetraj.planning import TranscriptionOptions
from zonetraj.study import (
    StudyObserver,
    StudyOptions,
    compare_modes,
    default_endpoints,
    pair_duration,
    run_mode,
    run_study,
)

# (setting, bad value, words the one-line message must hold)
BAD = [
    ("timings", "nlp", "timings must be a tuple"),
    ("timings", ("nlp", "nlp"), "must be distinct values of"),
    ("timings", ("nlp", "spline"), "must be distinct values of"),
    ("transcription", {"intervals": 12}, "transcription must be a TranscriptionOptions"),
    ("solver", None, "solver must be a SolverOptions"),
    ("limits", {"effort": [1.0]}, "limits must be a Limits"),
    ("duration_s", 0.0, "duration_s = 0.0 must be a positive"),
    ("duration_s", 1e9, "duration_s = 1e+09 is larger than"),
    ("duration_factor", -2.0, "duration_factor = -2.0 must be a positive"),
    ("replay", "yes", "replay must be a bool"),
    ("ruckig_tolerance", float("inf"), "ruckig_tolerance = inf must be a positive finite number"),
    ("from_free_joints", 0, "from_free_joints = 0 must be an integer ≥ 1"),
    ("from_free_joints", 6.0, "from_free_joints must be an integer"),
]


@pytest.mark.parametrize("name, value, words", BAD, ids=[f"{name}={value!r}" for name, value, _ in BAD])
def test_a_bad_setting_is_one_line_naming_it(name, value, words):
    with pytest.raises(InputError) as caught:
        StudyOptions(**{name: value})
    message = str(caught.value)
    assert words in message and "\n" not in message


def test_a_list_of_timings_is_kept_as_a_tuple():
    assert StudyOptions(timings=["nlp"]).timings == ("nlp",)


def test_the_zone_modes_start_from_the_free_plan_on_arms_of_from_free_joints_or_more(rpr3):
    assert [StudyOptions(from_free_joints=k).from_free(rpr3) for k in (rpr3.n, rpr3.n + 1)] == [True, False]
    assert not StudyOptions(from_free_joints=None).from_free(rpr3)
    assert not StudyOptions().from_free(rpr3)  # the default rule leaves the 3-joint arms as they were


def test_to_dict_is_json_ready_and_keeps_the_limits(planar2r):
    limits = Limits.for_robot(planar2r, jerk=np.inf)
    data = json.loads(json.dumps(StudyOptions(limits=limits).to_dict(), allow_nan=False))
    assert data.keys() == {f.name for f in dataclasses.fields(StudyOptions)}
    assert Limits.from_dict(data["limits"]).to_dict() == limits.to_dict() and data["limits"]["jerk"][0] is None


class Stages(StudyObserver):
    def __init__(self) -> None:
        self.told: list[tuple] = []

    def stage_started(self, pair, mode, stage):
        self.told.append((pair, mode, stage.kind))


def test_one_mode_without_a_duration_plans_at_the_pairs_own(planar2r, planar2r_zone):
    """run_mode finds T as compare_modes does (the factor × the straight line's shortest) and
    tells it as the mode's first stage."""
    start, goal = default_endpoints(planar2r, planar2r_zone)
    options = StudyOptions(timings=(), replay=False, duration_factor=3.0,
                           transcription=TranscriptionOptions(intervals=12))
    stages = Stages()
    result = run_mode(planar2r, planar2r_zone, "naive", start, goal, options=options, observers=[stages])
    assert result.failure is None, result.failure
    expected = pair_duration(planar2r, start, goal, Limits.for_robot(planar2r), 3.0)
    assert result.plan.duration_s == pytest.approx(expected, rel=1e-12)
    assert stages.told == [(None, "naive", "duration"), (None, "naive", "planning")]
    comparison = compare_modes(planar2r, planar2r_zone, start, goal, options=options, observers=())
    assert comparison.duration_s == pytest.approx(expected, rel=1e-12)


def test_a_study_without_replays_is_refused(planar2r, planar2r_zone):
    with pytest.raises(InputError, match="run_study replays every law"):
        run_study(planar2r, planar2r_zone, [], pairs_source="test", options=StudyOptions(replay=False))
