"""Matched placements: the draw (regions, Δq kept), the straight-segment predictor and potential
against MuJoCo and a closed form, the plans' rows and their CSV, and the statistics and sentences
against synthetic rows whose answer is known."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy import integrate

from zonetraj.errors import InputError
from zonetraj.planning import SolverOptions, TranscriptionOptions
from zonetraj.study import StudyOptions, pair_duration
from zonetraj.study.pairs import MIN_PAIR_DISTANCE
from zonetraj.study.placement_outputs import placements_csv, read_placements
from zonetraj.study.placement_summary import (
    median_interval,
    partial_spearman,
    placement_sentences,
    spearman,
    summarize_placements,
)
from zonetraj.study.placements import (
    COLUMNS,
    REGIONS,
    draw_motions,
    gravity_bound_J,
    inertia_predictor,
    potential_rise_J,
    run_placements,
)

EPS = np.finfo(float).eps


def test_the_draw_puts_both_endpoints_in_their_region_and_keeps_the_displacement(rpr3, rpr3_zone):
    motions = draw_motions(rpr3, rpr3_zone, 2, seed=5, per_region=3)
    low, high = rpr3.bounds.T
    for motion in motions:
        assert np.linalg.norm(motion.delta / (high - low)) >= MIN_PAIR_DISTANCE
        assert [p.region for p in motion.placements] == [r for r in REGIONS for _ in range(3)]
        for p in motion.placements:
            inside = p.region == "zone"
            assert rpr3_zone.contains(p.start) is inside and rpr3_zone.contains(p.goal) is inside
            assert np.all((low <= p.start) & (p.start <= high) & (low <= p.goal) & (p.goal <= high))
            # goal = start + Δq in floating point: the difference is Δq to the rounding of the sum
            np.testing.assert_allclose(p.goal - p.start, motion.delta, rtol=0, atol=2 * EPS * np.abs(p.goal).max())
        assert len({p.start.tobytes() for p in motion.placements}) == 6  # six distinct placements
    first = draw_motions(rpr3, rpr3_zone, 1, seed=5, per_region=3)[0]
    assert np.array_equal(first.delta, motions[0].delta)
    assert all(np.array_equal(a.start, b.start) for a, b in zip(first.placements, motions[0].placements))


def test_a_region_too_small_for_the_motions_is_an_input_error(rpr3):
    from zonetraj.zones import analyze

    tiny = analyze(rpr3, alpha=1e-6, grid=41).zone
    with pytest.raises(InputError, match="placed only 0 of 1 motions 3 times each"):
        draw_motions(rpr3, tiny, 1, seed=0)


def _mujoco_along(robot, start, goal, count, quantity):
    """``quantity(model, data)`` at ``count`` uniform points of the segment start → goal."""
    model = robot.mujoco_model()
    model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data = mujoco.MjData(model)
    values = []
    for s in np.linspace(0, 1, count):
        data.qpos[:] = start + s * (goal - start)
        mujoco.mj_forward(model, data)
        values.append(quantity(model, data))
    return np.array(values)


@pytest.mark.parametrize("name", ["rpr3", "passive3"])
def test_the_predictor_is_the_mean_of_the_mujoco_mass_matrix_quadratic_form(name, request):
    robot = request.getfixturevalue(name)
    low, high = robot.bounds.T
    start, goal = low + 0.1 * (high - low), low + 0.85 * (high - low)
    delta = goal - start

    def form(model, data):
        mass = np.zeros((robot.n, robot.n))
        mujoco.mj_fullM(model, data, mass)  # armature included, as the dynamics' M
        return delta @ mass @ delta

    values = _mujoco_along(robot, start, goal, 2001, form)
    mean = integrate.simpson(values, x=np.linspace(0, 1, values.size))
    assert inertia_predictor(robot, start, goal) == pytest.approx(mean, rel=1e-9)


def test_the_predictor_of_a_planar_2r_has_its_closed_form(planar2r):
    """M(q2) = [[a + 2b cos q2, c + b cos q2], [c + b cos q2, c]] (a planar 2R), so the mean of
    ΔqᵀMΔq along q2 = q2s + sΔ2 is aΔ1² + 2cΔ1Δ2 + cΔ2² + 2bΔ1(Δ1 + Δ2)(sin q2g − sin q2s)/Δ2."""
    def mass(q2):
        return planar2r.dynamics.M(np.array([0.3, q2]))

    right, straight = mass(np.pi / 2), mass(0.0)
    a, c, b = right[0, 0], right[1, 1], (straight[0, 0] - right[0, 0]) / 2
    np.testing.assert_allclose(mass(1.1), [[a + 2 * b * np.cos(1.1), c + b * np.cos(1.1)],
                                           [c + b * np.cos(1.1), c]], rtol=1e-12)  # the 2R's form holds
    start, goal = np.array([-1.0, -2.0]), np.array([1.5, 2.2])
    (d1, d2), (q2s, q2g) = goal - start, (start[1], goal[1])
    closed = a * d1**2 + 2 * c * d1 * d2 + c * d2**2 + 2 * b * d1 * (d1 + d2) * (np.sin(q2g) - np.sin(q2s)) / d2
    assert inertia_predictor(planar2r, start, goal) == pytest.approx(closed, rel=1e-12)


@pytest.mark.parametrize("name", ["rpr3", "passive3"])
def test_the_potential_rise_is_mujocos_potential_energy_difference(name, request):
    """mj_energyPos: gravity and the joints' springs (passive3 has springs on every joint)."""
    robot = request.getfixturevalue(name)
    low, high = robot.bounds.T
    start, goal = low + 0.2 * (high - low), low + 0.9 * (high - low)
    potential = _mujoco_along(robot, start, goal, 2, lambda model, data: data.energy[0])
    scale = np.abs(potential).max()
    assert potential_rise_J(robot, start, goal) == pytest.approx(potential[1] - potential[0], abs=1e-10 * scale)


