"""The documented runs: README.md, docs/study.md and docs/laws.md print what the runs recorded in
docs/runs/ give (exactly, quick: computed from the recorded files by the same code), and a fresh
run on this machine agrees with the record within measured tolerances (slow for the default
study; the plans of the smoothed-path table are quick).

The tolerances: the same code and inputs give the same counts but other local optima, in the
3rd–4th digit of the medians, on another CPU or BLAS thread count (docs/runs/README.md gives the
measurements they were set from)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.documented import ROOT, assert_as_printed, bullets_after, markdown_table, numbers, record_runs, value_of
from zonetraj.laws import interpolate_path, toppra_timing
from zonetraj.laws.interpolation import MIN_SPACING_FRACTION
from zonetraj.study import (
    StudyOptions,
    StudySummary,
    compare_modes,
    default_endpoints,
    read_metrics,
    summarize,
    verdicts,
)

DOCUMENTS = ("README.md", "docs/study.md")
# The line above each document's verdict list and the header of its per-mode table.
VERDICTS = "The verdict of `zonetraj run`"
TABLE = "| mode | pairs | energy at T, J: median (IQR) |"
RECORDS = record_runs()
# A fresh default study against the record (docs/runs/README.md: measured largest differences
# between machines and thread counts, with margin): counts of pairs within one, medians and
# quartiles of energies, durations and ratios within this relative difference, times in the
# zone (fractions) within this absolute one.
COUNT_SLACK = 1
STUDY_RTOL = 0.05
ZONE_TIME_ATOL = 0.05
# The smoothed-path table's durations between fresh plans and the record: the plans are local
# optima of IPOPT (tol 1e-8), whose last bits differ between machines; TOPPRA's grid (4000
# points) resolves durations to ~1e-4 relative.
PATH_DURATION_RTOL = 0.02


# The fresh study runs the record's first pairs (`--pairs`: the first k pairs of a larger count are
# the k pairs of a smaller one, zonetraj.study.draw_pairs) and is compared with the record's rows of
# the same pairs: a third of the default study's 15 pairs, a third of its time.
FRESH_PAIRS = 5


def recorded_summary(pairs: int | None = None) -> StudySummary:
    """The recorded default study's summary, of its first ``pairs`` pairs (None: all)."""
    settings = json.loads((RECORDS.DEFAULT_RUN / "study.json").read_text())["settings"]
    rows = read_metrics(RECORDS.DEFAULT_RUN / "metrics.csv")
    if pairs is not None:
        first = list(dict.fromkeys(r["pair"] for r in rows))[:pairs]
        rows = [r for r in rows if r["pair"] in first]
    return summarize(rows, settings["zone"]["fraction"])


@pytest.fixture(scope="module")
def recorded():
    return recorded_summary()


def test_the_docs_are_what_record_runs_writes_from_the_records():
    """Every documented number of the recorded runs (verdicts, per-mode table, laws.md's two
    tables, the date, machine and versions above them) is what docs/runs/ gives."""
    for document, text in RECORDS.rewritten().items():
        assert (ROOT / document).read_text(encoding="utf-8") == text, \
            f"{document} is not what docs/runs/ gives: run python scripts/record_runs.py --docs-only"


def test_the_recorded_line_names_the_machine_and_versions_of_the_record():
    machine = json.loads(RECORDS.MACHINE.read_text())
    constraints = dict(line.split("==") for line in RECORDS.CONSTRAINTS.read_text().splitlines()
                       if line and not line.startswith("#"))
    assert constraints == machine["packages"] and {"numpy", "casadi", "mujoco"} <= set(constraints)
    for document in (*DOCUMENTS, "docs/laws.md"):
        text = " ".join((ROOT / document).read_text(encoding="utf-8").split())  # the lines joined
        assert machine["cpu"] in text and f"Python {machine['python']}" in text, document


@pytest.mark.parametrize("document", DOCUMENTS)
def test_the_documented_verdict_is_what_the_recorded_study_computes(recorded, document):
    assert bullets_after(document, VERDICTS) == verdicts(recorded)


@pytest.mark.parametrize("document", DOCUMENTS)
def test_the_documented_table_is_what_the_recorded_study_gives(recorded, document):
    table = markdown_table(document, TABLE)
    assert [line["mode"] for line in table] == [m.mode for m in recorded.modes]
    for line in table:
        mode = recorded.mode(line["mode"])
        columns = {"energy at T, J: median (IQR)": mode.energy_J, "toppra duration, s: median (IQR)":
                   mode.fast_duration_s}
        for title, spread in columns.items():
            printed = numbers(line[title])
            for value, text in zip((spread.median, spread.q1, spread.q3), printed, strict=True):
                assert_as_printed(value, text, f"{document} {mode.mode} {title}")
        assert int(line["lowest energy at T"]) == mode.lowest_energy
        assert_as_printed(100 * mode.zone_time.median, numbers(line["in zone at T: median"])[0], f"{mode.mode} zone")


def assert_spreads_agree(fresh, recorded, rtol, what):
    assert abs(fresh.count - recorded.count) <= COUNT_SLACK, what
    for name in ("median", "q1", "q3"):
        ours, theirs = getattr(fresh, name), getattr(recorded, name)
        assert ours == pytest.approx(theirs, rel=rtol), f"{what} {name}: fresh {ours:.6g}, recorded {theirs:.6g}"


