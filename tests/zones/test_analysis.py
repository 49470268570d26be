"""The zone: definition, representations, the smooth constraint, zone.json, bad arguments."""

from __future__ import annotations

import json
import re

import casadi as ca
import numpy as np
import pytest

import zonetraj.zones.analysis as analysis_module
from tests.documented import assert_as_printed, markdown_table, numbers
from zonetraj._core.files import save_png
from zonetraj.errors import InputError, ModelError
from zonetraj.model import load_robot
from zonetraj.zones import (
    COMBINATIONS,
    ElementReport,
    Zone,
    ZoneAnalysis,
    ZoneOptions,
    ZoneTerm,
    analyze,
    build_zone,
    element_extrema,
    element_unit,
    list_elements,
    load_zone,
    load_zone_analysis,
)
from zonetraj.zones._derivatives import ElementDerivatives
from zonetraj.zones.plots import zone_figure

GRID = 61


@pytest.fixture(scope="module")
def rpr3_analyses(rpr3):
    alphas = {"union": 0.1, "score": 0.3, "intersection": 0.9}  # nonempty on rpr3
    return {c: analyze(rpr3, combine=c, alpha=alphas[c], grid=GRID) for c in COMBINATIONS}


def _grid_configurations(robot, zone):
    q = np.tile(robot.bounds.mean(axis=1), (zone.grid.mask.size, 1))
    q[:, zone.joints] = zone.grid.points()
    return q


def _normalized_by_hand(robot, analysis, q):
    """n_e from the numeric M, S, K of the dynamics core and the reported moduli ranges."""
    matrices = dict(zip("MSK", robot.dynamics.matrices(q)[:3]))
    columns = []
    for term in analysis.zone.terms:
        report = analysis.element(term.name)
        values = matrices[report.matrix][:, report.index[0], report.index[1]]
        columns.append((np.abs(values) - report.abs_min) / (report.abs_max - report.abs_min))
    return np.stack(columns, axis=1)


def test_zone_definition_and_combinations(rpr3, rpr3_analyses):
    q = _grid_configurations(rpr3, rpr3_analyses["union"].zone)
    for combine, analysis in rpr3_analyses.items():
        zone = analysis.zone
        assert zone.joints == [1, 2]  # q1 is free
        normalized = _normalized_by_hand(rpr3, analysis, q)
        expected = {"union": normalized.min(axis=1), "intersection": normalized.max(axis=1),
                    "score": normalized.mean(axis=1)}[combine]
        np.testing.assert_allclose(zone.score(q), expected, atol=1e-12)
        np.testing.assert_array_equal(zone.grid.mask.ravel(), expected <= zone.alpha)
        assert zone.fraction == pytest.approx((expected <= zone.alpha).mean())
        assert np.array_equal(zone.contains(q), zone.grid.mask.ravel())


def test_zones_nest_intersection_in_score_in_union(rpr3):
    masks = {c: analyze(rpr3, combine=c, alpha=0.8, grid=GRID).zone.grid.mask for c in COMBINATIONS}
    assert masks["intersection"].any()
    assert not (masks["intersection"] & ~masks["score"]).any()
    assert not (masks["score"] & ~masks["union"]).any()


def test_a_zone_is_measured_on_its_grid_and_a_zone_being_built_on_nothing(rpr3_zone):
    assert rpr3_zone.measured_on is rpr3_zone.grid
    q = ca.SX.sym("q", 1)
    bare = Zone(alpha=0.5, combine="union", joints=[0], terms=[ZoneTerm("e", 0.0, 1.0)],
                elements_function=ca.Function("elements", [q], [q]))
    with pytest.raises(ValueError, match="neither its grid nor its samples"):
        _ = bare.measured_on


