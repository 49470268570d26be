"""The default `zonetraj run` on rpr3 gives what README.md and docs/study.md print, and the plans
between rpr3's default endpoints give docs/laws.md's smoothed-path table."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.documented import assert_as_printed, bullets_after, markdown_table, numbers, value_of
from zonetraj.laws import interpolate_path, toppra_timing
from zonetraj.study import compare_modes, default_endpoints, read_metrics, summarize, verdicts

DOCUMENTS = ("README.md", "docs/study.md")
# The line above each document's verdict list and the header of its per-mode table.
VERDICTS = "The verdict of `zonetraj run`"
TABLE = "| mode | pairs | energy at T, J: median (IQR) |"


@pytest.fixture(scope="module")
def default_summary(tmp_path_factory):
    """The summary of README's first command, `zonetraj run` with every default, run as a user
    runs it: in a fresh process (rows as its metrics.csv holds them)."""
    out = tmp_path_factory.mktemp("default_run") / "out"
    done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "run", "--out", str(out)],
                          capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr  # 1: a step failed, which the verdict reports
    zone_fraction = json.loads((out / "study.json").read_text())["settings"]["zone"]["fraction"]
    return summarize(read_metrics(out / "metrics.csv"), zone_fraction)


@pytest.mark.slow
@pytest.mark.parametrize("document", DOCUMENTS)
def test_the_documented_verdict_is_what_the_default_study_computes(default_summary, document):
    assert bullets_after(document, VERDICTS) == verdicts(default_summary)


@pytest.mark.slow
@pytest.mark.parametrize("document", DOCUMENTS)
def test_the_documented_table_is_what_the_default_study_gives(default_summary, document):
    table = markdown_table(document, TABLE)
    assert [line["mode"] for line in table] == [m.mode for m in default_summary.modes]
    for line in table:
        mode = default_summary.mode(line["mode"])
        columns = {"energy at T, J: median (IQR)": mode.energy_J, "toppra duration, s: median (IQR)":
                   mode.fast_duration_s}
        for title, spread in columns.items():
            printed = numbers(line[title])
            for value, text in zip((spread.median, spread.q1, spread.q3), printed, strict=True):
                assert_as_printed(value, text, f"{document} {mode.mode} {title}")
        assert int(line["lowest energy at T"]) == mode.lowest_energy
        assert_as_printed(100 * mode.zone_time.median, numbers(line["in zone at T: median"])[0], f"{mode.mode} zone")


@pytest.fixture(scope="module")
def default_pair(rpr3, rpr3_zone):
    """The plans between rpr3's default endpoints at the default duration (no laws, no replays)."""
    start, goal = default_endpoints(rpr3, rpr3_zone)
    return compare_modes(rpr3, rpr3_zone, start, goal, timings=(), replay=False)


def test_the_smoothed_path_table_of_laws_md_is_what_toppra_gives(rpr3, rpr3_zone, default_pair):
    """TOPPRA (margin 0, 4000 gridpoints) on each plan's smoothed path and on the spline through
    every waypoint, as scripts/examples/smoothed_paths.py prints them."""
    plans = {r.mode: r.plan for r in default_pair.results}
    for line in markdown_table("docs/laws.md", "| plan | kept |"):
        mode = line["plan"].split()[0]
        waypoints, zone = plans[mode].path, rpr3_zone if mode == "inside" else None
        smoothed = interpolate_path(rpr3, waypoints, zone)
        every = interpolate_path(rpr3, waypoints, zone, spacing_fraction=0.0)
        durations = [toppra_timing(rpr3, path, default_pair.limits, gridpoints=4000, margin=0.0).duration
                     for path in (smoothed, every)]
        assert len(smoothed.knots) == int(line["kept"]) and len(every.knots) == len(waypoints)
        distance = smoothed.waypoint_distance(waypoints)
        if line["waypoint distance"].startswith("<"):  # an upper bound
            assert distance < value_of(numbers(line["waypoint distance"])[0])[0], mode
        else:
            assert_as_printed(distance, numbers(line["waypoint distance"])[0], f"{mode} waypoint distance")
        assert_as_printed(durations[0], numbers(line["smoothed path, s"])[0], f"{mode} smoothed")
        assert_as_printed(durations[1], numbers(line["every waypoint, s"])[0], f"{mode} every waypoint")
        assert_as_printed(100 * (durations[0] / durations[1] - 1), numbers(line["difference"])[0], f"{mode} difference")