def assert_studies_agree(fresh: StudySummary, recorded: StudySummary) -> None:
    """Two summaries of the same study agree within the module's measured tolerances."""
    assert (fresh.pairs, fresh.fast_timing) == (recorded.pairs, recorded.fast_timing)
    assert abs(fresh.failed_pairs - recorded.failed_pairs) <= COUNT_SLACK
    assert [m.mode for m in fresh.modes] == [m.mode for m in recorded.modes]
    for ours, theirs in zip(fresh.modes, recorded.modes):
        for name in ("energy_J", "fast_duration_s", "fast_energy_J"):
            assert_spreads_agree(getattr(ours, name), getattr(theirs, name), STUDY_RTOL, f"{ours.mode} {name}")
        assert ours.zone_time.median == pytest.approx(theirs.zone_time.median, abs=ZONE_TIME_ATOL), ours.mode
        for name in ("lowest_energy", "shortest", "failed_rows"):
            assert abs(getattr(ours, name) - getattr(theirs, name)) <= COUNT_SLACK, f"{ours.mode} {name}"
    for ours, theirs in zip([*fresh.energy_ratios, *fresh.duration_ratios],
                            [*recorded.energy_ratios, *recorded.duration_ratios], strict=True):
        assert ours.against == theirs.against
        for name in ("wins", "ties", "losses"):
            assert abs(getattr(ours, name) - getattr(theirs, name)) <= COUNT_SLACK, f"{ours.against} {name}"
        assert_spreads_agree(ours.ratio, theirs.ratio, STUDY_RTOL, f"inside/{ours.against}")
    assert_spreads_agree(fresh.timing_share, recorded.timing_share, STUDY_RTOL, "timing share")
    for name in ("free_zone_time", "naive_zone_time"):
        ours, theirs = getattr(fresh, name), getattr(recorded, name)
        assert abs(ours.count - theirs.count) <= COUNT_SLACK
        assert np.allclose([ours.median, ours.q1, ours.q3], [theirs.median, theirs.q1, theirs.q3],
                           atol=ZONE_TIME_ATOL), name
    # A grid point on the boundary may flip.
    assert fresh.zone_fraction == pytest.approx(recorded.zone_fraction, abs=1e-3)
    for name in ("free_is_inside", "model_agreeing", "saturated", "off_goal", "replayed"):
        assert abs(getattr(fresh, name) - getattr(recorded, name)) <= COUNT_SLACK, name


# The whole default study took 318 s and 683 s with the 2 cores shared by five other jobs
# (2026-12-21), about 140 s on an idle machine; its first FRESH_PAIRS pairs take a third of that.
@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_a_fresh_default_study_agrees_with_the_record(tmp_path):
    """README's first command, `zonetraj run` with every default, run as a user runs it (in a
    fresh process), on the record's first FRESH_PAIRS pairs and without its control regions: the
    zone's rows do not depend on them (each region draws its own pairs from its own seed; the
    zone's 150 rows came out byte-identical with and without controls, 2026-12-21), and the
    controls' rows are checked against the record by
    test_the_docs_are_what_record_runs_writes_from_the_records. A median or quartile moves by at
    most the largest change of one pair's value, however many pairs: the tolerances hold for the
    subset as for the whole study."""
    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "run", "--controls", "none",
                           "--pairs", str(FRESH_PAIRS), "--out", str(out)], capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr  # 1: a step failed, which the verdict reports
    zone_fraction = json.loads((out / "study.json").read_text())["settings"]["zone"]["fraction"]
    assert_studies_agree(summarize(read_metrics(out / "metrics.csv"), zone_fraction), recorded_summary(FRESH_PAIRS))


@pytest.fixture(scope="module")
def default_pair(rpr3, rpr3_zone):
    """The plans between rpr3's default endpoints at the default duration (no laws, no replays)."""
    start, goal = default_endpoints(rpr3, rpr3_zone)
    return compare_modes(rpr3, rpr3_zone, start, goal, options=StudyOptions(timings=(), replay=False))


def test_the_smoothed_path_table_of_laws_md_is_what_toppra_gives(rpr3, rpr3_zone, default_pair):
    """TOPPRA (margin 0, 4000 gridpoints) on each plan's smoothed path and on the spline through
    every waypoint, as scripts/examples/smoothed_paths.py prints them: fresh plans against the
    record (the table is the record's: test_the_docs_are_what_record_runs_writes_from_the_records)."""
    record = json.loads(RECORDS.SMOOTHED.read_text())["modes"]
    printed = {line["plan"].split()[0]: line for line in markdown_table("docs/laws.md", "| plan | kept |")}
    assert set(printed) <= set(record) == {r.mode for r in default_pair.results}
    for result in default_pair.results:
        mode, waypoints = result.mode, result.plan.path
        zone = rpr3_zone if mode == "inside" else None
        smoothed = interpolate_path(rpr3, waypoints, zone)
        every = interpolate_path(rpr3, waypoints, zone, spacing_fraction=0.0)
        durations = [toppra_timing(rpr3, path, default_pair.limits, gridpoints=4000, margin=0.0).duration_s
                     for path in (smoothed, every)]
        assert len(every.knots) == len(waypoints)
        # Whatever the plan: a dropped waypoint lies within MIN_SPACING_FRACTION of the path's length
        # of a kept one, which the spline passes through.
        distance = smoothed.waypoint_distance(waypoints)
        assert distance <= MIN_SPACING_FRACTION * np.linalg.norm(np.diff(waypoints, axis=0), axis=1).sum(), mode
        if (line := printed.get(mode)) and line["waypoint distance"].startswith("<"):  # an upper bound: a straight line
            assert distance < value_of(numbers(line["waypoint distance"])[0])[0], mode
        assert abs(len(smoothed.knots) - record[mode]["kept"]) <= 0.05 * record[mode]["kept"], mode
        assert durations == pytest.approx([record[mode]["smoothed_s"], record[mode]["every_waypoint_s"]],
                                          rel=PATH_DURATION_RTOL), mode