@pytest.mark.parametrize("combine", COMBINATIONS)
def test_a_point_whose_score_is_alpha_is_inside(combine):
    """The zone is score ≤ α, boundary included. Elements e = (q1, q2) with moduli ranges [0, 2]
    and [0, 4] have n = (|q1|/2, |q2|/4), exactly (0.5, 0.5) at q = (1, 2) for every combination."""
    q = ca.SX.sym("q", 2)
    zone = Zone(alpha=0.5, combine=combine, joints=[0, 1],
                terms=[ZoneTerm("e1", 0.0, 2.0), ZoneTerm("e2", 0.0, 4.0)],
                elements_function=ca.Function("elements", [q], [q]))
    boundary = np.array([[1.0, 2.0], [-1.0, -2.0]])
    assert np.array_equal(zone.score(boundary), [0.5, 0.5])
    assert zone.contains(boundary).all()
    beyond = np.nextafter(boundary, 2 * boundary)  # one unit in the last place further out
    assert (zone.score(beyond) > 0.5).all() and not zone.contains(beyond).any()


def test_at_alpha_1_the_zone_is_the_whole_box(rpr3):
    """Every normalized modulus lies in [0, 1] on the box, so at α = 1 every grid point is inside;
    with ``intersection`` a grid line (an element at its maximum on the box edge) scores exactly 1."""
    for combine in COMBINATIONS:
        zone = analyze(rpr3, alpha=1.0, combine=combine, grid=GRID).zone
        assert zone.grid.mask.all() and zone.fraction == 1.0, combine
        if combine == "intersection":
            assert (zone.score(_grid_configurations(rpr3, zone)) == 1.0).any()  # the boundary is on the grid


def test_q1_does_not_change_membership(rpr3, rpr3_analyses):
    zone = rpr3_analyses["union"].zone
    q = _grid_configurations(rpr3, zone)
    turned = q.copy()
    turned[:, 0] = 5.1
    np.testing.assert_array_equal(zone.contains(turned), zone.contains(q))


def test_smooth_constraint_brackets_the_exact_score(rpr3, rpr3_analyses):
    for analysis in rpr3_analyses.values():
        zone = analysis.zone
        q = _grid_configurations(rpr3, zone)
        excess = zone.score(q) - zone.alpha
        g = zone.g(q)
        assert (g >= excess - 1e-12).all()  # g ≤ 0 ⇒ inside
        assert (g <= excess + zone.band + 1e-12).all()
        away = np.abs(excess) > zone.band
        assert away.mean() > 0.5  # the check below covers most of the box
        np.testing.assert_array_equal(g[away] <= 0, zone.grid.mask.ravel()[away])


def test_smooth_constraint_is_smooth_and_symbolic(rpr3, rpr3_analyses):
    zone = rpr3_analyses["union"].zone
    rng = np.random.default_rng(5)
    q = rpr3.bounds[:, 0] + rng.random((20, 3)) * (rpr3.bounds[:, 1] - rpr3.bounds[:, 0])
    for symbol in (ca.SX.sym("q", 3), ca.MX.sym("q", 3)):
        expr = zone.g_expr(symbol)
        f = ca.Function("g", [symbol], [expr, ca.gradient(expr, symbol)])
        for x in q:
            value, grad = f(x)
            assert float(value) == pytest.approx(zone.g(x), abs=1e-12)
            step = 1e-6
            fd = [(zone.g(x + step * e) - zone.g(x - step * e)) / (2 * step) for e in np.eye(3)]
            np.testing.assert_allclose(np.array(grad.full()).ravel(), fd, atol=1e-5)
    # Where an element crosses zero (m23 at q3 = 0) g has no kink: its second difference is small.
    x = np.array([[0.0, 0.4, h] for h in (-1e-4, 0.0, 1e-4)])
    second = zone.g(x[0]) - 2 * zone.g(x[1]) + zone.g(x[2])
    assert abs(second) < 1e-4


def test_membership_of_points_and_paths(rpr3, rpr3_analyses):
    zone = rpr3_analyses["union"].zone
    inside_point = np.array([1.0, 0.3, 0.0])  # q3 = 0: |m23| = 0
    assert zone.contains(inside_point) is True
    assert zone.distance_outside(inside_point) == 0.0
    outside_point = np.array([1.0, 0.45, 0.8])
    assert zone.contains(outside_point) is False and zone.distance_outside(outside_point) > 0
    path = np.column_stack([np.linspace(0, 2, 50), np.linspace(-0.5, 0.5, 50), np.zeros(50)])
    assert zone.contains_path(path)
    assert not zone.contains_path(np.vstack([path, outside_point]))
    with pytest.raises(InputError, match=r"shape \(2,\) does not fit: give \(3,\)"):
        zone.contains(np.zeros(2))


