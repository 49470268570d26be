"""Start/goal pairs: drawn inside the zone from a seed, read from a pairs file, written back."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.study import draw_pairs, pairs_csv, read_pairs
from zonetraj.study.pairs import ENDPOINT_MARGIN, MIN_PAIR_DISTANCE


def test_drawn_pairs_are_real_motions_inside_one_part_of_the_zone(rpr3, rpr3_zone):
    pairs = draw_pairs(rpr3, rpr3_zone, 12, seed=3)
    width = np.ptp(rpr3.bounds, axis=1)
    assert [p.name for p in pairs] == [f"p{k:02d}" for k in range(1, 13)]
    for pair in pairs:
        for q in (pair.start, pair.goal):
            assert rpr3_zone.contains(q) and rpr3_zone.g(q) <= -2 * ENDPOINT_MARGIN
            assert np.all(rpr3.bounds[:, 0] <= q) and np.all(q <= rpr3.bounds[:, 1])
        assert rpr3_zone.part(pair.start) == rpr3_zone.part(pair.goal)
        assert np.linalg.norm((pair.goal - pair.start) / width) >= MIN_PAIR_DISTANCE


def test_the_same_seed_draws_the_same_pairs_and_a_larger_count_extends_them(rpr3, rpr3_zone):
    five, three, again = (draw_pairs(rpr3, rpr3_zone, n, seed=7) for n in (5, 3, 3))
    other = draw_pairs(rpr3, rpr3_zone, 3, seed=8)
    for a, b, c in zip(five, three, again):
        assert np.array_equal(a.start, b.start) and np.array_equal(a.goal, b.goal)
        assert np.array_equal(b.start, c.start) and np.array_equal(b.goal, c.goal)
    assert not np.array_equal(other[0].start, three[0].start)


def test_a_zone_too_small_to_draw_from_is_an_input_error(rpr3):
    from zonetraj.zones import analyze

    tiny = analyze(rpr3, alpha=1e-6, grid=41).zone
    with pytest.raises(InputError, match="drew only 0 of 1 start/goal pairs inside the zone"):
        draw_pairs(rpr3, tiny, 1, seed=0)


def test_pairs_written_and_read_back_are_the_same(rpr3, rpr3_zone, tmp_path):
    pairs = draw_pairs(rpr3, rpr3_zone, 4, seed=1)
    path = tmp_path / "pairs.csv"
    path.write_text(pairs_csv(pairs))
    back = read_pairs(path, rpr3)
    assert [p.name for p in back] == [p.name for p in pairs]
    for a, b in zip(pairs, back):
        assert np.array_equal(a.start, b.start) and np.array_equal(a.goal, b.goal)


def test_a_pairs_file_without_names_gets_numbered_pairs(rpr3, tmp_path):
    path = tmp_path / "pairs.csv"
    path.write_text('start,goal\n"1.0,0.1,0.2","4.0,-0.1,-1.0"\n"0.5 0 0","2 0.3 1"\n')
    pairs = read_pairs(path, rpr3)
    assert [p.name for p in pairs] == ["p01", "p02"]
    assert pairs[1].goal.tolist() == [2.0, 0.3, 1.0]


@pytest.mark.parametrize("text, message", [
    (None, "cannot read it"),
    ("", "has no column start or goal"),
    ("begin,goal\n", "has no column start"),
    ('start,goal,speed\n"1,0,0","2,0,0",3\n', "has unknown column(s) speed"),
    ("start,goal\n", "has no pairs"),
    ('start,goal\n"1,0","2,0,0"\n', "line 2, start: '1,0' must be 3 finite numbers"),
    ('start,goal\n"1,0,0",2,0,0\n', "line 2: expected 2 cells"),
    ('start,goal\n"1,0,0","2,x,0"\n', "line 2, goal: '2,x,0' is not a list of numbers"),
    ('start,goal\n"1,0,0","2,0.7,0"\n', "line 2, goal: q2 = 0.7 not in [-0.5, 0.5]"),
    ('start,goal\n"1,0,0","1,0,0"\n', "line 2: start equals goal"),
    ('pair,start,goal\na,"1,0,0","2,0,0"\na,"1,0,0","3,0,0"\n', "line 3: pair name 'a' is repeated"),
    ('pair,start,goal\n../x,"1,0,0","2,0,0"\n', "pair name '../x' is repeated or not a plain name"),
])
def test_a_bad_pairs_file_is_one_clear_error(rpr3, tmp_path, text, message):
    path = tmp_path / "pairs.csv"
    if text is not None:
        path.write_text(text)
    with pytest.raises(InputError) as raised:
        read_pairs(path, rpr3)
    assert message in str(raised.value) and "\n" not in str(raised.value)
