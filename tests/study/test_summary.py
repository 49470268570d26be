"""The study's summary and verdicts on rows made by hand: counts, ratios, ties, failures, and
the sentences that state them."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.study import COLUMNS, representative_pair, summarize, verdicts
from zonetraj.study.comparison import FREE_IS_INSIDE
from zonetraj.study.summary import Spread, energy_sentence, percent_change

# Energy at T (nlp) and TOPPRA duration per pair and mode; pair p4's outside plan failed.
ENERGY = {"p1": {"inside": 5.0, "free": 5.0, "outside": 8.0, "naive": 9.0, "line": 7.0},
          "p2": {"inside": 4.0, "free": 3.5, "outside": 3.0, "naive": 6.0, "line": 5.5},
          "p3": {"inside": 2.0, "free": 2.0, "outside": 4.0, "naive": 3.0, "line": 2.5},
          "p4": {"inside": 6.0, "free": 5.0, "outside": None, "naive": 7.0, "line": 6.5}}
DURATION = {"inside": 2.0, "free": 1.9, "outside": 2.5, "naive": 1.2, "line": 1.2}
ZONE_TIME = {"inside": 1.0, "free": 0.8, "outside": 0.2, "naive": 0.6, "line": 0.5}


def make_rows() -> list[dict]:
    rows = []
    for pair, energies in ENERGY.items():
        for mode, energy in energies.items():
            for timing in ("nlp", "toppra"):
                row = dict.fromkeys(COLUMNS)
                row.update(pair=pair, mode=mode, timing=timing)
                if energy is None:
                    row.update(failed_stage="planning", error="IPOPT failed",
                               solver_status="Infeasible_Problem_Detected")
                else:
                    row.update(energy_J=energy if timing == "nlp" else 2 * energy,
                               duration_s=3.0 if timing == "nlp" else DURATION[mode] * (1 + 0.1 * int(pair[1])),
                               zone_time_fraction=ZONE_TIME[mode], model_torque_error=1e-15, max_tracking_error=1e-5,
                               saturation_fraction=0.0, at_goal=True)
                if (pair, mode, timing) == ("p3", "outside", "toppra"):
                    row["model_torque_error"] = 1e-2  # MuJoCo's joint-limit constraint at the end of a range
                if mode == "free" and energies["free"] == energies["inside"]:
                    row["notes"] = FREE_IS_INSIDE
                rows.append(row)
    return rows


@pytest.fixture(scope="module")
def summary():
    return summarize(make_rows(), zone_fraction=0.4)


def test_inside_against_each_mode_counts_wins_ties_and_losses(summary):
    ratios = {r.against: r for r in summary.energy_ratios}
    for mode in ("free", "outside", "naive", "line"):
        expected = [ENERGY[p]["inside"] / ENERGY[p][mode] for p in ENERGY if ENERGY[p][mode] is not None]
        ratio = ratios[mode]
        assert ratio.pairs == len(expected)
        assert ratio.wins == sum(r < 1 for r in expected) and ratio.ties == sum(r == 1 for r in expected)
        assert ratio.losses == sum(r > 1 for r in expected)
        assert (ratio.ratio.q1, ratio.ratio.median, ratio.ratio.q3) == pytest.approx(
            tuple(np.percentile(expected, [25, 50, 75])))


def test_each_mode_is_summarized_with_its_wins(summary):
    modes = {m.mode: m for m in summary.modes}
    assert list(modes) == ["inside", "free", "outside", "naive", "line"]
    assert modes["outside"].energy_J.count == 3 and modes["outside"].failed_rows == 2
    assert modes["inside"].energy_J.median == pytest.approx(np.median([5, 4, 2, 6]))
    lowest = {m: sum(v == min(x for x in ENERGY[p].values() if x is not None) for p in ENERGY
                     if (v := ENERGY[p][m]) is not None) for m in modes}
    assert {m: s.lowest_energy for m, s in modes.items()} == lowest
    assert modes["naive"].shortest == 4 and modes["line"].shortest == 4 and modes["inside"].shortest == 0
    assert modes["inside"].fast_energy_J.median == pytest.approx(2 * np.median([5, 4, 2, 6]))


def test_the_timing_share_and_the_zone_numbers(summary):
    shares = [(e["naive"] - e["line"]) / (e["naive"] - e["inside"])
              for e in ENERGY.values() if e["naive"] > e["inside"]]
    assert summary.timing_share.median == pytest.approx(np.median(shares))
    assert summary.free_zone_time.median == ZONE_TIME["free"] and summary.free_is_inside == 2
    assert summary.naive_zone_time.median == ZONE_TIME["naive"] and summary.zone_fraction == 0.4
    assert summary.failed_pairs == 1 and summary.pairs == 4 and summary.replayed == 38
    assert summary.model_agreeing == 37 and summary.model_torque_error == 1e-2


def test_saturated_laws_the_timing_shares_guard_and_time_optimal_duration_ratios():
    """Rows whose expected numbers follow from their construction: two saturated laws; a pair
    p5 where inside saved nothing over naive (no timing share: the share of a saving needs one);
    equal-duration laws of equal durations, so that only the time-optimal ones tell modes apart."""
    rows = make_rows()
    saturated = {("p2", "outside", "toppra"), ("p1", "naive", "nlp")}
    for row in rows:
        if (row["pair"], row["mode"], row["timing"]) in saturated:
            row["saturation_fraction"] = 0.05
    extra = [dict(row, pair="p5") for row in rows if row["pair"] == "p1"]
    for row in extra:
        if row["mode"] == "naive" and row["timing"] == "nlp":
            row["energy_J"], row["saturation_fraction"] = 4.0, 0.0  # below inside's 5.0
    summary = summarize(rows + extra, zone_fraction=0.4)
    assert summary.saturated == len(saturated) < summary.replayed
    assert f"{len(saturated)} of {summary.replayed} laws saturated an actuator" in verdicts(summary)[-2]
    energy = {**ENERGY, "p5": {**ENERGY["p1"], "naive": 4.0}}
    shares = [(e["naive"] - e["line"]) / (e["naive"] - e["inside"]) for e in energy.values()
              if e["naive"] > e["inside"]]
    assert summary.timing_share.count == len(shares) == len(energy) - 1
    assert summary.timing_share.median == pytest.approx(np.median(shares))
    for ratio in summary.duration_ratios:  # TOPPRA durations: DURATION[mode] × (1 + 0.1 k) in pair pk
        assert ratio.ratio.median == pytest.approx(DURATION["inside"] / DURATION[ratio.against])
        wins = DURATION["inside"] < DURATION[ratio.against]
        assert (ratio.wins, ratio.losses) == ((ratio.pairs, 0) if wins else (0, ratio.pairs))


def test_verdicts_state_the_computed_numbers_whichever_way_they_fall(summary):
    sentences = verdicts(summary)
    outside = next(r for r in summary.energy_ratios if r.against == "outside")
    assert (f"inside used less energy than outside in {outside.wins} of 3 pairs, median "
            f"{percent_change(outside.ratio.median)}") in sentences[1]
    assert outside.wins == 2  # p2 went the other way: the sentence says 2 of 3, not "always"
    free = sentences[0]
    assert "than the free optimum in 0 of 4 pairs, as much in 2" in free
    assert any("1 of 4 pairs had a failed step" in s for s in sentences)
    assert any("the effort of 37 of 38 laws agreed with zonetraj's model within 1e-06" in s for s in sentences)
    assert any("in 2 of 4 pairs it is the inside plan itself" in s for s in sentences)
    assert percent_change(0.72) == "−28.0 %" and percent_change(1.05) == "+5.0 %"


def test_the_representative_pair_has_the_median_inside_outside_ratio():
    rows = make_rows()
    ratios = {p: e["inside"] / e["outside"] for p, e in ENERGY.items() if e["outside"]}
    middle = np.median(list(ratios.values()))
    assert representative_pair(rows) == min(ratios, key=lambda p: abs(ratios[p] - middle))


def test_a_spread_of_nothing_is_empty():
    assert Spread.of([]) == Spread(0, None, None, None)
    assert Spread.of([None, 2.0]) == Spread(1, 2.0, 2.0, 2.0)


def test_the_verdict_under_each_energy_model_is_computed_from_that_models_column():
    """Rows whose bus energy reverses the mechanical ordering against naive: the summary by the
    bus model counts from ``energy_bus_J``, and the per-model table holds every model's ratios
    (none where the rows lack a model)."""
    rows = make_rows()
    for row in rows:
        if row["energy_J"] is not None:
            row["energy_bus_J"] = row["energy_J"] * (2.0 if row["mode"] == "inside" else 1.0)
    by_bus = summarize(rows, zone_fraction=0.4, energy="bus")
    assert by_bus.energy_model == "bus"
    ratios = {r.against: r for r in by_bus.energy_ratios}
    expected = [2 * ENERGY[p]["inside"] / ENERGY[p]["naive"] for p in ENERGY]
    assert ratios["naive"].wins == sum(r < 1 for r in expected)
    assert ratios["naive"].ratio.median == pytest.approx(float(np.median(expected)))
    assert verdicts(by_bus)[0].startswith("At equal duration inside used less bus energy than")
    table = {v.model: {r.against: r for r in v.ratios} for v in by_bus.energy_models}
    assert set(table["mechanical"]) == {"outside", "naive", "line"}
    for mode in ("outside", "naive", "line"):
        assert table["bus"][mode] == ratios[mode]
        assert table["mechanical"][mode] == {r.against: r for r in summarize(rows, 0.4).energy_ratios}[mode]
        assert table["copper"][mode].pairs == 0


def test_a_mode_that_drew_no_bus_energy_counts_by_the_difference_without_a_ratio():
    """naive's bus energy 0 (a motion that only descends): inside loses where it drew some, ties
    where it drew none, and the median ratio is over the other pairs, as the sentence says."""
    rows = make_rows()
    zero = {"p1": 0.0, "p2": 0.0}  # naive drew nothing; inside draws its energy in p1 and nothing in p2
    for row in rows:
        if row["energy_J"] is not None:
            naive_zero = row["mode"] == "naive" and row["pair"] in zero
            row["energy_bus_J"] = zero[row["pair"]] if naive_zero else row["energy_J"]
            if (row["pair"], row["mode"]) == ("p2", "inside"):
                row["energy_bus_J"] = 0.0
    naive = {r.against: r for r in summarize(rows, 0.4, energy="bus").energy_ratios}["naive"]
    rated = [ENERGY[p]["inside"] / ENERGY[p]["naive"] for p in ("p3", "p4")]
    assert (naive.wins, naive.ties, naive.losses) == (sum(r < 1 for r in rated), 1, 1 + sum(r > 1 for r in rated))
    assert naive.ratio.count == len(rated) and naive.ratio.median == pytest.approx(float(np.median(rated)))
    assert "over the 2 with a ratio" in energy_sentence(naive, "bus")