def test_zone_json_round_trips(rpr3, rpr3_analyses, tmp_path):
    for combine, analysis in rpr3_analyses.items():
        path = tmp_path / f"{combine}.json"
        analysis.to_json(path)
        loaded = load_zone_analysis(path)
        assert loaded.to_dict() == analysis.to_dict()
        zone = load_zone(path)
        q = _grid_configurations(rpr3, zone)
        np.testing.assert_array_equal(zone.contains(q), analysis.zone.contains(q))
        np.testing.assert_array_equal(zone.g(q), analysis.zone.g(q))
    data = json.loads((tmp_path / "union.json").read_text())
    m23 = next(e for e in data["elements"] if e["name"] == "m23")
    assert m23["argmax"][:2] == [None, None]  # any q1, q2: the maximum is a line
    assert {"name", "matrix", "index", "depends_on", "constant", "min", "max", "abs_min", "abs_max", "argmin",
            "argmax", "stationary_points"} <= set(m23)
    assert set(m23["stationary_points"][0]) >= {"q", "kind", "hessian_eigenvalues"}
    where = {e["name"]: (e["argmin_at_bounds"], e["argmax_at_bounds"]) for e in data["elements"]}
    assert where["m23"] == ({}, {})  # interior: sin q3 = ±1
    assert where["m11"] == ({"q3": "lower"}, {"q2": "upper"})  # minimum on a face (edge of the 2-D box)
    assert where["k11"][0] == {"q2": "lower", "q3": "lower"}  # minimum at a corner
    sets = {e["name"]: e["extremal_sets"] for e in data["elements"]}
    assert sets["m23"]["max"] == {"dimension": 1, "kind": "line", "points": 1}  # q3 = −π/2, any q2
    assert sets["m23"]["abs_min"]["kind"] == "line"  # q3 = 0: a zero of a one-joint element
    assert sets["s21"]["abs_min"]["kind"] == "curve" and sets["s21"]["abs_min"]["points"] >= 10
    assert sets["m11"]["min"] == {"dimension": 0, "kind": "points", "points": 2}  # q3 = ±3π/4
    assert sets["m22"] == {}  # constant
    assert {"alpha", "combine", "axes", "mask", "fraction"} <= set(data["zone"])
    assert data["model"]["sha256"] == rpr3.model_hash


def test_sample_representation_for_zones_a_grid_cannot_hold(rpr3, rpr3_analyses, monkeypatch, tmp_path):
    monkeypatch.setattr(analysis_module, "MAX_GRID_POINTS", 100)
    result = analyze(rpr3, grid=GRID)
    zone = result.zone
    assert zone.grid is None and zone.samples.points.shape == (2**analysis_module.SAMPLES_LOG2, 2)
    assert zone.measured_on is zone.samples
    assert zone.fraction == pytest.approx(rpr3_analyses["union"].zone.fraction, abs=0.02)
    q = np.tile(rpr3.bounds.mean(axis=1), (len(zone.samples.points), 1))
    q[:, zone.joints] = zone.samples.points
    np.testing.assert_array_equal(zone.contains(q), zone.samples.inside)
    result.to_json(tmp_path / "zone.json")
    assert load_zone_analysis(tmp_path / "zone.json").to_dict() == result.to_dict()


