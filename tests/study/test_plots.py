"""The study's figures say what they show: the zone map names its slice, the membership over time
has one line per mode that is ≤ 0 exactly where the motion is in the zone, every mode has its own
colour and none the zone's, and the GIF's energy so far ends at the study's energy."""

from __future__ import annotations

import dataclasses
import itertools
import re

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.colors import to_rgb

from zonetraj.planning import MODES, TranscriptionOptions
from zonetraj.study import StudyOptions, compare_modes, default_endpoints
from zonetraj.study.plots import MODE_COLOURS, paths_figure
from zonetraj.study.render import Overlay, marked_lowest
from zonetraj.zones import analyze
from zonetraj.zones.plots import ZONE_COLOUR, zone_figure

# Colours closer than this (Euclidean in RGB, 0–1) would be told apart by few readers.
DISTINCT = 0.25


@pytest.fixture(scope="module")
def analysis(rpr3):
    return analyze(rpr3, grid=61)


@pytest.fixture(scope="module")
def comparison(rpr3, analysis):
    start, goal = default_endpoints(rpr3, analysis.zone)
    return compare_modes(rpr3, analysis.zone, start, goal,
                         options=StudyOptions(timings=("nlp",), transcription=TranscriptionOptions(intervals=12)),
                         observers=())


@pytest.fixture(scope="module")
def wide(rpr3):
    """A zone over all three of rpr3's joints (the element zone depends on q2 and q3 only): the
    global inertia ellipsoid's."""
    analysis = analyze(rpr3, measures=["gie"], grid=21)
    assert analysis.zone.joints == [0, 1, 2]
    return analysis


def margins_axes(figure):
    return figure.axes[1]


def test_the_modes_colours_differ_from_each_other_and_from_the_zones():
    assert set(MODE_COLOURS) == set(MODES)
    colours = {mode: np.array(to_rgb(c)) for mode, c in MODE_COLOURS.items()}
    for mode, colour in colours.items():
        assert np.linalg.norm(colour - to_rgb(ZONE_COLOUR)) > DISTINCT, mode
    for (a, ca), (b, cb) in itertools.combinations(colours.items(), 2):
        assert np.linalg.norm(ca - cb) > DISTINCT, (a, b)


def test_a_zone_over_the_maps_two_joints_is_called_exact(comparison):
    title = paths_figure(comparison, "pair").axes[0].get_title()
    assert "exact" in title and "q2 and q3 alone" in title and "slice" not in title


def test_the_map_of_a_zone_over_more_joints_names_its_slice(comparison, rpr3, wide):
    # The element zone's plans drawn over the wider zone: the figure's text is what is tested.
    figure = paths_figure(dataclasses.replace(comparison, zone=wide.zone), "pair")
    title = figure.axes[0].get_title()
    i, j = 0, 1  # the map's joints: the zone's first two
    assert figure.axes[0].get_xlabel().startswith(rpr3.joint_names[i])
    assert figure.axes[0].get_ylabel().startswith(rpr3.joint_names[j])
    stated = re.search(r"slice through the start, q3 = (-?\d+\.\d+) rad", title)
    assert stated, title
    assert float(stated.group(1)) == pytest.approx(comparison.start[2], abs=0.005)  # rounded to 2 decimals


@pytest.mark.parametrize("zone_kind", ["elements", "three joints"])
def test_the_membership_over_time_has_one_line_per_mode_below_zero_exactly_inside(comparison, wide, zone_kind):
    zone = comparison.zone if zone_kind == "elements" else wide.zone
    ax = margins_axes(paths_figure(dataclasses.replace(comparison, zone=zone), "pair"))
    lines = {line.get_label(): line for line in ax.get_lines() if line.get_label() in MODES}
    assert sorted(lines) == sorted(MODES)
    for mode, line in lines.items():
        plan = comparison.result(mode).plan
        np.testing.assert_array_equal(line.get_ydata() <= 0, zone.contains(plan.dense.q))
        assert line.get_xdata()[0] == 0.0 and line.get_xdata()[-1] == pytest.approx(1.0)
        assert to_rgb(line.get_color()) == to_rgb(MODE_COLOURS[mode])
    boundary = [line for line in ax.get_lines() if line.get_label().startswith("boundary")]
    assert len(boundary) == 1 and set(boundary[0].get_ydata()) == {0.0}


def test_naive_and_line_share_a_path_and_both_stay_visible(comparison):
    ax = paths_figure(comparison, "pair").axes[0]
    line, naive = (next(x for x in ax.get_lines() if x.get_label() == mode) for mode in ("line", "naive"))
    for drawn in (line, naive):  # the same path, the straight segment start → goal (timed differently) …
        offset, span = drawn.get_xydata() - comparison.start[[1, 2]], comparison.goal[[1, 2]] - comparison.start[[1, 2]]
        np.testing.assert_allclose(offset[:, 0] * span[1] - offset[:, 1] * span[0], 0.0, atol=1e-9)
    assert line.get_linewidth() > 2 * naive.get_linewidth() and naive.get_linestyle() == "--"  # … seen twice
    assert naive.get_zorder() > line.get_zorder()


def test_zone_png_over_more_than_two_joints_says_it_is_a_projection(wide):
    title = zone_figure(wide).texts[0].get_text()  # the suptitle
    assert "over 3 joints, a projection onto 3 pairs of them (not a slice)" in title
    assert "the share inside over the other 1 zone joint" in title


def test_zone_png_and_the_study_map_fill_the_zone_in_one_colour(analysis, comparison):
    mesh = next(c for c in zone_figure(analysis).axes[0].collections if isinstance(c, QuadMesh))
    assert to_rgb(mesh.cmap(mesh.norm(1.0))) == to_rgb(ZONE_COLOUR)
    fills = [c for c in paths_figure(comparison, "pair").axes[0].collections if len(c.get_facecolor())]
    assert any(np.allclose(c.get_facecolor()[0][:3], to_rgb(ZONE_COLOUR)) for c in fills)


def test_the_gifs_energy_so_far_ends_at_the_studys_energy(comparison):
    overlays = {}
    for mode in ("inside", "outside"):
        track = comparison.result(mode).law("nlp").track
        overlay = Overlay.of(track, comparison.zone, MODE_COLOURS[mode])
        assert overlay.at(track.t[-1])[0] == pytest.approx(track.metrics.energy_J, rel=1e-12)
        assert overlay.at(track.t[-1] + 1.0)[0] == pytest.approx(track.metrics.energy_J, rel=1e-12)
        assert np.all(np.diff(overlay.energy_J) >= 0)
        assert [overlay.at(t)[1] for t in track.t[::50]] == list(comparison.zone.contains(track.q[::50]))
        overlays[mode] = overlay
    lowest = [mode for mode, o in marked_lowest(overlays).items() if o.lowest]
    energies = {mode: comparison.result(mode).law("nlp").track.metrics.energy_J for mode in overlays}
    assert lowest == [min(energies, key=energies.get)]
