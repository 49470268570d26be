"""Start/goal pairs: drawn inside the zone from a seed, read from a pairs file, written back."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.study import draw_pairs, pairs_csv, read_pairs
from zonetraj.study import pairs as pairs_module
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
    ('pair,start,goal\na,"1,0,0","2,0,0"\na,"1,0,0","3,0,0"\n', "line 3: pair name 'a' is the name of line 2 too"),
    ('pair,start,goal\n../x,"1,0,0","2,0,0"\n', "pair name '../x' is not a plain name"),
    ('start,goal,goal\n"1,0,0","2,0,0","3,0,0"\n', "has the column goal 2 times"),
    ('pair,pair,start,goal\na,b,"1,0,0","2,0,0"\n', "has the column pair 2 times"),
])
def test_a_bad_pairs_file_is_one_clear_error(rpr3, tmp_path, text, message):
    path = tmp_path / "pairs.csv"
    if text is not None:
        path.write_text(text)
    with pytest.raises(InputError) as raised:
        read_pairs(path, rpr3)
    assert message in str(raised.value) and "\n" not in str(raised.value)


@pytest.mark.parametrize("names, expected", [
    (["", "p01"], ["p02", "p01"]),  # the blank row's own name is given below: the first free one
    (["p02", ""], ["p02", "p01"]),
    (["", "p02", ""], ["p01", "p02", "p03"]),
    (["a", "", ""], ["a", "p02", "p03"]),  # a blank row keeps its row's name when it is free
], ids=str)
def test_a_blank_name_beside_given_ones_gets_a_default_name_no_row_has(rpr3, tmp_path, names, expected):
    path = tmp_path / "pairs.csv"
    path.write_text("pair,start,goal\n" + "".join(f'{name},"1,0,0","{2 + k},0,0"\n' for k, name in enumerate(names)))
    assert [p.name for p in read_pairs(path, rpr3)] == expected


def test_a_pairs_file_of_more_than_max_pairs_rows_is_refused_before_its_rows_are_parsed(rpr3, tmp_path, monkeypatch):
    monkeypatch.setattr(pairs_module, "MAX_PAIRS", 5)
    path = tmp_path / "pairs.csv"
    path.write_text("start,goal\n" + '"1,0,0","2,0,0"\n' * 5)
    assert len(read_pairs(path, rpr3)) == 5
    path.write_text("start,goal\n" + '"1,0,0","2,0,0"\n' * 5 + '"bad","row"\n')  # never parsed
    with pytest.raises(InputError, match=r"has more than 5 pairs \(MAX_PAIRS\)"):
        read_pairs(path, rpr3)


def _lines_run(path, robot) -> int:
    """How many lines of zonetraj.study.pairs run (Python's line events, loop iterations
    included) while ``path`` is read: the reader's operation count, independent of the clock."""
    events = 0

    def local(frame, event, arg):
        nonlocal events
        events += event == "line"
        return local

    sys.settrace(lambda frame, event, arg: local if frame.f_code.co_filename == pairs_module.__file__ else None)
    try:
        read_pairs(path, robot)
    finally:
        sys.settrace(None)
    return events


def test_reading_a_pairs_file_takes_time_linear_in_its_rows(rpr3, tmp_path):
    """A quadratic step (a set of the names so far, built at every row) made a 20k-row file take
    40 s: the lines run per row must not grow with the rows (a quadratic reader's double)."""
    counts = []
    for rows in (400, 800):
        path = tmp_path / f"{rows}.csv"
        path.write_text("start,goal\n" + '"1,0,0","2,0,0"\n' * rows)
        counts.append(_lines_run(path, rpr3))
    assert counts[1] / counts[0] < 2.05, counts
