"""The study's controls on rows made by hand: the region column, each region's effect and the
verdict sentence computed from them, whichever way it falls; and the pairs drawn per region."""

from __future__ import annotations

import numpy as np
import pytest

from zonetraj.study import COLUMNS, control_verdicts, read_metrics, region_effects, summarize
from zonetraj.study.controls import controls_blocks, region_seed
from zonetraj.study.document import Table
from zonetraj.study.metrics import metrics_csv

# inside's and outside's / line's energy at T per region and pair: the zone saves most.
ENERGY = {"zone": {"p1": (5.0, 10.0, 6.0), "p2": (4.0, 8.0, 4.4), "p3": (3.0, 5.0, 3.1)},
          "complement": {"p1": (6.0, 8.0, 6.5), "p2": (4.0, 5.0, 4.0), "p3": (2.0, 2.5, 3.0)},
          "random1": {"p1": (9.0, 10.0, 9.5), "p2": (4.0, 4.0, 4.5), "p3": (6.0, 5.0, 6.1)}}
SETTINGS = {"zone": {"fraction": 0.4}, "pairs": 3,
            "controls": [{"region": "complement", "fraction": 0.6, "in_zone": 0.0, "built": "the rest", "pairs": 3},
                         {"region": "random1", "fraction": 0.4, "in_zone": 0.3, "built": "moved", "pairs": 3}]}


def make_rows(energy: dict) -> list[dict]:
    rows = []
    for region, pairs in energy.items():
        for pair, values in pairs.items():
            for mode, value in zip(("inside", "outside", "line"), values):
                row = dict.fromkeys(COLUMNS)
                row.update(region=region, pair=pair, mode=mode, timing="nlp", energy_J=value, duration_s=3.0,
                           model_torque_error=1e-15, max_tracking_error=1e-5, saturation_fraction=0.0, at_goal=True)
                rows.append(row)
    return rows


def median_ratio(energy: dict, region: str, against: int) -> float:
    return float(np.median([v[0] / v[against] for v in energy[region].values()]))


def test_each_regions_effect_is_its_own_rows():
    effects = {e.region: e for e in region_effects(make_rows(ENERGY), SETTINGS)}
    assert list(effects) == ["zone", "complement", "random1"]
    for region, effect in effects.items():
        for k, against in ((1, "outside"), (2, "line")):
            ratios = [v[0] / v[k] for v in ENERGY[region].values()]
            ratio = effect.ratios[against]
            assert ratio.wins == sum(r < 1 - 1e-4 for r in ratios) and ratio.pairs == 3
            assert ratio.ratio.median == pytest.approx(np.median(ratios), rel=1e-15)
    assert effects["complement"].share == 0.6 and effects["random1"].in_zone == 0.3


def test_the_verdict_says_whether_the_zones_effect_exceeds_every_controls():
    sentences = control_verdicts(region_effects(make_rows(ENERGY), SETTINGS))
    zone = median_ratio(ENERGY, "zone", 1)
    assert zone < median_ratio(ENERGY, "complement", 1) and zone < median_ratio(ENERGY, "random1", 1)
    assert sentences[0].startswith("Inside against outside: the zone's median energy change, −50.0 %, is below")
    assert sentences[0].endswith("the zone's effect exceeds its controls'.")
    assert all(median_ratio(ENERGY, "zone", 2) < median_ratio(ENERGY, r, 2) for r in ("complement", "random1"))
    assert sentences[1].endswith("the zone's effect exceeds its controls'.")


def test_swapping_the_zone_with_a_control_swaps_the_verdict():
    swapped = {"zone": ENERGY["complement"], "complement": ENERGY["zone"], "random1": ENERGY["random1"]}
    sentences = control_verdicts(region_effects(make_rows(swapped), SETTINGS))
    assert all("is not below every control's" in s and "does not exceed" in s for s in sentences)
    assert "(complement −50.0 %, random1 +0.0 %)" in sentences[0]


def test_a_tie_with_a_control_is_not_an_excess():
    tied = {**ENERGY, "random1": ENERGY["zone"]}
    assert all("does not exceed" in s for s in control_verdicts(region_effects(make_rows(tied), SETTINGS)))


def test_the_zones_summary_leaves_the_controls_rows_out_and_the_region_column_round_trips(tmp_path):
    rows = make_rows(ENERGY)
    (tmp_path / "metrics.csv").write_text(metrics_csv(rows))
    back = read_metrics(tmp_path / "metrics.csv")
    assert [r["region"] for r in back] == [r["region"] for r in rows] and back[0]["region"] == "zone"
    zone_only = summarize([r for r in rows if r["region"] == "zone"], 0.4)
    assert summarize(rows, 0.4) == zone_only
    assert summarize(rows, 0.6, region="complement").energy_ratios[0].ratio.median == pytest.approx(
        median_ratio(ENERGY, "complement", 1))


def test_the_report_section_tabulates_every_region_and_none_without_controls():
    blocks = controls_blocks(SETTINGS, make_rows(ENERGY))
    table = next(b for b in blocks if isinstance(b, Table))
    assert [row[0] for row in table.rows] == ["zone", "complement", "random1"]
    assert table.rows[1][5:7] == ["3 of 3", f"{median_ratio(ENERGY, 'complement', 1):.3f} (0.775–0.800)"]
    assert controls_blocks({**SETTINGS, "controls": []}, make_rows(ENERGY)) == []


def test_region_seeds_are_their_own_and_fixed_by_the_study_seed():
    seeds = {name: region_seed(0, name) for name in ("complement", "anti", "random1", "random2")}
    assert len(set(seeds.values())) == 4 and seeds == {name: region_seed(0, name) for name in seeds}
    assert region_seed(1, "complement") != seeds["complement"]
