"""The cycle as one law: joins continuous in q and q̇, dwells holding τ = G(q) as MuJoCo's
mj_inverse at rest gives it, segment energies adding up to the law's, and MuJoCo's tracking
replay of the whole cycle ending where it started."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from zonetraj.cells.cycle import cycle_parts, join_laws
from zonetraj.errors import InputError
from zonetraj.laws import nlp_law
from zonetraj.model.energy import mechanical_energy_J
from zonetraj.model.limits import Limits
from zonetraj.planning import plan
from zonetraj.replay import track_replay

A = np.array([1.0, 0.0, 0.3])
B = np.array([2.0, 0.2, -0.4])
DWELLS = (0.3, 0.2)
WAIT = 0.25


@pytest.fixture(scope="module")
def moves(rpr3):
    limits = Limits.for_robot(rpr3)
    # Well above the shortest durations: a law at its effort limit leaves the feedback no margin.
    there = plan(rpr3, A, B, None, "free", "energy", duration_s=2.5)
    back = plan(rpr3, B, A, None, "free", "energy", duration_s=2.0)
    return [("there", nlp_law(rpr3, there, limits)), ("back", nlp_law(rpr3, back, limits))]


@pytest.fixture(scope="module")
def cycle(rpr3, moves):
    limits = Limits.for_robot(rpr3)
    return join_laws(rpr3, cycle_parts(moves, DWELLS, rpr3, limits, wait_s=WAIT), limits)


def test_the_segments_follow_each_other_and_fill_the_law(cycle, moves):
    kinds = [s.kind for s in cycle.segments]
    assert kinds == ["move", "dwell", "move", "dwell", "wait"]
    for before, after in zip(cycle.segments[:-1], cycle.segments[1:]):
        assert after.start_s == pytest.approx(before.end_s, abs=1e-12)
    assert cycle.segments[-1].end_s == pytest.approx(cycle.law.duration_s, abs=1e-9)
    expected = sum(law.duration_s for _, law in moves) + sum(DWELLS) + WAIT
    assert cycle.law.duration_s == pytest.approx(expected, abs=len(cycle.segments) * cycle.law.dt)
    assert np.allclose(np.diff(cycle.law.t), cycle.law.dt, rtol=0, atol=1e-9)


def test_q_and_qd_are_continuous_at_every_join(cycle, moves):
    law = cycle.law
    for segment in cycle.segments[1:]:
        k = round(segment.start_s / law.dt)
        move = dict(moves).get(segment.name)
        if move is not None:  # a move starts here: the joined law holds its samples from k on
            assert np.array_equal(law.q[k:k + len(move.t)], move.q)
            assert np.array_equal(law.qd[k:k + len(move.t)], move.qd)
        # either side of the join: the same q, and q̇ = 0 (every part is at rest at its ends)
        assert np.abs(law.q[k] - law.q[k - 1]).max() <= np.abs(law.qd[k - 1]).max() * law.dt + 1e-12
        assert np.abs(law.qd[k]).max() <= 1e-9
        assert np.array_equal(law.q[k], law.q[k + 1]) or segment.kind == "move"


def test_a_dwell_holds_mujocos_gravity_torque(rpr3, cycle):
    model = rpr3.mujoco_model()
    data = mujoco.MjData(model)
    law = cycle.law
    for segment in cycle.segments:
        if segment.kind == "move":
            continue
        inside = (law.t > segment.start_s + law.dt / 2) & (law.t < segment.end_s - law.dt / 2)
        for k in np.flatnonzero(inside)[:: max(1, inside.sum() // 5)]:
            assert np.all(law.qd[k] == 0) and np.all(law.qdd[k] == 0)
            data.qpos[:], data.qvel[:], data.qacc[:] = law.q[k], 0.0, 0.0
            mujoco.mj_inverse(model, data)
            assert np.allclose(law.tau[k], data.qfrc_inverse, rtol=1e-9, atol=1e-9)


def test_the_cycle_law_passes_the_laws_check(rpr3, cycle):
    report = cycle.law.check(rpr3)
    assert report.ok, [f.line() for f in report.failures()]


def test_the_segment_energies_add_up_to_the_cycles(cycle):
    law = cycle.law
    assert cycle.energy_J == pytest.approx(mechanical_energy_J(law.t, law.tau, law.qd), rel=1e-12)
    assert all(s.energy_J == 0 for s in cycle.segments if s.kind != "move")  # still: no mechanical work


def test_laws_that_do_not_meet_are_refused(rpr3, moves):
    limits = Limits.for_robot(rpr3)
    (_, there), _ = moves
    with pytest.raises(InputError, match=r"ends .* away from where move 'again' starts"):
        join_laws(rpr3, [("move", "there", there), ("move", "again", there)], limits)


def test_mujoco_tracks_the_whole_cycle_back_to_its_start(rpr3, cycle):
    replay = track_replay(rpr3, cycle.law)
    assert not replay.failures()
    assert np.array_equal(cycle.law.q[-1], cycle.law.q[0])  # the cycle law itself is closed
    assert np.all(np.abs(replay.q[-1] - cycle.law.q[0]) <= replay.goal_tolerance)
