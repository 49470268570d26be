"""The control regions (zonetraj.zones.controls): each is a Zone of the zone's share (the
complement: the rest of the box), its certificate g ≤ 0 implies membership, and it works where a
zone does (pairs, zone.json, the zone map)."""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.study import draw_pairs
from zonetraj.zones import analyze, complement_of, control_regions, load_zone, parse_controls
from zonetraj.zones.controls import share_in

GRID = 41
NAMES = ("complement", "anti", "random1", "random2")


@pytest.fixture(scope="module")
def analysis(rpr3):
    return analyze(rpr3, grid=GRID)


@pytest.fixture(scope="module")
def regions(rpr3, analysis):
    return {r.name: r for r in control_regions(rpr3, analysis.zone, NAMES, GRID, seed=0)}


def grid_configurations(robot, zone):
    q = np.tile(robot.bounds.mean(axis=1), (zone.grid.mask.size, 1))
    q[:, zone.joints] = zone.grid.points()
    return q


def test_the_complement_is_the_box_without_the_zone_on_the_grid(rpr3, analysis, regions):
    zone, complement = analysis.zone, regions["complement"].zone
    q = grid_configurations(rpr3, zone)
    np.testing.assert_array_equal(complement.grid.mask, ~zone.grid.mask)
    np.testing.assert_array_equal(complement.contains(q), ~zone.contains(q))
    assert complement.fraction == pytest.approx(1 - zone.fraction, abs=1e-15) and share_in(complement, zone) == 0
    assert complement_of(complement).contains(q).tolist() == zone.contains(q).tolist()  # twice is the zone
    at_level = np.flatnonzero(zone.score(q) == zone.alpha)  # a point of score exactly α is the zone's
    assert not complement.contains(q[at_level]).any()


@pytest.mark.parametrize("name", ["anti", "random1", "random2"])
def test_a_control_has_the_zones_share_within_the_grids_resolution(rpr3, analysis, regions, name):
    """α_c is the share's quantile of the region's score over the zone's grid, so the region
    holds the zone's number of grid points plus those that tie with α_c."""
    region = regions[name].zone
    score = region.score(grid_configurations(rpr3, region))
    ties = np.count_nonzero(score == region.alpha)
    excess = region.fraction - analysis.zone.fraction
    assert 0 <= excess * score.size <= ties - 1 + 1e-9, (excess, ties)
    assert region.joints == analysis.zone.joints and region.grid.mask.shape == analysis.zone.grid.mask.shape


def test_random_regions_are_the_zones_terms_moved_by_a_seeded_offset(rpr3, analysis, regions):
    again = control_regions(rpr3, analysis.zone, ("random1",), GRID, seed=0)[0]
    other = control_regions(rpr3, analysis.zone, ("random1",), GRID, seed=1)[0]
    assert again.built == regions["random1"].built and other.built != again.built
    np.testing.assert_array_equal(again.zone.grid.mask, regions["random1"].zone.grid.mask)
    assert not np.array_equal(regions["random1"].zone.grid.mask, regions["random2"].zone.grid.mask)
    # the elements at q are the zone's at q + δ, δ from default_rng([seed, crc32(name)]) (documented)
    rng = np.random.default_rng([0, zlib.crc32(b"random1")])
    offset = np.zeros(rpr3.n)
    offset[analysis.zone.joints] = (rng.random(2) - 0.5) * np.diff(rpr3.bounds[analysis.zone.joints], axis=1).ravel()
    q = grid_configurations(rpr3, analysis.zone)
    np.testing.assert_allclose(again.zone.element_values(q), analysis.zone.element_values(q + offset), rtol=1e-14,
                               atol=1e-14)
    normalized = again.zone.normalized(q)  # renormalized over the grid: from 0 to 1 there
    np.testing.assert_allclose([normalized.min(axis=0), normalized.max(axis=0)], [[0] * 7, [1] * 7], atol=1e-12)


def test_the_anti_region_is_near_the_moduli_maxima(rpr3, analysis, regions):
    """Its normalized moduli are 1 − the zone's: at each grid point the anti score of the union
    is 1 − the largest normalized modulus."""
    zone, anti = analysis.zone, regions["anti"].zone
    q = grid_configurations(rpr3, zone)
    np.testing.assert_allclose(anti.normalized(q), 1 - zone.normalized(q), atol=1e-12)
    np.testing.assert_allclose(anti.score(q), 1 - zone.normalized(q).max(axis=1), atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_g_below_zero_implies_inside_and_brackets_the_excess(rpr3, regions, name):
    """Sampled: 20 000 uniform configurations of the box and 20 000 within 0.05 rad or m of the
    grid points on the region's boundary, where g and the exact membership may disagree."""
    region = regions[name].zone
    rng = np.random.default_rng(3)
    low, high = rpr3.bounds.T
    uniform = low + rng.random((20000, rpr3.n)) * (high - low)
    grid = grid_configurations(rpr3, region)
    mask = region.grid.mask
    edge = mask ^ np.pad(mask, 1, mode="edge")[tuple(slice(2, None) for _ in mask.shape)]  # a neighbour differs
    near = grid[edge.ravel()][rng.integers(0, edge.sum(), 20000)] + rng.normal(0, 0.05, (20000, rpr3.n))
    q = np.vstack([uniform, np.clip(near, low, high)])
    g, excess = region.g(q), region.excess(q)
    assert (g <= 0).sum() > 1000 and region.contains(q[g <= 0]).all()
    assert (g >= excess - 1e-12).all() and (g <= excess + region.band + 1e-12).all()


@pytest.mark.parametrize("name", NAMES)
def test_pairs_drawn_in_a_region_lie_inside_it(rpr3, regions, name):
    region = regions[name].zone
    for pair in draw_pairs(rpr3, region, 3, seed=5):
        ends = np.array([pair.start, pair.goal])
        assert region.contains(ends).all() and (region.g(ends) <= -0.02).all()
        assert region.part(pair.start) == region.part(pair.goal)


def test_a_regions_zone_json_round_trips_and_draws(rpr3, analysis, regions, tmp_path):
    from zonetraj.zones.plots import zone_figure

    q = grid_configurations(rpr3, analysis.zone)
    for name, control in regions.items():
        saved = dataclasses.replace(analysis, zone=control.zone, selection=control.built)
        saved.to_json(tmp_path / f"{name}.json")
        loaded = load_zone(tmp_path / f"{name}.json")
        assert loaded.complement == control.zone.complement and loaded.fraction == control.zone.fraction
        assert [t.near_max for t in loaded.terms] == [t.near_max for t in control.zone.terms]
        np.testing.assert_array_equal(loaded.contains(q), control.zone.contains(q))
        np.testing.assert_array_equal(loaded.g(q), control.zone.g(q))
        figure = zone_figure(dataclasses.replace(analysis, zone=loaded))
        assert figure.axes


@pytest.mark.parametrize("text, names", [
    ("complement,random", ("complement", "random1")),
    ("random3, anti", ("random1", "random2", "random3", "anti")),
    ("none", ()),
])
def test_control_lists(text, names):
    assert parse_controls(text) == names


@pytest.mark.parametrize("text, message", [
    ("bogus", "unknown control 'bogus': give a comma-separated list of complement, anti, random"),
    ("random0", "unknown control 'random0'"),
    ("anti,anti", "name no region or one twice"),
    ("", "name no region or one twice"),
])
def test_bad_control_lists_name_the_allowed_ones(text, message):
    with pytest.raises(InputError, match=message):
        parse_controls(text)
