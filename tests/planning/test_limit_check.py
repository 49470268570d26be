"""The whole-motion limit check: the bound of τ's bulge between samples, and the slowed law's τ."""

from __future__ import annotations

import numpy as np

from zonetraj.model import Limits
from zonetraj.planning._checks import _peaks, limit_excess
from zonetraj.planning.planner import straight_line_knots

OMEGA = 7.0  # rad/s of the test sine


def test_the_bound_holds_the_true_peak_of_every_step_and_exceeds_it_by_at_most_h2_over_8_of_the_curvature():
    per_interval, intervals = 5, 4
    t = np.linspace(0.0, 1.0, per_interval * intervals + 1)
    fine = np.linspace(0.0, 1.0, 100 * (len(t) - 1) + 1)
    bound = _peaks(np.sin(OMEGA * t)[:, None], per_interval)[:, 0]
    true = np.abs(np.sin(OMEGA * fine)).reshape(-1)[:-1].reshape(len(t) - 1, 100).max(axis=1)
    h = t[1] - t[0]
    assert np.all(bound >= true - 1e-12)
    assert np.all(bound - true <= 2 * h**2 / 8 * OMEGA**2)  # the ends' drop plus the added bulge


def test_a_kink_at_an_intervals_end_adds_no_bulge():
    per_interval = 4
    t = np.linspace(0.0, 1.0, 2 * per_interval + 1)
    tent = (0.5 - np.abs(t - 0.5))[:, None]  # linear in each interval, the kink at their common end
    bound = _peaks(tent, per_interval)
    np.testing.assert_array_equal(bound, np.maximum(tent[:-1], tent[1:]))


def test_a_speed_factor_checks_the_motion_slowed_by_it_and_several_check_the_worst(rpr3):
    # The straight line of duration T/λ is the line of duration T played at speed λ, exactly.
    start, goal, T, slow = np.array([0.3, -0.4, 0.2]), np.array([2.0, 0.5, 1.5]), 0.8, 0.7
    limits = Limits.for_robot(rpr3)
    at = lambda duration, speeds: limit_excess(rpr3, straight_line_knots(start, goal, duration, 1), limits, 200,
                                               speeds)
    # τ at speed λ is the slower line's; q̇ and q̈ only fall when slowed, so they are checked at speed 1.
    np.testing.assert_allclose(at(T, (slow,))["effort"], at(T / slow, (1.0,))["effort"], rtol=1e-12, atol=1e-12)
    both, own = at(T, (1.0, slow)), at(T, (1.0,))
    np.testing.assert_array_equal(both["effort"], np.maximum(own["effort"], at(T, (slow,))["effort"]))
    for kind in ("velocity", "acceleration"):
        np.testing.assert_array_equal(both[kind], own[kind])


def test_a_jump_of_dry_friction_inside_a_step_takes_either_side_and_adds_no_bulge():
    per_interval = 4
    smooth = np.linspace(1.0, 2.0, 2 * per_interval + 1)[:, None]  # linear: no bulge
    jumps = np.where(np.arange(len(smooth)) < 3, -0.5, 0.5)[:, None]  # F·sgn(q̇) switching between samples 2 and 3
    bound = _peaks(smooth, per_interval, jumps)
    np.testing.assert_allclose(bound, np.maximum(np.abs(smooth[:-1] + jumps[1:]), np.abs(smooth[1:] + jumps[1:])))
    assert bound[2, 0] == smooth[3, 0] + 0.5  # the step of the switch: the larger value with the larger jump
