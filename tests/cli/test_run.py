"""``zonetraj run``: the study on the paper's arm — its files, the report's numbers against
metrics.csv, the same seed giving the same file, pairs files, --render — and its user errors."""

from __future__ import annotations

import contextlib
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.documented import assert_as_printed, markdown_table, numbers
from zonetraj.cli import main
from zonetraj.laws import load_law
from zonetraj.model import ENERGY_MODELS
from zonetraj.planning import MODES
from zonetraj.study import COLUMNS, read_metrics
from zonetraj.study.summary import DESCRIPTIONS, TIE_RTOL

# The smallest study that still has every mode, both timings and a spread: 3 pairs on a coarse
# zone grid with 20 B-spline spans.
SMALL = ["--pairs", "3", "--seed", "7", "--grid", "41", "--intervals", "20"]
REQUIRED = ["region", "pair", "mode", "timing", "law", "duration_s", "energy_J", "positive_work_J", "effort_integral",
            "peak_effort_fraction", "max_tracking_error", "saturation_fraction", "zone_time_fraction",
            "model_torque_error", "solver_status", "error"]


def run_captured(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


def run_process(argv: list[str], **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "zonetraj.cli", *argv], capture_output=True, text=True,
                          env={**os.environ, **env})


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    status, stdout, stderr = run_captured(["run", *SMALL, "--render", "--out", str(out)])
    return out, status, stdout, stderr


@pytest.fixture(scope="module")
def all_rows(study):
    return read_metrics(study[0] / "metrics.csv")


@pytest.fixture(scope="module")
def rows(all_rows):
    """The zone's rows (the controls' are the same study in other regions)."""
    return [r for r in all_rows if r["region"] == "zone"]


def values(rows, mode, timing, column):
    return [r[column] for r in rows if r["mode"] == mode and r["timing"] == timing and r[column] is not None]


def test_run_writes_every_file_with_consistent_rows(study, rows, all_rows):
    out, status, stdout, _ = study
    assert status == (1 if any(r["error"] for r in all_rows) else 0)
    for name in ("report.html", "report.md", "metrics.csv", "pairs.csv", "study.json", "timings.json", "zone.json",
                 "figures/zone.png", "figures/paths.png", "figures/motion.png", "figures/distributions.png",
                 "figures/ratios.png"):
        assert (out / name).is_file(), name
    header = (out / "metrics.csv").read_text().splitlines()[0].split(",")
    assert header == list(COLUMNS) and set(REQUIRED) <= set(header)
    expected = [(p, m, t) for p in ("p01", "p02", "p03") for m in MODES for t in ("nlp", "toppra")]
    regions = ("zone", "complement", "random1")  # the default controls
    assert [(r["region"], r["pair"], r["mode"], r["timing"]) for r in all_rows] == [
        (region, *row) for region in regions for row in expected]
    settings = json.loads((out / "study.json").read_text())["settings"]
    assert [c["region"] for c in settings["controls"]] == list(regions[1:])
    for control in settings["controls"]:
        folder = out / "regions" / control["region"]
        assert (folder / "zone.json").is_file() and (folder / "pairs.csv").is_file()
        assert len(control["starts"]) == control["pairs"] == 3
    for row in all_rows:
        if row["law"] is None:
            assert row["error"], row
            continue
        law_csv = out / row["law"]
        assert law_csv.is_file() and law_csv.with_name("law.json").is_file()
        assert law_csv.with_name("replay.json").is_file()
        assert (law_csv.parents[1] / "plan.json").is_file() and (law_csv.parents[1] / "path.csv").is_file()
        law = load_law(law_csv)
        assert law.method == row["timing"] and law.duration_s == row["duration_s"]
        assert law.energy_J == row["model_energy_J"]  # the file holds the law the row describes
    assert "wrote" in stdout and "report.html" in stdout


