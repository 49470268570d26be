"""The rank correlation and its bootstrap on synthetic data with a known answer, and the
screening on rows whose answer follows by hand."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.layout.predict import correlations, screening, spearman_interval


def test_a_monotone_relation_has_rho_one_and_a_point_interval():
    x = np.linspace(0.0, 1.0, 30)
    assert spearman_interval(x, np.exp(3 * x), seed=0) == pytest.approx((1.0, 1.0, 1.0), abs=1e-12)
    assert spearman_interval(x, -x ** 3, seed=0) == pytest.approx((-1.0, -1.0, -1.0), abs=1e-12)


def test_a_bivariate_normal_has_the_population_rho_in_its_interval():
    r = 0.6
    population = 6 / np.pi * np.arcsin(r / 2)  # Spearman's ρ of a bivariate normal of correlation r
    rng = np.random.default_rng(11)
    x, noise = rng.normal(size=(2, 400))
    y = r * x + np.sqrt(1 - r ** 2) * noise
    rho, lo, hi = spearman_interval(x, y, seed=5)
    assert lo < population < hi and lo < rho < hi
    assert hi - lo < 0.2  # n = 400: the interval's half-width ~ 1.645·(1 − ρ²)/√n
    assert spearman_interval(x, y, seed=5) == (rho, lo, hi)  # seeded


def test_a_constant_side_has_no_rho():
    assert spearman_interval(np.ones(5), np.arange(5.0), seed=0) == (None, None, None)


def _row(share, score, energy, inertia=1.0, on_grid=True):
    return {"zone_share": share, "zone_score": score, "inertia": inertia, "cycle_energy_J": energy,
            "on_grid": on_grid, "source": "grid"}


def test_the_screening_plans_the_zone_predictors_top_k():
    rows = [_row(1.0, 0.2, 5.0), _row(1.0, 0.1, 6.0), _row(0.5, 0.0, 2.0), _row(0.9, 0.3, 4.0),
            _row(0.2, 0.0, None), _row(1.0, 0.0, 1.0, on_grid=False)]
    found = screening(rows, top=2)  # planned grid rows ranked: (1.0, 0.1) 6 J, (1.0, 0.2) 5 J, (0.9) 4, (0.5) 2
    assert found == {"top": 2, "of": 4, "saved_share": 0.5, "screened_best_J": 5.0, "full_best_J": 2.0,
                     "gap_share": pytest.approx(1.5)}
    assert screening(rows, top=None)["top"] == 1


def test_correlations_skip_unplanned_rows():
    rows = [_row(s, 1 - s, e, inertia=e) for s, e in [(0.1, 4.0), (0.5, 3.0), (0.9, 1.0), (0.7, 2.0)]]
    rows.append(_row(1.0, 0.0, None))
    found = {c.predictor: c for c in correlations(rows, seed=0)}
    rhos = [found[name].rho for name in ("zone_share", "zone_score", "inertia")]
    assert rhos == pytest.approx([-1.0, 1.0, 1.0], abs=1e-12)
    assert found["zone_share"].count == 4
