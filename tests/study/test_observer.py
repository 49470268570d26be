"""The study's observers: every stage told as it starts and ends, in order, with its wall time; the
default observer logs each stage; the stage times of timings.json are the ones the observers are
told."""

from __future__ import annotations

import dataclasses
import logging

import pytest

from zonetraj._core.clock import StageClock
from zonetraj.planning import MODES, TranscriptionOptions
from zonetraj.study import StageTimes, StudyObserver, StudyOptions, compare_modes, default_endpoints, run_study
from zonetraj.study.pairs import Pair

OPTIONS = StudyOptions(timings=("nlp",), transcription=TranscriptionOptions(intervals=12))
# Far too short a T: every plan fails, so its laws and replays never run.
FAILING = dataclasses.replace(OPTIONS, duration_s=0.02)


class Recorder(StudyObserver):
    def __init__(self) -> None:
        self.events: list[tuple] = []

    def started(self, total):
        self.events.append(("started", total))

    def stage_started(self, pair, mode, stage):
        self.events.append(("stage_started", pair, mode, str(stage)))

    def stage_finished(self, pair, mode, stage, seconds):
        assert seconds >= 0.0
        self.events.append(("stage_finished", pair, mode, str(stage), seconds, stage.kind))

    def skipped(self, pair, mode, count):
        self.events.append(("skipped", pair, mode, count))

    def finished(self):
        self.events.append(("finished",))


@pytest.fixture(scope="module")
def observed(planar2r, planar2r_zone):
    start, goal = default_endpoints(planar2r, planar2r_zone)
    recorder, clock = Recorder(), StageClock()
    study = run_study(planar2r, planar2r_zone, [Pair("p01", start, goal)], pairs_source="test", options=OPTIONS,
                      observers=[recorder, StageTimes(clock)])
    return study, recorder.events, clock


def test_every_stage_is_told_as_it_starts_and_ends_in_order(observed):
    study, events, _ = observed
    assert not study.failures, study.failures
    expected = [("p01", None, "duration")] + [("p01", mode, stage) for mode in MODES
                                              for stage in ("planning", "nlp law", "replay nlp")]
    assert events[0] == ("started", len(expected)) and events[-1] == ("finished",)
    stages = events[1:-1]
    assert [e[0] for e in stages] == ["stage_started", "stage_finished"] * len(expected)  # none nested
    assert [e[1:4] for e in stages[::2]] == expected
    assert [e[1:4] for e in stages[1::2]] == expected


def test_the_stage_times_are_the_seconds_the_observers_were_told(observed):
    _, events, clock = observed
    told: dict[str, float] = {}
    for *_, seconds, kind in (e for e in events if e[0] == "stage_finished"):
        kind = "planning" if kind == "duration" else kind  # timings.json counts finding T as planning
        told[kind] = told.get(kind, 0.0) + seconds
    assert clock.seconds.keys() == {"planning", "timing", "replay"}
    assert clock.seconds == pytest.approx(told, rel=1e-12)


def test_a_failed_plan_skips_its_stages_so_the_count_adds_up(planar2r, planar2r_zone):
    start, goal = default_endpoints(planar2r, planar2r_zone)
    recorder = Recorder()
    comparison = compare_modes(planar2r, planar2r_zone, start, goal, options=FAILING, observers=[recorder])
    assert comparison.failures
    total = recorder.events[0][1]
    ran = sum(1 for e in recorder.events if e[0] == "stage_finished")
    skipped = sum(e[3] for e in recorder.events if e[0] == "skipped")
    assert ran + skipped == total and skipped > 0
    assert all(e[1] is None for e in recorder.events if e[0] in ("stage_started", "skipped"))  # no pair name alone


def test_the_default_observer_logs_each_stage_at_info(planar2r, planar2r_zone, caplog):
    start, goal = default_endpoints(planar2r, planar2r_zone)
    with caplog.at_level(logging.INFO, logger="zonetraj.study"):
        compare_modes(planar2r, planar2r_zone, start, goal, options=FAILING)
    messages = [r.getMessage() for r in caplog.records if r.name == "zonetraj.study"]
    assert all(r.levelno == logging.INFO for r in caplog.records if r.name == "zonetraj.study")
    for mode in MODES:
        assert f"{mode}: planning (stage" in "\n".join(messages)
        assert any(m.startswith(f"{mode}: planning ended in ") for m in messages)