def test_the_reports_numbers_are_the_ones_in_metrics_csv(study, rows):
    out, _, stdout, _ = study
    report = str(out / "report.md")
    spread = lambda v: np.percentile(v, [50, 25, 75])
    table = markdown_table(report, "| mode | pairs |")
    assert [line["mode"] for line in table] == list(MODES)
    for line in table:
        mode = line["mode"]
        energy = values(rows, mode, "nlp", "energy_J")
        assert int(line["pairs"]) == len(energy)
        for printed, value in zip(numbers(line["energy at T, J: median (IQR)"]), spread(energy)):
            assert_as_printed(value, printed, f"{mode} energy")
        for printed, value in zip(numbers(line["toppra duration, s: median (IQR)"]),
                                  spread(values(rows, mode, "toppra", "duration_s"))):
            assert_as_printed(value, printed, f"{mode} toppra duration")
    energy = {m: {r["pair"]: r["energy_J"] for r in rows if r["mode"] == m and r["timing"] == "nlp"} for m in MODES}
    for line in markdown_table(report, "| against |"):
        mode = line["against"]
        ratios = [energy["inside"][p] / energy[mode][p] for p in energy["inside"]
                  if energy["inside"][p] is not None and energy[mode].get(p) is not None]
        assert int(line["pairs"]) == len(ratios)
        assert int(line["inside used less energy"]) == sum(r < 1 - TIE_RTOL for r in ratios)
        for printed, value in zip(numbers(line["energy ratio inside/mode: median (IQR)"]), spread(ratios)):
            assert_as_printed(value, printed, f"inside/{mode}")
        sentence = next(s for s in stdout.splitlines() if f"less energy than {DESCRIPTIONS[mode]} in" in s)
        assert f"in {int(line['inside used less energy'])} of {len(ratios)} pairs" in sentence
    verdict = [line for line in Path(report).read_text().split("## Verdict")[1].split("##")[0].splitlines()
               if line.startswith("- ")]
    printed = [s for s in stdout.splitlines() if s.startswith("- ") and not s.startswith("- controls: ")]
    assert verdict == printed  # the same sentences everywhere
    page = (out / "report.html").read_text()
    assert all(cell in page for line in table for cell in line.values())  # the HTML carries the same table
    assert page.count("data:image/png;base64,") >= 4 and "<link" not in page
    assert json.loads((out / "study.json").read_text())["verdicts"] == [s[2:] for s in verdict]


def test_the_controls_table_is_what_each_regions_rows_give(study, all_rows):
    """Per region, inside over outside and over line per pair (nlp energies) as the report prints
    them, and the verdict sentence from the printed medians."""
    out, _, stdout, _ = study
    table = markdown_table(str(out / "report.md"), "| region | built |")
    assert [line["region"] for line in table] == ["zone", "complement", "random1"]
    medians = {}
    for line in table:
        region = line["region"]
        for against in ("outside", "line"):
            energy = {m: {r["pair"]: r["energy_J"] for r in all_rows if r["region"] == region and r["mode"] == m
                          and r["timing"] == "nlp" and r["energy_J"] is not None} for m in ("inside", against)}
            ratios = [energy["inside"][p] / energy[against][p] for p in energy["inside"] if p in energy[against]]
            printed = line[f"inside used less than {against}"]
            assert printed.startswith(f"{sum(r < 1 - TIE_RTOL for r in ratios)} of {len(ratios)}"), region
            for shown, value in zip(numbers(line[f"energy ratio inside/{against}: median (IQR)"]),
                                    np.percentile(ratios, [50, 25, 75])):
                assert_as_printed(value, shown, f"{region} inside/{against}")
            medians[region, against] = np.median(ratios)
    for against in ("outside", "line"):
        exceeds = all(medians["zone", against] < medians[c, against] for c in ("complement", "random1"))
        sentence = next(s for s in stdout.splitlines() if s.startswith(f"- controls: Inside against {against}:"))
        assert sentence.endswith("exceeds its controls'." if exceeds else "does not exceed its controls'.")
    section = (out / "report.md").read_text().split("## Controls")[1].split("##")[0]
    bullets = [line[2:] for line in section.splitlines() if line.startswith("- ")]
    assert bullets == [s.removeprefix("- controls: ") for s in stdout.splitlines() if s.startswith("- controls: ")]
    assert json.loads((out / "study.json").read_text())["controls"]["verdicts"] == bullets


