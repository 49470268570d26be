"""``zonetraj run --placements N``: placements.csv, its figure and the report's section, whose
sentences are the ones computed from the file; a bad N refused in one line."""

from __future__ import annotations

from tests.cli.test_run import run_captured
from zonetraj.study import DEFAULT_SEED
from zonetraj.study.placement_outputs import FIGURE, read_placements
from zonetraj.study.placement_summary import placement_sentences, summarize_placements
from zonetraj.study.placements import COLUMNS, DEFAULT_PER_REGION, REGIONS


def test_run_with_placements_writes_the_rows_and_a_report_section_computed_from_them(tmp_path):
    out = tmp_path / "out"
    status, stdout, _ = run_captured(["run", "planar2r", "--pairs", "1", "--grid", "41", "--intervals", "12",
                                      "--timing", "nlp", "--placements", "1", "--out", str(out)])
    assert status == 0 and "placements.csv" in stdout
    rows = read_placements(out / "placements.csv")
    assert (out / "placements.csv").read_text().splitlines()[0] == ",".join(COLUMNS)
    assert [r["region"] for r in rows] == [r for r in REGIONS for _ in range(DEFAULT_PER_REGION)]
    assert (out / FIGURE).stat().st_size > 0
    report = (out / "report.md").read_text()
    section = report[report.index("## Matched placements"):report.index("## Failures")]
    sentences = placement_sentences(summarize_placements(rows, DEFAULT_SEED))
    assert sentences and all(f"\n\n{s}\n\n" in section for s in sentences)


def test_a_negative_placement_count_is_refused_in_one_line(tmp_path):
    status, _, stderr = run_captured(["run", "--placements", "-1", "--out", str(tmp_path / "x")])
    assert status == 2 and "argument --placements: -1 must be an integer ≥ 0" in stderr
    assert stderr.count("\n") == 1 and not (tmp_path / "x").exists()
