"""The whole pipeline on a 7-joint industrial arm from its vendor's URDF: `zonetraj analyze panda`
and a one-pair `zonetraj run panda` — the study's every mode planned (inside between two of its
zone's points), timed and replayed in MuJoCo through the motors the URDF lacks. (`zonetraj plan`
itself is tested on rpr3, tests/cli/test_plan.py.)"""

from __future__ import annotations

import pytest

from zonetraj.cli import main
from zonetraj.planning import MODES
from zonetraj.study import read_metrics
from zonetraj.zones import SELECTIVE_SHARE, load_zone_analysis

pytestmark = pytest.mark.slow
INTERVALS = ["--intervals", "16"]  # a coarse plan: the point is the pipeline, not the optimum


@pytest.fixture(scope="module")
def analysed(tmp_path_factory):
    out = tmp_path_factory.mktemp("panda-zone")
    assert main(["analyze", "panda", "--no-figures", "--out", str(out)]) == 0
    return out / "zone.json"


def test_the_pandas_default_zone_is_selective_and_built_on_its_inertia_diagonal(analysed):
    analysis = load_zone_analysis(analysed)
    assert analysis.zone.fraction < SELECTIVE_SHARE
    assert [t.name for t in analysis.zone.terms] == ["m11", "m22", "m33", "m44", "m55", "m66"]
    assert analysis.selection.startswith("automatic: the paper's union")
    assert analysis.measures.rank == 3 and analysis.measures.tool == "panda_link7"


def test_a_one_pair_study_plans_times_and_replays_every_mode(tmp_path):
    out = tmp_path / "run"
    # The zone's study alone: the controls are tested on rpr3 (tests/study/test_controls.py), and
    # on the Panda the complement's outside TOPPRA law of this pair reaches a joint's range end,
    # where MuJoCo's limit constraint adds 5.8e-4 of the effort limit (docs/study.md, "What did
    # not go cleanly", has the same on rpr3's p49).
    main(["run", "panda", "--pairs", "1", "--seed", "3", *INTERVALS, "--controls", "none", "--out", str(out)])
    rows = read_metrics(out / "metrics.csv")
    assert {r["mode"] for r in rows} == set(MODES)
    replayed = [r for r in rows if r["energy_J"] is not None]
    assert {r["mode"] for r in replayed} >= {"free", "outside", "naive", "line"}
    for r in replayed:  # MuJoCo's torques are zonetraj's (1e-6 of the effort limits, docs/replay.md)
        assert r["model_torque_error"] <= 1e-6
    assert (out / "report.html").is_file()