def test_render_embeds_a_video_of_inside_and_outside_or_says_why_not(study):
    out, _, _, stderr = study
    video = out / "figures" / "inside_outside.gif"
    if not video.exists():
        reason = next(line for line in stderr.splitlines() if "--render: no video" in line)
        pytest.skip(f"no OpenGL backend renders here: {reason}")
    import imageio.v3 as iio

    frames = iio.imread(video, index=None)
    assert frames.shape[0] > 10 and frames.shape[2] == 2 * 320  # inside and outside side by side
    assert frames[0].std() > 0 and not np.array_equal(frames[0], frames[-1])  # a picture, and it moves
    assert "data:image/gif;base64," in (out / "report.html").read_text()
    assert "](figures/inside_outside.gif)" in (out / "report.md").read_text()


@pytest.mark.slow
def test_the_same_seed_gives_the_same_metrics_csv(study, tmp_path):
    """In a fresh process: the same options give the same file, byte for byte — the zone's study
    alone: each control region draws its pairs from its own seed, fixed by the study's
    (tests/study/test_controls.py), so the zone's rows are the same with and without them."""
    out = study[0]
    again = run_process(["run", *SMALL, "--controls", "none", "--out", str(tmp_path)])
    assert again.returncode == study[1], again.stderr
    header, *lines = (out / "metrics.csv").read_text().splitlines(keepends=True)
    region = header.split(",").index("region")
    zone_lines = "".join([header, *(line for line in lines if line.split(",")[region] == "zone")])
    assert (tmp_path / "metrics.csv").read_text() == zone_lines
    assert (tmp_path / "pairs.csv").read_bytes() == (out / "pairs.csv").read_bytes()


def test_a_pairs_file_is_run_and_without_gl_the_run_completes_without_video(study, rows, tmp_path):
    """The first pair of the seeded study from a pairs file, nlp timing only, --render with
    MuJoCo's GL disabled, --all-figures: the rows are the seeded study's, the video is missing
    with its reason in one line, and every plan and law has its figure."""
    out = study[0]
    first = "\n".join((out / "pairs.csv").read_text().splitlines()[:2]) + "\n"
    (tmp_path / "pairs.csv").write_text(first)
    done = run_process(["run", "--pairs-file", str(tmp_path / "pairs.csv"), "--grid", "41", "--intervals", "20",
                        "--timing", "nlp", "--render", "--all-figures", "--out", str(tmp_path / "out")],
                       MUJOCO_GL="disable")
    assert done.returncode == 0, done.stderr
    again = read_metrics(tmp_path / "out" / "metrics.csv")
    assert again == [r for r in rows if r["pair"] == "p01" and r["timing"] == "nlp"]
    notes = [line for line in done.stderr.splitlines() if "--render: no video" in line]
    assert len(notes) == 1 and "MUJOCO_GL=disable" in notes[0]
    assert not (tmp_path / "out" / "figures" / "inside_outside.gif").exists()
    assert "No video: " in (tmp_path / "out" / "report.md").read_text()
    for row in again:
        law = tmp_path / "out" / row["law"]
        assert law.with_name("law.png").is_file() and (law.parents[1] / "plan.png").is_file()