def test_score_weights(rpr3):
    analysis = analyze(rpr3, combine="score", weights={"m23": 1.0}, alpha=0.3, grid=GRID)
    zone = analysis.zone
    q = _grid_configurations(rpr3, zone)
    m23 = [t.name for t in zone.terms].index("m23")
    np.testing.assert_allclose(zone.score(q), zone.normalized(q)[:, m23], atol=1e-15)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"alpha": 0.0}, r"alpha = 0.0 is outside \(0, 1\]"), ({"alpha": 1.5}, "outside"),
    ({"alpha": float("nan")}, "outside"),
    ({"combine": "mean"}, "unknown combination 'mean'"), ({"grid": 2}, "at least 3"),
    ({"combine": "union", "weights": {"m11": 1.0}}, "'score' combination only"),
    ({"combine": "score", "weights": {"m99": 1.0}}, "unknown terms m99"),
    ({"combine": "score", "weights": {"m11": -1.0}}, "non-negative"),
])
def test_bad_arguments_are_clear_errors(rpr3, kwargs, message):
    with pytest.raises(InputError, match=message):
        analyze(rpr3, **kwargs)


def test_options_are_checked_on_construction_and_the_shortcut_is_the_same_analysis(rpr3, rpr3_analyses):
    with pytest.raises(InputError, match="at least 3"):
        ZoneOptions(grid=2)
    options = ZoneOptions(combine="score", alpha=0.3, grid=GRID)
    assert options.measures == () and not options.automatic and ZoneOptions().automatic
    expected = rpr3_analyses["score"].to_dict()
    assert analyze(rpr3, options).to_dict() == expected
    # keywords replace the options' fields (and are checked again)
    assert analyze(rpr3, ZoneOptions(combine="score", alpha=0.9, grid=21), alpha=0.3, grid=GRID).to_dict() == expected
    with pytest.raises(InputError, match="not both"):
        analyze(rpr3, ZoneOptions(alpha=0.2), share=0.3)
    function = ca.Function("f", [rpr3.dynamics.q], [rpr3.dynamics.q[2]])
    with pytest.raises(InputError, match="one of them, not alpha=None and share=None"):
        analysis_module.zone_on(rpr3, function, [], None, "union", GRID)


def test_empty_zone_suggests_a_larger_alpha(rpr3):
    """m23 wants q3 ≈ 0 and s23 wants |q3| ≈ π/2: their intersection is empty at small α."""
    with pytest.raises(InputError, match=r"zone is empty.*--alpha (0\.\d+) or larger, or --combine union") as error:
        analyze(rpr3, combine="intersection", alpha=0.05, grid=GRID)
    suggested = float(error.value.args[0].split("--alpha ")[1].split()[0])
    assert analyze(rpr3, combine="intersection", alpha=suggested, grid=GRID).zone.fraction > 0


def test_the_rpr3_table_of_zones_md_is_what_analyze_gives(rpr3):
    for line in markdown_table("docs/zones.md", "| zone | fraction of the workspace |"):
        combine, alpha = line["zone"].split(",")[0], float(numbers(line["zone"])[0])
        measured = line["fraction of the workspace"]
        if measured.startswith("empty"):  # "empty: the smallest … is 0.707, "use --alpha 0.71 or larger""
            smallest, suggested = numbers(measured)
            with pytest.raises(InputError, match=rf"is (\S+) > alpha = {alpha:g}; use --alpha {suggested} or") as error:
                analyze(rpr3, alpha=alpha, combine=combine)
            assert_as_printed(float(re.search(r"is (\S+) >", str(error.value))[1]), smallest, line["zone"])
            continue
        printed = numbers(measured)  # "40.01 % (grid 101), 39.87 % (grid 201)" or "23.42 %" (the default grid)
        for fraction, grid in zip(printed[::2], [int(g) for g in printed[1::2]] or [101]):
            zone = analyze(rpr3, alpha=alpha, combine=combine, grid=grid).zone
            assert_as_printed(100 * zone.fraction, fraction, f"{line['zone']}, grid {grid}")


def test_zone_of_the_planar_arm(planar2r):
    arm = planar2r
    zone = analyze(arm, grid=GRID).zone
    assert zone.joints == [1] and 0 < zone.fraction <= 1  # only the elbow matters
    q = np.tile(arm.bounds.mean(axis=1), (zone.grid.mask.size, 1))
    q[:, zone.joints] = zone.grid.points()
    np.testing.assert_array_equal(zone.contains(q), zone.grid.mask.ravel())