def test_the_gravity_bound_counts_a_descent_only_on_an_arm_without_losses(rpr3, passive3):
    assert not rpr3.dynamics.damping.any() and passive3.dynamics.damping.all()
    assert gravity_bound_J(rpr3, -2.0) == 2.0 and gravity_bound_J(rpr3, 3.0) == 3.0
    assert gravity_bound_J(passive3, -2.0) == 0.0 and gravity_bound_J(passive3, 3.0) == 3.0


@pytest.fixture(scope="module")
def planned(rpr3, rpr3_zone):
    """One motion placed once per region, planned at 20 spans."""
    motions = draw_motions(rpr3, rpr3_zone, 1, seed=2, per_region=1)
    options = StudyOptions(transcription=TranscriptionOptions(intervals=20))
    return run_placements(rpr3, rpr3_zone, motions, seed=2, options=options)


def test_every_placement_is_planned_at_the_largest_of_their_own_durations(planned, rpr3):
    limits = planned.options.limits
    own = [pair_duration(rpr3, r.placement.start, r.placement.goal, limits) for r in planned.results]
    assert {r.duration_s for r in planned.results} == {max(own)}
    assert all(r.failure is None and r.plan.mode == "free" and r.plan.duration_s == pytest.approx(max(own))
               for r in planned.results)


def test_the_rows_hold_the_plans_figures_and_read_back_from_the_csv(planned, rpr3_zone, tmp_path):
    rows = planned.rows()
    assert [list(r) for r in rows] == [list(COLUMNS)] * len(rows)
    for row, result in zip(rows, planned.results):
        plan = result.plan
        assert row["energy_J"] == plan.energy_J and row["region"] == result.placement.region
        assert row["zone_share"] == np.mean(rpr3_zone.contains(plan.path))
        # the energy balance: on rpr3 (no damping, no friction) no rest-to-rest motion costs less
        # than |ΔV|, up or down (up to the trapezoid rule's and the solver's error: 1e-3 of the energy)
        assert row["energy_above_gravity_J"] >= -1e-3 * row["energy_J"]
        assert row["energy_J"] - row["energy_above_gravity_J"] == pytest.approx(abs(row["potential_rise_J"]))
    path = tmp_path / "placements.csv"
    path.write_text(placements_csv(rows))
    assert read_placements(path) == rows
    path.write_text("motion,region\nm01,zone\n")
    with pytest.raises(InputError, match=r"is not a placements\.csv: no column placement"):
        read_placements(path)


def test_a_failed_plan_is_a_row_with_its_status_left_out_of_the_statistics(rpr3, rpr3_zone):
    motions = draw_motions(rpr3, rpr3_zone, 1, seed=2, per_region=1)
    options = StudyOptions(transcription=TranscriptionOptions(intervals=20), solver=SolverOptions(max_iterations=1))
    study = run_placements(rpr3, rpr3_zone, motions, seed=2, options=options)
    rows = study.rows()
    assert all(r["energy_J"] is None and r["solver_status"] and r["failed_stage"] == "planning" and r["error"]
               for r in rows)
    summary = summarize_placements(rows, seed=0)
    assert summary.failed == 2 and summary.ratios["energy_J"].motions == 0
    assert "2 of 2 placements failed and are left out of every number." in placement_sentences(summary)


