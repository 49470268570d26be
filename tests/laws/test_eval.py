"""MotionLaw.eval: the samples at the sample times; between them the quintic Hermite interpolant,
checked against motions whose interpolation error is known in closed form (zero for degree 5,
c·(t − tₖ)³(t − tₖ₊₁)³ for degree 6 with leading coefficient c, at most max|q⁽⁶⁾|·h⁶/46080 for
any smooth motion); q̇ and q̈ its derivatives (finite differences); τ linear or by inverse dynamics."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.laws import MotionLaw, load_law

H = 0.05  # a coarse sample step, so that the interpolation error stands above rounding
EPS = np.finfo(float).eps
T = np.arange(21) * H
# Per joint: the middle of rpr3's ranges plus a small motion (the arm's ranges do not matter to eval).
BASE = np.array([1.0, 0.1, 0.3])
COEFFS = np.array([[0.0, 0.3, -0.2, 0.5, -0.4, 0.1],   # degree 5, one column per power, one row per joint
                   [0.0, -0.1, 0.2, 0.1, -0.3, 0.15],
                   [0.0, 0.2, 0.4, -0.6, 0.2, -0.05]])
SIXTH = np.array([0.3, -0.2, 0.1])  # degree-6 coefficients


def polynomial(coeffs: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ (m, n) of BASE + Σ coeffs[:, i] tⁱ."""
    polys = [np.polynomial.Polynomial(c) for c in coeffs]
    return tuple(np.column_stack([p.deriv(k)(t) for p in polys]) + (BASE if k == 0 else 0) for k in range(3))