@pytest.mark.slow
def test_long_arms_get_a_sample_set_with_the_same_interface(tmp_path):
    """skew5's zone depends on four joints: no 61⁴ grid, a Sobol sample instead (three elements,
    to keep the test fast; the full analysis runs in scripts/benchmarks/bench_zones.py --skew5)."""
    arm = load_robot("skew5")
    elements = [e for e in list_elements(arm.dynamics) if e.name in ("m11", "m23", "m44")]
    batch = ElementDerivatives(arm.dynamics, elements)
    reports = []
    for i, e in enumerate(elements):
        found = element_extrema(lambda q, i=i: batch.evaluate(i, q), arm.bounds, e.depends_on)
        reports.append(ElementReport.of(e, element_unit(e, arm.dynamics), found))
    zone = build_zone(arm, elements, reports, alpha=0.2, combine="union", grid=GRID)
    assert zone.grid is None and zone.joints == [1, 2, 3, 4]
    q = np.tile(arm.bounds.mean(axis=1), (len(zone.samples.points), 1))
    q[:, zone.joints] = zone.samples.points
    np.testing.assert_array_equal(zone.contains(q), zone.samples.inside)
    assert zone.fraction == pytest.approx(zone.samples.inside.mean())
    g = zone.g(q[:2000])
    excess = zone.score(q[:2000]) - zone.alpha
    assert (g >= excess - 1e-12).all() and (g <= excess + zone.band + 1e-12).all()
    joints = [{"name": j.name, "type": j.type, "range": list(j.range)} for j in arm.joints]
    result = ZoneAnalysis(arm.name, str(arm.path), arm.model_hash, joints, GRID, reports, zone)
    result.to_json(tmp_path / "zone.json")
    assert load_zone_analysis(tmp_path / "zone.json").to_dict() == result.to_dict()
    assert save_png(zone_figure(result), tmp_path / "zone.png").stat().st_size > 10_000  # pairs of joints


def test_an_arm_whose_dynamics_never_vary_has_no_zone(tmp_path):
    """An XY gantry (two perpendicular slides): M is constant, S and K vanish."""
    model = tmp_path / "gantry.xml"
    model.write_text("""<mujoco><worldbody>
      <body name="x"><joint name="x" type="slide" axis="1 0 0" range="-1 1"/>
        <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
        <body name="y"><joint name="y" type="slide" axis="0 1 0" range="-1 1"/>
          <inertial pos="0.1 0.2 0" mass="1" diaginertia="0.01 0.01 0.01"/>
        </body></body></worldbody></mujoco>""")
    with pytest.raises(ModelError, match=r"no element .* varies with q"):
        analyze(load_robot(model), grid=GRID)


def test_analysis_is_deterministic(rpr3):
    first, second = (analyze(rpr3, grid=21).to_dict() for _ in range(2))
    assert json.dumps(first) == json.dumps(second)


def test_armature_shifts_the_diagonal_moduli_and_leaves_the_zone(rpr3, passive3):
    """passive3 is rpr3 with armature (and damping, springs, friction) on every joint: the
    armature enters M's diagonal elements, whose extrema shift by exactly it; the normalized
    moduli (|e| − min|e|)/(max|e| − min|e|) do not change, so neither does the zone."""
    plain, loaded = analyze(rpr3, grid=GRID), analyze(passive3, grid=GRID)
    assert [e.name for e in plain.elements] == [e.name for e in loaded.elements]
    for before, after in zip(plain.elements, loaded.elements):
        i, j = before.index
        shift = passive3.dynamics.armature[i] if before.matrix == "M" and i == j else 0.0
        np.testing.assert_allclose([after.min, after.max, after.abs_min, after.abs_max],
                                   np.array([before.min, before.max, before.abs_min, before.abs_max]) + shift,
                                   rtol=1e-9, atol=1e-12, err_msg=before.name)
    np.testing.assert_array_equal(loaded.zone.grid.mask, plain.zone.grid.mask)
