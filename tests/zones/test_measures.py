"""Inertia measures: closed forms on the planar 2R arm, MuJoCo's own M and Jacobian on rpr3,
brute-force extremes, and zones built on them."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from tests.reference import random_states
from zonetraj import load_robot
from zonetraj.errors import InputError
from zonetraj.zones import MEASURES, analyze, inertia_measures
from zonetraj.zones.measures import _Evaluator


@pytest.fixture(scope="module")
def planar2r():
    return load_robot("planar2r")


def _planar_closed_forms(robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """The measures of the planar 2R arm from its textbook M and its tool's 2×2 Jacobian in the
    x–z plane (|det J| = l1 l_tool |sin q2|), parameters read from MuJoCo's compiled model."""
    raw = robot.mujoco_model()
    m1, m2 = raw.body_mass[1], raw.body_mass[2]
    lc1, lc2 = raw.body_ipos[1][0], raw.body_ipos[2][0]
    i1, i2 = raw.body_inertia[1][1], raw.body_inertia[2][1]
    l1, tool = raw.body_pos[2][0], raw.site_pos[0][0]
    c2 = np.cos(q[:, 1])
    a = m1 * lc1**2 + i1 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + i2
    b = m2 * (lc2**2 + l1 * lc2 * c2) + i2
    d = np.full_like(c2, m2 * lc2**2 + i2)
    det, trace = a * d - b**2, a + d
    root = np.sqrt(trace**2 - 4 * det)
    low, high = (trace - root) / 2, (trace + root) / 2
    det_j = l1 * tool * np.abs(np.sin(q[:, 1]))
    frobenius = a**2 + 2 * b**2 + d**2  # ‖M‖_F² = ‖M⁻¹‖_F² det² for a 2×2 matrix
    return {"eig_min": low, "eig_max": high, "condition": high / low, "condition_f": frobenius / det,
            "gie": det_j / np.sqrt(det), "yoshikawa": det_j / det}


def test_planar_2r_measures_match_their_closed_forms(planar2r):
    q, _, _ = random_states(planar2r, 200, seed=31)
    values = _Evaluator(planar2r, "tool", 2)(q)
    for column, (name, expected) in enumerate(_planar_closed_forms(planar2r, q).items()):
        assert list(MEASURES)[column] == name
        np.testing.assert_allclose(values[:, column], expected, rtol=1e-10, atol=1e-12, err_msg=name)


def test_planar_2r_extremes_match_a_brute_force_search_over_the_elbow(planar2r):
    """M and the tool measures' invariants depend on the elbow alone: a bounded scalar search
    over it from a dense grid is the reference."""
    report = inertia_measures(planar2r)
    assert report.tool == "tool" and report.rank == 2
    lo, hi = planar2r.bounds[1]
    elbow = np.linspace(lo, hi, 20001)

    def measure(name, x):
        q = np.column_stack([np.zeros_like(np.atleast_1d(x)), np.atleast_1d(x)])
        return _planar_closed_forms(planar2r, q)[name]

    for m in report.measures:
        for sign, found in ((1.0, m.min), (-1.0, m.max)):
            grid = sign * measure(m.name, elbow)
            best = elbow[np.argmin(grid)]
            step = elbow[1] - elbow[0]
            polished = minimize_scalar(lambda x, sign=sign, name=m.name: sign * measure(name, x)[0], method="bounded",
                                       bounds=(max(lo, best - step), min(hi, best + step)),
                                       options={"xatol": 1e-12})
            reference = min(grid.min(), polished.fun) * sign
            assert found == pytest.approx(reference, rel=1e-7, abs=1e-9), (m.name, sign)


def test_tool_measures_match_mujocos_mass_matrix_and_site_jacobian():
    """rpr3 moves its tool in space: the product of the singular values of J M⁻¹ (Yoshikawa) and
    the square root of the product of the eigenvalues of J M⁻¹ Jᵀ (the GIE) from MuJoCo's
    ``mj_fullM`` and ``mj_jacSite``."""
    robot = load_robot("rpr3")
    model = robot.mujoco_model()
    data = mujoco.MjData(model)
    q, _, _ = random_states(robot, 50, seed=32)
    values = _Evaluator(robot, "tool", 3)(q)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tool")
    for qi, row in zip(q, values):
        data.qpos[:] = qi
        mujoco.mj_forward(model, data)
        mass = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, mass)
        jacobian = np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacobian, None, site)
        eigenvalues = np.linalg.eigvalsh(mass)
        expected = {"eig_min": eigenvalues[0], "eig_max": eigenvalues[-1],
                    "condition": eigenvalues[-1] / eigenvalues[0],
                    "condition_f": np.linalg.norm(mass) * np.linalg.norm(np.linalg.inv(mass)),
                    "gie": np.sqrt(np.prod(np.linalg.eigvalsh(jacobian @ np.linalg.solve(mass, jacobian.T)))),
                    "yoshikawa": np.prod(np.linalg.svd(jacobian @ np.linalg.inv(mass), compute_uv=False))}
        for column, name in enumerate(MEASURES):
            assert row[column] == pytest.approx(expected[name], rel=1e-9), name


def test_a_zone_on_a_measure_is_where_it_is_near_its_favourable_end(planar2r):
    analysis = analyze(planar2r, measures=["yoshikawa"], alpha=0.2, grid=41)
    zone, report = analysis.zone, analysis.measures.measure("yoshikawa")
    assert [t.name for t in zone.terms] == ["yoshikawa"] and analysis.elements  # the elements are still reported
    q, _, _ = random_states(planar2r, 400, seed=33)
    w = _planar_closed_forms(planar2r, q)["yoshikawa"]
    expected = (report.max - w) / (report.max - report.min) <= 0.2
    np.testing.assert_array_equal(zone.contains(q), expected)
    assert 0 < zone.fraction < 1
    with pytest.raises(InputError, match="no measure 'size': use one of " + ", ".join(MEASURES)):
        analysis.measures.measure("size")


def test_a_share_sets_the_level_that_leaves_that_share_inside(planar2r):
    zone = analyze(planar2r, measures=["gie", "condition_f"], combine="score", share=0.25, grid=101).zone
    assert zone.fraction == pytest.approx(0.25, abs=0.01)


@pytest.mark.parametrize("kwargs, message", [
    ({"measures": ["condition"]}, "condition has no smooth closed form"),
    ({"measures": ["inertia"]}, "use one of condition_f, gie, yoshikawa"),
    ({"measures": ["gie", "gie"]}, "repeat one"),
    ({"measures": ["gie"], "elements": "diagonal"}, "not both"),
    ({"tool": "nothing"}, "neither a site nor a moving body"),
    ({"alpha": 0.1, "share": 0.3}, "not both"),
    ({"share": 1.0}, "outside (0, 1)"),
])
def test_bad_measure_arguments_are_refused_before_any_work(planar2r, kwargs, message):
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        analyze(planar2r, **kwargs)