def test_the_bootstrap_interval_of_a_median_covers_it_with_the_asymptotic_width():
    """Lognormal(0, 0.5), n = 400: median 1, the median's standard error σ√(2π)/(2√n) (its density
    at the median is 1/(σ√(2π))), so a 90 % interval about 2·1.645 of it wide."""
    data = np.random.default_rng(1).lognormal(0.0, 0.5, 400)
    median, low, high = median_interval(data, seed=3)
    width = 2 * 1.645 * 0.5 * np.sqrt(2 * np.pi) / (2 * np.sqrt(data.size))
    assert median == np.median(data) and low < 1 < high
    assert high - low == pytest.approx(width, rel=0.35)
    assert median_interval([2.0], seed=0) == (2.0, None, None)
    assert median_interval([2.0, 2.0, 2.0], seed=0) == (2.0, 2.0, 2.0)
    assert median_interval(data, seed=3) == (median, low, high)  # seeded


def test_rank_correlations_and_the_partial_one_of_residual_ranks():
    rng = np.random.default_rng(4)
    x = rng.normal(size=200)
    assert spearman(x, np.exp(x)) == pytest.approx(1.0) and spearman(x, -x**3) == pytest.approx(-1.0)
    assert spearman(x, np.ones_like(x)) is None and spearman(x[:2], x[:2]) is None
    z = x + rng.normal(size=200)
    y = x + 0.5 * rng.normal(size=200)
    # the partial correlation is the correlation of the ranks' residuals after a linear fit on the
    # ranks of the given variable
    ranks = [np.argsort(np.argsort(v)).astype(float) for v in (z, y, x)]
    design = np.column_stack([np.ones(200), ranks[2]])
    residuals = [r - design @ np.linalg.lstsq(design, r, rcond=None)[0] for r in ranks[:2]]
    expected = np.corrcoef(*residuals)[0, 1]
    assert partial_spearman(z, y, x) == pytest.approx(expected, rel=1e-12)


def _rows(zone_energy, complement_energy):
    """Two placements per region per motion, the zone's at ``zone_energy[m]`` ± 1 % and the
    complement's at ``complement_energy[m]`` ± 1 %; predictor = energy, zone score its reverse."""
    rows = []
    for m, (z, c) in enumerate(zip(zone_energy, complement_energy), start=1):
        for region, energy in (("zone", z), ("complement", c)):
            for k, factor in enumerate((0.99, 1.01), start=1):
                e = energy * factor
                rows.append({"motion": f"m{m:02d}", "placement": k, "region": region, "duration_s": 1.0,
                             "energy_J": e, "energy_above_gravity_J": e / 2, "zone_share": 0.5,
                             "zone_score": -e, "line_zone_score": -e, "inertia_predictor": e})
    return rows


def test_paired_wins_and_the_median_ratio_are_the_rows_and_a_swapped_label_changes_them():
    zone, complement = [1.0, 2.0, 3.0, 8.0], [2.0, 4.0, 4.0, 4.0]  # the zone cheaper in 3 of 4
    rows = _rows(zone, complement)
    summary = summarize_placements(rows, seed=0)
    ratio = summary.ratios["energy_J"]
    assert (ratio.motions, ratio.wins, ratio.ties, ratio.losses) == (4, 3, 0, 1)
    assert ratio.median == pytest.approx(np.median(np.divide(zone, complement)))
    assert ratio.low <= ratio.median <= ratio.high
    sentence = placement_sentences(summary)[0]
    assert "in 3 of 4 motions (0 ties, 1 dearer)" in sentence and f"{ratio.median:.2f}" in sentence
    correlation = summary.correlations["energy_J"]
    assert correlation.predictor == pytest.approx(1.0) and correlation.score["line_zone_score"] == pytest.approx(-1.0)

    swapped = [dict(r, region={"zone": "complement", "complement": "zone"}[r["region"]])
               if r["motion"] == "m01" else r for r in rows]
    after = summarize_placements(swapped, seed=0)
    assert (after.ratios["energy_J"].wins, after.ratios["energy_J"].losses) == (2, 2)
    assert "in 2 of 4 motions (0 ties, 2 dearer)" in placement_sentences(after)[0]
