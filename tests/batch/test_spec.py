"""The study file: a valid one read into variants in the file's order, and every malformed one
refused with one line naming the key and what is allowed, before any work."""

from __future__ import annotations

import subprocess
import sys

import mujoco
import numpy as np
import pytest

from zonetraj.batch import spec as spec_module
from zonetraj.batch.spec import read_study
from zonetraj.batch.variants import variant_model
from zonetraj.errors import InputError
from zonetraj.model.builtin import models_dir

VALID = """
[study]
modes = ["inside", "outside"]
[arm]
model = "rpr3"
[variants]
base = { alpha = 0.2 }
grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }
[motions]
kind = "random"
count = 3
[planner]
intervals = 12
"""


def test_a_grid_is_every_combination_in_the_files_order(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(VALID)
    study = read_study(path)
    assert [v.name for v in study.variants] == ["v01", "v02", "v03", "v04"]
    assert [dict(v.params) for v in study.variants] == [
        {"alpha": 0.2, "m3": m3, "effort_scale": scale} for m3 in (0.5, 2.0) for scale in (1.0, 0.8)]
    assert study.varied == ("m3", "effort_scale") and study.modes == ("inside", "outside")
    # Where the file sets none, the defaults: the analysis's own zone (combine None), T's factor 2.
    assert study.variants[0].value("combine") is None and study.variants[0].value("duration_factor") == 2.0


def test_the_planner_table_caps_each_solve_by_iterations_and_cpu_time(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(VALID.replace("intervals = 12", "max_iterations = 300\nmax_cpu_time_s = 45.5"))
    solver = read_study(path).options.solver
    assert (solver.max_iterations, solver.max_cpu_time_s) == (300, 45.5)


def test_the_shipped_example_studies_are_valid():
    studies = sorted((models_dir() / "studies").glob("*.toml"))
    assert len(studies) == 2
    for path in studies:
        assert read_study(path).variants


# (replacement of a line of VALID, or text appended, and the words the one-line error must hold)
CORPUS = [
    ('model = "rpr3"', 'model = "rpr3"\ncolour = "red"', "[arm] colour: unknown key; allowed: model"),
    ("[planner]", "[plannr]", "unknown table or key [plannr]"),
    ('kind = "random"', 'kind = "spiral"', "[motions] kind"),
    ("count = 3", "count = 0", "[motions] count"),
    ("count = 3", 'count = 3\nfile = "p.csv"', "[motions] file: does not apply to kind = 'random'"),
    ("grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }", "grid = { m3 = [0.5, -2.0] }",
     "[variants] grid.m3[1]"),
    ("grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }", "grid = { mass = [1.0] }",
     "[variants] grid.mass: unknown parameter; allowed: payload"),
    ("grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }", "grid = { payload = [1.0] }",
     "[variants] grid.payload: a payload needs the body it sits on: set [arm] payload_body"),
    ("base = { alpha = 0.2 }", "base = { alpha = 1.5 }", "[variants] base.alpha"),
    ("base = { alpha = 0.2 }", 'base = { combine = "sum" }', "[variants] base.combine"),
    ("grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }", "list = [{ m3 = 1.0 }]\ngrid = { m3 = [1.0] }",
     "give exactly one of grid"),
    ('modes = ["inside", "outside"]', 'modes = ["inside", "sideways"]', "[study] modes[1]"),
    ('modes = ["inside", "outside"]', 'timings = ["toppra"]', "[study] timings: must hold nlp"),
    ("intervals = 12", "intervals = 1", "[planner] intervals"),
    ("intervals = 12", "max_time_s = 60", "[planner] max_time_s: was renamed: it caps CPU time, give max_cpu_time_s"),
    ("intervals = 12", "max_iterations = 0", "[planner] max_iterations"),
    ("intervals = 12", "max_cpu_time_s = -1", "[planner] max_cpu_time_s"),
    ('model = "rpr3"', 'model = "rpr3"\n[arm2]', "unknown table or key [arm2]"),
    ('model = "rpr3"', 'model = "arms/none.xml"', "[arm] model:"),
    ('model = "rpr3"', 'model = "planar2r"', "[variants] grid.m3: sets a parameter of the built-in arm rpr3"),
    ("[motions]", "[motions", "not valid TOML"),
    ("base = { alpha = 0.2 }", "base = { duration_s = 2.0, duration_factor = 2.0 }", "give one duration rule"),
]


@pytest.mark.parametrize("old, new, words", CORPUS, ids=[words for _, _, words in CORPUS])
def test_a_malformed_study_file_gets_one_line_naming_the_key(tmp_path, old, new, words):
    assert old in VALID
    path = tmp_path / "s.toml"
    path.write_text(VALID.replace(old, new, 1))
    with pytest.raises(InputError) as caught:
        read_study(path)
    message = str(caught.value)
    assert words in message and "\n" not in message and message.startswith(str(path))


def test_a_missing_table_is_named(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(VALID.replace("[motions]\nkind = \"random\"\ncount = 3\n", ""))
    with pytest.raises(InputError, match=r"missing table \[motions\]"):
        read_study(path)


def test_the_command_prints_one_line_and_exits_2_writing_nothing(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(VALID.replace("count = 3", "count = -1"))
    done = subprocess.run([sys.executable, "-m", "zonetraj.cli", "study", str(path), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.startswith("zonetraj: error: ") and done.stderr.count("\n") == 1, done.stderr
    assert "[motions] count" in done.stderr
    assert not (tmp_path / "out").exists()


def test_a_study_file_with_a_utf8_byte_order_mark_reads_as_the_plain_one(tmp_path):
    plain, marked = tmp_path / "plain.toml", tmp_path / "marked.toml"
    plain.write_text(VALID)
    marked.write_bytes(b"\xef\xbb\xbf" + VALID.encode())
    assert read_study(marked).variants == read_study(plain).variants


@pytest.mark.parametrize("table", ["grid = { m3 = [0.5, 1.0, 2.0] }",
                                   "list = [{ m3 = 0.5 }, { m3 = 1.0 }, { m3 = 2.0 }]"])
def test_max_variants_bounds_the_variants_and_raises_the_default_bound(tmp_path, monkeypatch, table):
    path = tmp_path / "s.toml"
    text = VALID.replace("grid = { m3 = [0.5, 2.0], effort_scale = [1.0, 0.8] }", table)
    path.write_text(text.replace("base = ", "max_variants = 2\nbase = "))
    with pytest.raises(InputError, match=r"makes 3 variants.*more than 2 \(MAX_VARIANTS, or \[variants\] max_variants"):
        read_study(path)
    monkeypatch.setattr(spec_module, "MAX_VARIANTS", 2)
    path.write_text(text)
    with pytest.raises(InputError, match="more than 2"):
        read_study(path)
    path.write_text(text.replace("base = ", "max_variants = 3\nbase = "))
    assert len(read_study(path).variants) == 3


def test_a_payload_variant_has_the_mass_matrix_of_the_arm_with_a_welded_point_mass(tmp_path):
    """The payload folded into the body's inertia (mass, centre, inertia about it) against MuJoCo
    fusing a welded body of that mass at payload_pos: M(q) alike at random configurations."""
    path = tmp_path / "s.toml"
    path.write_text('[arm]\nmodel = "planar2r"\npayload_body = "fore"\npayload_pos = [0.5, 0.02, -0.03]\n'
                    '[variants]\ngrid = { payload = [1.5] }\n[motions]\nkind = "random"\ncount = 1\n')
    study = read_study(path)
    folded = mujoco.MjModel.from_xml_path(str(variant_model(study, study.variants[0], tmp_path / "out")))
    welded_text = (models_dir() / "planar2r.xml").read_text().replace(
        '<site name="tool"', '<body pos="0.5 0.02 -0.03"><inertial pos="0 0 0" mass="1.5" diaginertia="1e-12 1e-12 '
        '1e-12"/></body><site name="tool"')
    welded = mujoco.MjModel.from_xml_string(welded_text)
    rng = np.random.default_rng(0)
    for q in rng.uniform(-2.5, 2.5, (5, 2)):
        mass = []
        for model in (folded, welded):
            data = mujoco.MjData(model)
            data.qpos[:] = q
            mujoco.mj_forward(model, data)
            matrix = np.zeros((2, 2))
            mujoco.mj_fullM(model, data, matrix)
            mass.append(matrix)
        np.testing.assert_allclose(mass[0], mass[1], rtol=1e-9, atol=1e-11)  # the welded body's 1e-12 inertia