def test_the_report_gives_the_verdict_under_every_energy_model_from_metrics_csv(study, rows):
    """The report's per-model table: inside's wins and median ratio against outside, naive and
    line, recomputed from each model's column of metrics.csv (rpr3 has motor data, so every
    model has numbers); the mechanical column is energy_J."""
    assert all(r["energy_mechanical_J"] == r["energy_J"] for r in rows)
    table = markdown_table(str(study[0] / "report.md"), "| energy model |")
    assert [row["energy model"].removesuffix(" (the report's)") for row in table] == list(ENERGY_MODELS)
    for row in table:
        column = f"energy_{row['energy model'].split()[0]}_J"

        def energies(mode: str, column: str = column) -> dict[str, float]:
            return {r["pair"]: r[column] for r in rows
                    if r["mode"] == mode and r["timing"] == "nlp" and r[column] is not None}

        ours = energies("inside")
        for mode in ("outside", "naive", "line"):
            theirs = energies(mode)
            ratios = [ours[p] / theirs[p] for p in ours if theirs.get(p, 0) > 0]
            wins = sum(r < 1 - TIE_RTOL for r in ratios)
            assert row[f"inside/{mode}: wins, median ratio"] == f"{wins} of {len(ratios)}, {np.median(ratios):.3f}"


@pytest.mark.parametrize("argv, message", [
    (["--start", "1,2"], "--start has 2 values but rpr3 has 3 joints"),
    (["--pairs", "0"], "argument --pairs: 0 must be an integer ≥ 1"),
    (["--pairs", "3", "--pairs-file", "x.csv"], "choose the pairs one way"),
    (["--seed", "-1"], "argument --seed: -1 must be an integer ≥ 0"),
    (["--seed", "3", "--start", "1,0,0"], "choose the pairs one way"),
    (["--pairs-file", "does-not-exist.csv"], "pairs file does-not-exist.csv: cannot read it"),
    (["chain7", "--energy", "copper"], "the copper energy needs motor data of the arm 'chain7': write "),
    (["--controls", "complement,bogus"], "argument --controls: unknown control 'bogus': give a comma-separated "
                                         "list of complement, anti, random"),
    (["--controls", "random", "--start", "1,0,0"], "--controls draws pairs in each control region, so it needs "
                                                   "drawn pairs"),
])
def test_run_rejects_bad_input_in_one_line_before_any_work(tmp_path, argv, message):
    status, _, stderr = run_captured(["run", *argv, "--out", str(tmp_path / "x")])
    assert status == 2 and stderr.startswith("zonetraj: error: ") and message in stderr
    assert stderr.count("\n") == 1 and not (tmp_path / "x").exists()


def test_the_bar_names_the_stage_in_progress_and_log_lines_stand_on_their_own(tmp_path, monkeypatch):
    """One planar2r pair, nlp laws only; a library notice logged inside the inside mode's law
    (as the compiler's are) is a line of its own above the bar, and the bar drawn after it names
    that stage, still running."""
    import logging

    from zonetraj.study import comparison

    notice = "zonetraj: compiled a test notice"
    original = comparison.plan_law

    def noisy(robot, plan, timing, **options):
        if plan.mode == "inside":
            logging.getLogger("zonetraj.test").info(notice.removeprefix("zonetraj: "))
        return original(robot, plan, timing, **options)

    monkeypatch.setattr(comparison, "plan_law", noisy)
    status, _, stderr = run_captured(["run", "planar2r", "--pairs", "1", "--grid", "41", "--intervals", "12",
                                      "--timing", "nlp", "--controls", "none", "--out", str(tmp_path / "out")])
    assert status == 0, stderr
    before, _, after = stderr.partition(notice + "\n")
    assert after, stderr
    # tqdm.write cleared the bar's line ("\r", blanks, "\r") before the notice, and redrew the bar after it.
    cleared = before.rsplit("\n", 1)[-1].split("\r")
    assert cleared[-1] == "" and cleared[-2].strip() == ""
    assert after.split("\r")[1].startswith("p01 inside: nlp law: ")
    assert "p01 inside: planning: " in before and "p01: duration: " in before
