"""The default `zonetraj run` on rpr3 gives what README.md, docs/study.md and docs/laws.md print."""

from __future__ import annotations

import pytest

from tests.documented import assert_as_printed, line_starting, markdown_table, numbers, value_of
from zonetraj.laws import interpolate_path, toppra_timing
from zonetraj.study import compare_modes, default_endpoints


@pytest.fixture(scope="module")
def default_study(rpr3, rpr3_zone):
    """The comparison of `zonetraj run` with every default (zone grid 101, N = 50, TOPPRA)."""
    start, goal = default_endpoints(rpr3, rpr3_zone)
    return compare_modes(rpr3, rpr3_zone, start, goal)


@pytest.fixture(scope="module")
def rows(default_study):
    assert not default_study.failures
    return {row["mode"]: row for row in default_study.rows()}


@pytest.mark.parametrize("document, columns", [
    ("docs/study.md", {"energy at T": "energy_J", "peak τ/limit": "peak_effort_fraction", "in zone": "zone_time_fraction",
                       "TOPPRA duration": "law_duration_s", "TOPPRA energy": "law_energy_J"}),
    ("README.md", {"energy at T": "energy_J", "in zone": "zone_time_fraction", "TOPPRA duration": "law_duration_s",
                   "TOPPRA energy": "law_energy_J"}),
])
def test_the_documented_run_table_is_what_the_run_gives(rows, document, columns):
    table = markdown_table(document, "| mode | energy at T |")
    assert [line["mode"] for line in table] == list(rows)
    for line in table:
        for title, key in columns.items():
            value = rows[line["mode"]][key] * (100 if key == "zone_time_fraction" else 1)
            assert_as_printed(value, numbers(line[title])[0], f"{document} {line['mode']} {title}")


def test_the_documented_duration_is_twice_the_straight_lines_shortest(default_study):
    duration, _, shortest = numbers(line_starting("docs/study.md", "T = "))[:3]  # "T = 3.001 s = 2 × 1.500 s'
    assert_as_printed(default_study.duration_s, duration, "T")
    assert_as_printed(default_study.duration_s / 2, shortest, "the straight line's shortest T")


def test_the_smoothed_path_table_of_laws_md_is_what_toppra_gives(rpr3, rpr3_zone, default_study):
    """TOPPRA (margin 0, 4000 gridpoints) on each plan's smoothed path and on the spline through
    every waypoint, as scripts/examples/smoothed_paths.py prints them."""
    plans = {r.mode: r.plan for r in default_study.results}
    for line in markdown_table("docs/laws.md", "| plan | kept |"):
        mode = line["plan"].split()[0]
        waypoints, zone = plans[mode].path, rpr3_zone if mode == "inside" else None
        smoothed = interpolate_path(rpr3, waypoints, zone)
        every = interpolate_path(rpr3, waypoints, zone, spacing_fraction=0.0)
        durations = [toppra_timing(rpr3, path, default_study.limits, gridpoints=4000, margin=0.0).duration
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
