"""Which elements make the default zone: the paper's where it is selective, M's diagonal score
for a fixed share where the paper's covers more than SELECTIVE_SHARE of the box."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

from zonetraj import load_robot
from zonetraj.zones import AUTO_SHARE, SELECTIVE_SHARE, ZoneAnalysis, analyze, build_zone, list_elements

SPATIAL = Path(__file__).parents[1] / "data" / "rrr_spatial.xml"
GRID = 41


@pytest.fixture(scope="module")
def spatial():
    return load_robot(SPATIAL)


def _diagonal_names(robot) -> list[str]:
    return [e.name for e in list_elements(robot.dynamics)
            if not e.constant and e.matrix == "M" and e.index[0] == e.index[1]]


def test_where_the_papers_zone_is_selective_it_is_the_default(rpr3):
    default, paper = analyze(rpr3, grid=GRID), analyze(rpr3, elements="all", alpha=0.1, combine="union", grid=GRID)
    assert default.zone.fraction <= SELECTIVE_SHARE
    np.testing.assert_array_equal(default.zone.grid.mask, paper.zone.grid.mask)
    assert [t.name for t in default.zone.terms] == [t.name for t in paper.zone.terms]
    assert default.selection == "every varying element"


def test_where_the_papers_zone_covers_most_of_the_box_the_diagonal_score_replaces_it(spatial, caplog):
    paper = analyze(spatial, elements="all", alpha=0.1, combine="union", grid=GRID)
    assert paper.zone.fraction > SELECTIVE_SHARE
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="zonetraj"):
        default = analyze(spatial, grid=GRID)
    zone = default.zone
    assert [t.name for t in zone.terms] == _diagonal_names(spatial) and zone.combine == "score"
    assert zone.fraction == pytest.approx(AUTO_SHARE, abs=1 / GRID)
    assert f"{100 * paper.zone.fraction:.1f}%" in default.selection
    assert not caplog.records  # the chosen zone is selective: nothing to warn about
    explicit = analyze(spatial, alpha=0.1, grid=GRID)  # a level given: the user's choice stands
    np.testing.assert_array_equal(explicit.zone.grid.mask, paper.zone.grid.mask)


def test_a_zone_covering_more_than_the_selective_share_is_warned_about(spatial, caplog):
    with caplog.at_level(logging.WARNING, logger="zonetraj"):
        zone = analyze(spatial, elements="all", grid=GRID).zone
    [record] = caplog.records
    assert f"{100 * zone.fraction:.1f}% of the workspace" in record.getMessage()
    assert "--share" in record.getMessage()


def test_the_diagonal_selection_and_its_file_round_trip(spatial):
    analysis = analyze(spatial, elements="diagonal", share=0.2, report_measures=True, grid=GRID)
    assert [t.name for t in analysis.zone.terms] == _diagonal_names(spatial)
    again = ZoneAnalysis.from_dict(analysis.to_dict())
    assert again.selection == analysis.selection == "M's varying diagonal elements"
    assert again.zone.alpha == analysis.zone.alpha and again.zone.fraction == analysis.zone.fraction
    for before, after in zip(analysis.measures.measures, again.measures.measures):
        assert (before.name, before.min, before.max) == (after.name, after.min, after.max)
        np.testing.assert_array_equal(before.percentiles, after.percentiles)


# A 6- and a 7-joint arm (the Panda: tests/cli/test_panda.py). UR10 (UR5's kinematics at another
# scale) and xArm7 follow the same rule (docs/zones.md gives the command for every named arm) but
# cost 80 s of a cold suite; left to that command.
@pytest.mark.slow
@pytest.mark.parametrize("name", ["ur5", "kinova"])
def test_the_default_zone_of_each_named_arm_is_selective(name):
    """On the vendors' arms the paper's union covers 95–100 % of the box; the default replaces it
    by M's diagonal score at a 30 % share (docs/zones.md)."""
    robot = load_robot(name)
    analysis = analyze(robot)
    varying = [e for e in list_elements(robot.dynamics) if not e.constant]
    paper = build_zone(robot, varying, [analysis.element(e.name) for e in varying], 0.1, "union", 101)
    assert paper.fraction > SELECTIVE_SHARE
    assert analysis.zone.fraction == pytest.approx(AUTO_SHARE, abs=0.005)
    assert [t.name for t in analysis.zone.terms] == _diagonal_names(robot)