def degree6(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return polynomial(np.column_stack([COEFFS, SIXTH]), t)


def sines(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q = BASE + a sin(ω t), its q̇, q̈; q⁽⁶⁾ = −a ω⁶ sin(ω t)."""
    a, w = np.array([0.5, 0.1, 0.4]), np.array([2.0, 3.0, 4.0])
    arg = np.outer(t, w)
    return BASE + a * np.sin(arg), a * w * np.cos(arg), -a * w ** 2 * np.sin(arg)


@pytest.fixture(scope="module")
def quintic(rpr3):
    return MotionLaw.from_samples(rpr3, (T, *polynomial(COEFFS, T)), method="test")


@pytest.fixture(scope="module")
def toppra_file():
    """A TOPPRA law (accelerations jump between samples) from tests/data."""
    return load_law(Path(__file__).parents[1] / "data" / "law_v1.csv")


def between(law: MotionLaw, per_step: int = 7) -> np.ndarray:
    """Times strictly inside every sample step, ``per_step`` of them."""
    inside = np.linspace(0, 1, per_step + 2)[1:-1]
    return (law.t[:-1, None] + np.diff(law.t)[:, None] * inside).ravel()


@pytest.mark.parametrize("name", ["quintic", "toppra_file"])
def test_eval_at_the_sample_times_gives_the_samples_bit_for_bit(request, name):
    law = request.getfixturevalue(name)
    state = law.eval(law.t)
    for kind in ("q", "qd", "qdd", "tau"):
        assert np.array_equal(getattr(state, kind), getattr(law, kind)), kind
    k = law.t.size // 2
    one = law.eval(float(law.t[k]))
    assert one.q.shape == (law.n,) and np.array_equal(one.qdd, law.qdd[k]) and one.t == law.t[k]


def test_eval_with_the_robot_gives_its_inverse_dynamics_at_the_samples(rpr3, toppra_file):
    tau = toppra_file.eval(toppra_file.t, rpr3).tau
    np.testing.assert_allclose(tau, toppra_file.tau, rtol=1e-12, atol=1e-12 * np.abs(toppra_file.tau).max())


def test_a_degree_5_motion_is_reproduced_between_samples(rpr3, quintic):
    t = between(quintic)
    state = quintic.eval(t)
    # Exact in exact arithmetic; the coefficients of each step cancel to about EPS·|q| / h^k in
    # the k-th derivative (the c₅ term: 12 Δq / 2h⁵, times 5·4… of s³ ≤ h³).
    scale = np.abs(quintic.q).max()
    for k, (got, want) in enumerate(zip((state.q, state.qd, state.qdd), polynomial(COEFFS, t))):
        assert np.abs(got - want).max() <= 1e3 * EPS * scale / H ** k, k
    # τ with the robot: the inverse dynamics of the exact motion at t.
    exact = rpr3.dynamics.inverse(*polynomial(COEFFS, t))
    np.testing.assert_allclose(quintic.eval(t, rpr3).tau, exact, rtol=0, atol=1e-9 * np.abs(exact).max())


def test_a_degree_6_motion_is_off_by_the_hermite_remainder(rpr3):
    law = MotionLaw.from_samples(rpr3, (T, *degree6(T)), method="test")
    t = between(law)
    k = np.minimum(np.searchsorted(T, t, side="right") - 1, T.size - 2)
    remainder = ((t - T[k]) ** 3 * (t - T[k + 1]) ** 3)[:, None] * SIXTH  # q⁽⁶⁾/6! = c
    error = degree6(t)[0] - law.eval(t).q
    rounding = 1e3 * EPS * np.abs(law.q).max()
    np.testing.assert_allclose(error, remainder, rtol=0, atol=rounding)
    assert np.abs(remainder).max() > 100 * rounding  # |c|·(h/2)⁶ at the steps' middles, well above rounding


def test_a_smooth_motion_is_within_the_interpolation_bound(rpr3):
    law = MotionLaw.from_samples(rpr3, (T, *sines(T)), method="test")
    t = between(law, 25)
    sixth = np.array([0.5 * 2.0 ** 6, 0.1 * 3.0 ** 6, 0.4 * 4.0 ** 6])  # max |a ω⁶ sin|
    bound = sixth * H ** 6 / 46080 + 1e3 * EPS * np.abs(law.q).max()
    error = np.abs(law.eval(t).q - sines(t)[0]).max(axis=0)
    assert np.all(error <= bound), (error, bound)
    assert np.all(error >= 0.5 * sixth * H ** 6 / 46080)  # and the bound is not loose: a real error


def third_and_fourth(motion, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """max |q⁽³⁾| and |q⁽⁴⁾| (n,) of ``motion`` over ``t``, from five-point differences of its q̈
    (errors ~1e-6 of them, far below the 1.5 margin they get below)."""
    d = 1e-3
    qdd = [motion(t + j * d)[2] for j in (-2, -1, 0, 1, 2)]
    third = (qdd[0] - 8 * qdd[1] + 8 * qdd[3] - qdd[4]) / (12 * d)
    fourth = (-qdd[0] + 16 * qdd[1] - 30 * qdd[2] + 16 * qdd[3] - qdd[4]) / (12 * d ** 2)
    return np.abs(third).max(axis=0), np.abs(fourth).max(axis=0)


@pytest.mark.parametrize("motion", [lambda t: polynomial(COEFFS, t), sines], ids=["degree 5", "sines"])
def test_finite_differences_of_q_and_qd_agree_with_qd_and_qdd(rpr3, motion):
    # Central differences are off by δ²/6·max|f'''| (Taylor) plus rounding ~EPS·|q|/(hᵏ·δ) for
    # the k-th derivative f. The interpolant's third and fourth derivatives are the motion's
    # (degree 5: exactly; sines: to ~36 h²·max|q⁽⁶⁾|/720, 0.2 % of them here), so the motion's
    # maxima with a 1.5 margin bound them. At times just beside a sample (t ± δ straddles it)
    # q is C² and its third derivative bounded, so the bound holds for q there too.
    law = MotionLaw.from_samples(rpr3, (T, *motion(T)), method="test")
    rng = np.random.default_rng(7)
    delta = 1e-4
    inside = (T[:-1, None] + H * rng.uniform(0.1, 0.9, (T.size - 1, 10))).ravel()
    straddling = T[1:-1] + 0.3 * delta
    third, fourth = third_and_fourth(motion, np.linspace(0, T[-1], 2001))
    checks = [(inside, "q", "qd", third, 0), (inside, "qd", "qdd", fourth, 1), (straddling, "q", "qd", third, 0)]
    for t, f, df, bound, k in checks:
        plus, minus, mid = law.eval(t + delta), law.eval(t - delta), law.eval(t)
        fd = (getattr(plus, f) - getattr(minus, f)) / (2 * delta)
        tol = delta ** 2 / 6 * 1.5 * bound + 1e3 * EPS * np.abs(law.q).max() / (H ** k * delta)
        error = np.abs(fd - getattr(mid, df)).max(axis=0)
        assert np.all(error <= tol), (f, error, tol)
        assert np.all(np.abs(getattr(mid, df)).max(axis=0) > 1e3 * tol)  # the check is not vacuous


@pytest.mark.parametrize("t, match", [
    (-1e-9, r"t = -1e-09 s is outside the law's time range \[0.0, 1.0\] s"),
    (1.0 + 1e-9, r"t = 1.000000001 s is outside the law's time range \[0.0, 1.0\] s"),
    ([0.5, 2.0], r"t = 2.0 s is outside"),
    (math.nan, "finite"),
    ([[0.1, 0.2]], "1-D"),
])
def test_eval_refuses_times_it_cannot_give(quintic, t, match):
    with pytest.raises(InputError, match=match):
        quintic.eval(t)


def test_linear_tau_between_samples(quintic):
    t = between(quintic)
    tau = quintic.eval(t).tau
    for j in range(quintic.n):
        np.testing.assert_allclose(tau[:, j], np.interp(t, quintic.t, quintic.tau[:, j]), rtol=1e-14, atol=1e-14)
