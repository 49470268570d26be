"""The malformed-input corpus: one parametrized test per input family (command-line arguments,
zone.json, law CSV, law sidecar, MJCF files, pairs files, Python API arguments). Each case is
refused with status 2 and one line `zonetraj: error: …` naming the problem, no traceback, and
nothing written to --out; no case reaches a solve. Hypothesis properties: any bytes given to a
reader give a value or an InputError, and the argument parsers read back what they are given."""

from __future__ import annotations

import contextlib
import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import zonetraj
import zonetraj.study as study
from tests.profiles import examples
from zonetraj.cli import build_parser, main
from zonetraj.cli.args import join_negative_values, parse_vector
from zonetraj.errors import InputError
from zonetraj.laws import MotionLaw, load_law
from zonetraj.model import Limits, load_robot
from zonetraj.planning import ObjectiveOptions, PlanOptions
from zonetraj.zones import analyze, load_zone, load_zone_analysis, pairs_in_zone

START, GOAL = "0.5,0,0.5", "2.5,0,2"


@pytest.fixture(scope="module")
def rpr3():
    return load_robot("rpr3")


@pytest.fixture(scope="module")
def inputs(rpr3, tmp_path_factory):
    """A folder with a valid zone.json, law.csv and law.json of rpr3."""
    folder = tmp_path_factory.mktemp("inputs")
    analyze(rpr3, grid=21).to_json(folder / "zone.json")
    t = np.linspace(0.0, 1.0, 21)
    q = np.outer(3 * t**2 - 2 * t**3, [1.0, 0.1, 0.5])
    qd, qdd = np.outer(6 * t - 6 * t**2, [1.0, 0.1, 0.5]), np.outer(6 - 12 * t, [1.0, 0.1, 0.5])
    MotionLaw(t=t, q=q, qd=qd, qdd=qdd, tau=rpr3.dynamics.inverse(q, qd, qdd), method="cubic",
              model_hash=rpr3.model_hash, limits=Limits.for_robot(rpr3)).to_csv(folder / "law.csv")
    return folder


def refused(argv: list[str], capsys, message: str) -> str:
    """Run ``argv`` in-process: status 2, one line naming ``message``; returns the line."""
    assert main(argv) == 2
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("zonetraj: error: "), captured.err
    assert message in lines[0] and "Traceback" not in captured.err, lines[0]
    return lines[0]


def listing(folder) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


# --- command-line arguments ----------------------------------------------------------------

ARGUMENTS = [
    (["run", "--start", "100,0,0", "--goal", GOAL], "--start is outside the joint box: q1 = 100"),
    (["run", "--start", "-0.5,0", "--goal", GOAL], "--start has 2 values but rpr3 has 3 joints"),  # read as a value
    (["run", "--duration", "-1"], "argument --duration: -1 must be a positive number"),
    (["run", "--duration", "1e300"], "argument --duration: 1e300 s is longer than 10000 s"),
    (["run", "--duration", "nan"], "argument --duration: nan must be a finite number"),
    (["run", "--intervals", "0"], "argument --intervals: 0 must be an integer ≥ 2"),
    (["run", "--pairs", "two"], "argument --pairs: 'two' is not an integer"),
    (["run", "--alpha", "inf"], "argument --alpha: inf must be a finite number"),
    (["run", "--timing", "fast"], "argument --timing: invalid choice: 'fast'"),
    (["run", "--bogus"], "unrecognized arguments: --bogus"),
    (["fly"], "argument COMMAND: invalid choice: 'fly'"),
    (["plan", "rpr3", "--start", START, "--goal", GOAL], "--mode inside needs a zone: give --zone DIR/zone.json"),
    (["plan", "rpr3", "--start", START, "--goal", GOAL, "--duration", "2", "--free-time"], "not allowed with"),
    (["plan", "rpr3", "--mode", "free", "--start", START, "--goal", "0,-0.2", "--duration", "2"],
     "--goal has 2 values"),
    (["plan", "rpr3", "--mode", "free", "--start", START, "--goal", "0,nan,1", "--duration", "2"],
     "must be finite numbers"),
    (["plan", "rpr3", "--mode", "free", "--start", START, "--goal", GOAL, "--duration", "2", "--effort-limit", "1,2"],
     "--effort-limit needs 1 or 3 values"),
    (["plan", "rpr3", "--start", START, "--goal", GOAL, "--duration", "2", "--energy-weight", "inf"],
     "argument --energy-weight"),
    (["plan", "rpr3", "--zone", "missing.json", "--start", START, "--goal", GOAL, "--duration", "2"],
     "cannot read zone file missing.json"),
    (["plan", "rpr3", "--start", START, "--goal", GOAL, "--duration", "2", "--mode", "sideways"], "invalid choice"),
    (["analyze", "rpr3", "--weights", "m11=nan", "--combine", "score"], "is not NAME=NUMBER"),
    (["analyze", "rpr3", "--grid", "many"], "argument --grid: invalid int value"),
    (["analyze", "rpr3", "--alpha", "0"], "alpha = 0.0 is outside (0, 1]"),
    (["info", "rpr3", "--q", "1,2"], "--q has 2 values but rpr3 has 3 joints"),
    (["info", "rpr3", "--lock", "q1=100"], "cannot lock q1 at 100: outside its range [0, 6.28319]"),
    (["info", "rpr3", "--lock", "q1=0,q1=1"], "argument --lock: q1 is given twice"),
    (["make-model", "rpr3", "--l3", "inf"], "argument --l3: inf must be a finite number"),
    (["replay", "rpr3", "missing.csv"], "law file missing.csv not found"),
    (["replay", "rpr3", "LAW", "--timestep", "0"], "argument --timestep: 0 must be a positive number"),
    (["replay", "rpr3", "LAW", "--mode", "track", "--kp", "1,2"], "--kp has 2 values"),
    (["replay", "rpr3", "LAW", "--mode", "track", "--timestep", "1e-9"], "a timestep of 1e-09 s gives 1000000000 "
     "steps over the law's 1 s, more than MAX_TRACK_STEPS = 1000000: give a timestep ≥ 1e-06 s"),
    (["check", "rpr3", "LAW", "--plot", "OUT"], "--plot OUT is a folder"),
    (["check", "rpr3", "LAW", "--velocity-limit", "1,2"], "--velocity-limit needs 1 or 3 values, got 2"),
]


@pytest.mark.parametrize("argv, message", ARGUMENTS, ids=[" ".join(a) for a, _ in ARGUMENTS])
def test_bad_arguments_are_refused_before_any_work(inputs, tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    argv = [str(inputs / "law.csv") if a == "LAW" else str(out) if a == "OUT" else a for a in argv]
    if argv[0] == "check":
        out.mkdir()
    needs_out = argv[0] in ("run", "plan", "analyze", "make-model", "replay")
    refused(argv + (["--out", str(out)] if needs_out else []), capsys, message.replace("OUT", str(out)))
    assert listing(tmp_path) == (["out"] if argv[0] == "check" else [])


def _other_files(folder):
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")


OUTS = [  # (how the --out path is prepared, the refusal)
    (lambda out: out.write_text("a file"), "is a file: give a folder name"),
    (_other_files, "is a folder with other files in it (no plan.json)"),
    (lambda out: out.parent.joinpath("blocker").write_text("x"), "is a file, not a folder"),
]


@pytest.mark.parametrize("prepare, message", OUTS, ids=["a file", "a folder of other files", "under a file"])
def test_an_out_that_cannot_be_replaced_is_refused_before_the_solve(inputs, tmp_path, capsys, prepare, message):
    out = tmp_path / "out"
    prepare(out)
    target = tmp_path / "blocker" / "out" if message == "is a file, not a folder" else out
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    refused(["plan", "rpr3", "--zone", str(inputs / "zone.json"), "--start", START, "--goal", GOAL, "--duration",
             "2", "--out", str(target)], capsys, message)
    assert {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()} == before


# --- zone.json -----------------------------------------------------------------------------

def _zone_variants(valid: dict) -> dict[str, bytes]:
    def edited(edit) -> bytes:
        data = json.loads(json.dumps(valid))
        edit(data)
        return json.dumps(data).encode()

    return {
        "a list": b"[1, 2, 3]", "a number": b"42", "null": b"null", "empty": b"", "binary": bytes(range(256)),
        "latin-1": '{"format": "zonetraj.zone/1", "x": "é"}'.encode("latin-1"),
        "truncated": json.dumps(valid)[:500].encode(),
        "no format": edited(lambda d: d.pop("format")),
        "no zone": edited(lambda d: d.pop("zone")),
        "no mask": edited(lambda d: d["zone"].pop("mask")),
        "no model sha256": edited(lambda d: d["model"].pop("sha256")),
        "mask shape": edited(lambda d: d["zone"].update(mask=d["zone"]["mask"][:-1])),
        "mask of text": edited(lambda d: d["zone"].update(mask="everywhere")),
        "representation": edited(lambda d: d["zone"].update(representation="voxels")),
        "joints out of range": edited(lambda d: d["zone"].update(joints=[0, 7])),
        "alpha": edited(lambda d: d["zone"].update(alpha=5)),
        "combine": edited(lambda d: d["zone"].update(combine="xor")),
        "elements_function": edited(lambda d: d["zone"].update(elements_function="not casadi")),
        "elements a dict": edited(lambda d: d.update(elements={"m11": 1})),
        "terms of numbers": edited(lambda d: d["zone"].update(terms=[1, 2])),
        "joints a string": edited(lambda d: d.update(joints="three")),
    }


@pytest.fixture(scope="module")
def zone_variants(inputs):
    return _zone_variants(json.loads((inputs / "zone.json").read_text()))


ZONE_CASES = list(_zone_variants({"format": "", "model": {"sha256": ""}, "zone": {"mask": [1]}}))  # the names only


@pytest.mark.parametrize("case", ZONE_CASES)
def test_a_corrupt_zone_json_is_refused_by_name(zone_variants, tmp_path, capsys, case):
    bad = tmp_path / "zone.json"
    bad.write_bytes(zone_variants[case])
    line = refused(["plan", "rpr3", "--zone", str(bad), "--start", START, "--goal", GOAL, "--duration", "2",
                    "--out", str(tmp_path / "out")], capsys, f"zone file {bad}")
    assert "zonetraj analyze" in line
    assert listing(tmp_path) == ["zone.json"]


# --- law CSV and sidecar -------------------------------------------------------------------

def _csv_variants(text: str) -> dict[str, bytes]:
    lines = text.splitlines()
    row = lines[3].split(",")
    return {
        "latin-1 byte": text.replace("t,", "t\xe9,", 1).encode("latin-1"),
        "binary data": text.encode()[:200] + bytes(range(256)),
        "NUL byte": text.replace(lines[3], lines[3] + "\x00").encode(),
        "empty": b"",
        "header only": (lines[0] + "\n").encode(),
        "missing column": "\n".join(line.rsplit(",", 1)[0] for line in lines).encode(),
        "short row": text.replace(lines[3], ",".join(row[:-1])).encode(),
        "not a number": text.replace(lines[3], ",".join(row[:2] + ["abc"] + row[3:])).encode(),
        "nan": text.replace(lines[3], ",".join(row[:2] + ["nan"] + row[3:])).encode(),
        "t repeats": text.replace(lines[3], ",".join([lines[2].split(",")[0]] + row[1:])).encode(),
        "quoted": text.replace(lines[3], ",".join(f'"{v}"' for v in row)).encode(),
    }


CSV_CASES = list(_csv_variants("h,a\n1,2\n3,4\n5,6\n"))  # the names only


@pytest.mark.parametrize("case", CSV_CASES)
def test_a_corrupt_law_csv_is_refused_by_file_and_line(inputs, tmp_path, capsys, case):
    shutil.copy(inputs / "law.json", tmp_path / "law.json")
    bad = tmp_path / "law.csv"
    bad.write_bytes(_csv_variants((inputs / "law.csv").read_text())[case])
    refused(["replay", "rpr3", str(bad), "--out", str(tmp_path / "out")], capsys, str(bad))
    assert listing(tmp_path) == ["law.csv", "law.json"]


@pytest.mark.parametrize("encode", [lambda text: ("\ufeff" + text).encode(), lambda text: text.replace(
    "\n", "\r\n").encode()], ids=["UTF-8 BOM", "CRLF"])
def test_a_bom_or_crlf_law_csv_reads_as_the_plain_one(inputs, tmp_path, encode):
    shutil.copy(inputs / "law.json", tmp_path / "law.json")
    (tmp_path / "law.csv").write_bytes(encode((inputs / "law.csv").read_text()))
    plain, read = load_law(inputs / "law.csv"), load_law(tmp_path / "law.csv")
    for name in ("t", "q", "qd", "qdd", "tau"):
        assert np.array_equal(getattr(read, name), getattr(plain, name))


def _sidecar_variants(valid: dict) -> dict[str, bytes]:
    def edited(**changes) -> bytes:
        return json.dumps({**valid, **changes}).encode()

    limits = {k: v for k, v in valid["limits"].items() if k != "effort"}
    return {
        "binary": bytes(range(256)), "a list": b"[]", "a string": b'"law"', "not JSON": b"{joints: 3}",
        "no format": json.dumps({k: v for k, v in valid.items() if k != "format"}).encode(),
        "joints a word": edited(joints="three"), "joints 0": edited(joints=0), "joints true": edited(joints=True),
        "samples negative": edited(samples=-1), "samples mismatch": edited(samples=valid["samples"] + 1),
        "method a number": edited(method=5), "limits without effort": edited(limits=limits),
        "limits a list": edited(limits=[1, 2]), "limits of another arm": edited(
            limits={k: [1.0, 2.0] for k in ("velocity", "acceleration", "jerk", "effort")}),
    }


SIDECAR_CASES = list(_sidecar_variants({"format": "", "limits": {"effort": 1}, "samples": 1}))  # the names only


@pytest.mark.parametrize("case", SIDECAR_CASES)
def test_a_corrupt_law_sidecar_is_refused_by_name(inputs, tmp_path, capsys, case):
    shutil.copy(inputs / "law.csv", tmp_path / "law.csv")
    sidecar = tmp_path / "law.json"
    sidecar.write_bytes(_sidecar_variants(json.loads((inputs / "law.json").read_text()))[case])
    refused(["replay", "rpr3", str(tmp_path / "law.csv"), "--out", str(tmp_path / "out")], capsys, str(tmp_path))
    assert listing(tmp_path) == ["law.csv", "law.json"]


# --- MJCF files and pairs files --------------------------------------------------------------

MODELS = {
    "binary": (bytes(range(256)), "cannot read model"),
    "empty": (b"", "cannot read model"),
    "not XML": (b"joint q1 hinge", "cannot read model"),
    "no joints": (b"<mujoco/>", "has no joints"),
    "free joint": (b'<mujoco><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>',
                   "is a free joint"),
}


@pytest.mark.parametrize("case", MODELS)
def test_a_bad_model_file_is_refused_by_name(tmp_path, capsys, case):
    data, message = MODELS[case]
    (tmp_path / "arm.xml").write_bytes(data)
    refused(["analyze", str(tmp_path / "arm.xml"), "--out", str(tmp_path / "out")], capsys, message)
    assert listing(tmp_path) == ["arm.xml"]


PAIRS = {
    "binary": (bytes(range(256)), "cannot read it"),
    "empty": (b"", "has no column start or goal"),
    "other columns": (b"a,b\n1,2\n", "has no column start or goal"),
    "not numbers": (b'start,goal\n"0.5,0,0.5","2.5,x,2"\n', "is not a list of numbers"),
    "two values": (b'start,goal\n"0.5,0","2.5,0,2"\n', "must be 3 finite numbers"),
    "a column twice": (b'start,goal,goal\n"0.5,0,0.5","2.5,0,2","1,0,1"\n', "has the column goal 2 times"),
    "a name twice": (b'pair,start,goal\na,"0.5,0,0.5","2.5,0,2"\na,"0.6,0,0.5","2.5,0,2"\n',
                     "line 3: pair name 'a' is the name of line 2 too"),
}


@pytest.mark.parametrize("case", PAIRS)
def test_a_bad_pairs_file_is_refused_before_the_analysis(tmp_path, capsys, case):
    data, message = PAIRS[case]
    (tmp_path / "pairs.csv").write_bytes(data)
    refused(["run", "--pairs-file", str(tmp_path / "pairs.csv"), "--out", str(tmp_path / "out")], capsys, message)
    assert listing(tmp_path) == ["pairs.csv"]


# --- study files -----------------------------------------------------------------------------

STUDY = """[arm]
model = "rpr3"
[variants]
grid = { m3 = [0.5, 2.0] }
[motions]
kind = "random"
count = 2
"""
PAIRS_FILE = '[motions]\nkind = "file"\nfile = "pairs.csv"\n'
PAYLOAD = '[arm]\nmodel = "planar2r"\npayload_body = "fore"\n[variants]\ngrid = { payload = [0.0, 1.0] }\n'
# (the study file as replacements of STUDY's text, extra files, the refusal): each is found before any work.
STUDIES = {
    "unknown model name": ({'"rpr3"': '"rpr4"', "m3 = [0.5, 2.0]": "alpha = [0.2, 0.3]"}, {},
                           "[arm] model: model 'rpr4' not found"),
    "broken model file": ({'"rpr3"': '"arm.xml"', "m3 = [0.5, 2.0]": "alpha = [0.2, 0.3]"},
                          {"arm.xml": "<mujoco><worldbody><body>"}, "[arm] model: cannot read model"),
    "unknown payload body": ({STUDY.split("[motions]")[0]: PAYLOAD.replace('"fore"', '"nose"')}, {},
                             "variant v02 (payload = 1.0): [arm] payload_body 'nose' is not a body of the model"),
    "payload on a URDF": ({STUDY.split("[motions]")[0]: PAYLOAD.replace('"planar2r"', '"arm.urdf"')},
                          {"arm.urdf": "two_link.urdf"}, "is a URDF: a payload variant needs an MJCF model"),
    "unknown cartesian site": ({STUDY.split("[variants]")[1].split("[motions]")[1]: '\nkind = "cartesian"\n'
                                'site = "nose"\npairs = [{ start = [0.5, 0, 0.5], goal = [0.4, 0, 0.5] }]\n'}, {},
                               "variant v01 (m3 = 0.5): 'nose' is neither a site nor a moving body of rpr3"),
    "pairs file of the wrong width": ({"[motions]\nkind = \"random\"\ncount = 2\n": PAIRS_FILE},
                                      {"pairs.csv": 'start,goal\n"1,0","2,0"\n'}, "'1,0' must be 3 finite numbers"),
    "pairs outside a variant's box": ({"[motions]\nkind = \"random\"\ncount = 2\n": PAIRS_FILE,
                                       "m3 = [0.5, 2.0]": "l2 = [0.5, 0.3]"},
                                      {"pairs.csv": 'start,goal\n"1,0.4,0","2,0,0"\n'},
                                      "variant v02 (l2 = 0.3): pairs file"),
    "a grid of 10⁶ variants": ({"grid = { m3 = [0.5, 2.0] }": "grid = { m3 = [%s], l3 = [%s], effort_scale = [%s] }"
                                % ((", ".join(f"{k / 10}" for k in range(1, 101)),) * 3)}, {},
                               "[variants] grid: makes 1000000 variants (100 × 100 × 100 values), more than 1000 "
                               "(MAX_VARIANTS, or [variants] max_variants)"),
}


@pytest.mark.parametrize("case", STUDIES)
def test_a_study_that_cannot_be_made_is_refused_before_any_work(tmp_path, capsys, case):
    edits, files, message = STUDIES[case]
    text = STUDY
    for old, new in edits.items():
        assert old in text
        text = text.replace(old, new)
    for name, content in files.items():
        source = Path(__file__).parents[1] / "data" / content
        (tmp_path / name).write_text(source.read_text() if source.is_file() else content)
    (tmp_path / "s.toml").write_text(text)
    before = listing(tmp_path)
    refused(["study", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out"), "--workers", "0"], capsys, message)
    assert listing(tmp_path) == before


# --- Python API arguments ------------------------------------------------------------------

API = [
    ({"start": "abc"}, "start must be 3 numbers, got the string 'abc'"),
    ({"start": [0.5, 0.0]}, "start must have 3 values (q1, q2, q3), got shape (2,)"),
    ({"goal": [0.5, math.nan, 1.0]}, "goal [0.5, nan, 1.0] contains NaN or inf"),
    ({"goal": [[0.5, 0.0, 1.0]]}, "goal must have 3 values"),
    ({"duration_s": "3"}, "duration_s must be a number, got str '3'"),
    ({"duration_s": 1e300}, "duration_s = 1e+300 is larger than 10000"),
    ({"duration_s": math.inf}, "duration_s = inf must be a positive finite number"),
    ({"duration_s": True}, "duration_s must be a number, got bool"),
    ({"zone": "zone.json"}, "zone must be a Zone, got str 'zone.json': read a zone.json with zonetraj.load_zone"),
    ({"mode": "sideways"}, "mode 'sideways' is not one of inside, free"),
    ({"objective": "speed"}, "objective 'speed' is not one of energy"),
    ({"objective": "effort", "options": PlanOptions(objective_options=ObjectiveOptions(effort_weights=[1.0, 2.0]))},
     "objective_options.effort_weights must have 3 values"),
    ({"options": {"limits": None}}, "options must be a PlanOptions, got dict"),
]


@pytest.mark.parametrize("arguments, message", API, ids=[", ".join(a) for a, _ in API])
def test_bad_plan_arguments_raise_an_input_error_naming_them(rpr3, arguments, message):
    call = {"start": [0.5, 0.0, 0.5], "goal": [2.5, 0.0, 2.0], "mode": "free", "duration_s": 2.0} | arguments
    with pytest.raises(InputError) as error:
        zonetraj.plan(rpr3, call.pop("start"), call.pop("goal"), **call)
    assert message in str(error.value)


@pytest.mark.parametrize("fields, message", [
    ({"limits": {}}, "limits must be a Limits, got dict {}"),
    ({"guess": "plan.json"}, "guess must be a Plan"),
    ({"objective_options": {"energy_weight": 2}}, "objective_options must be a ObjectiveOptions"),
    ({"zone_options": None}, "zone_options must be a ZoneModeOptions, got NoneType"),
    ({"transcription": "bspline"}, "transcription must be a TranscriptionOptions"),
    ({"solver": {"max_iterations": 3}}, "solver must be a SolverOptions"),
], ids=lambda value: ", ".join(value) if isinstance(value, dict) else None)
def test_plan_options_of_the_wrong_type_are_refused_when_made(fields, message):
    with pytest.raises(InputError) as error:
        PlanOptions(**fields)
    assert message in str(error.value)


def _resting_law(robot) -> MotionLaw:
    t = np.linspace(0.0, 0.01, 11)
    q = np.tile([0.5, 0.0, 0.5], (t.size, 1))
    return MotionLaw.from_samples(robot, (t, q, 0 * q, 0 * q), method="rest")


LINE = [[0.5, 0.0, 0.5], [2.5, 0.0, 2.0]]
STAGES_API = {
    "limits a string": (lambda r: Limits.for_robot(r, velocity="abc"), "velocity limits 'abc' must be one number or 3"),
    "limits of 2 joints": (lambda r: Limits.for_robot(r, effort=[1.0, 2.0]), "effort limits [1.0, 2.0] must be one"),
    "model an int": (lambda r: load_robot(123), "a model is a file path or a name, got int 123"),
    "zone of a name": (lambda r: analyze("rpr3"), "robot must be a Robot, got str 'rpr3'"),
    "path a string": (lambda r: zonetraj.toppra_law(r, "path.csv", Limits.for_robot(r)),
                      "a path is a (K, n) array of waypoints, got the string 'path.csv'"),
    "gridpoints a string": (lambda r: zonetraj.toppra_law(r, [[0.5, 0, 0.5], [2.5, 0, 2]], Limits.for_robot(r),
                                                          gridpoints="100"), "gridpoints must be an integer, got str"),
    "dt a string": (lambda r: zonetraj.ruckig_law(r, [[0.5, 0, 0.5], [2.5, 0, 2]], Limits.for_robot(r), dt="1e-3"),
                    "sample period dt must be a number, got str"),
    "eval at a string": (lambda r: _resting_law(r).eval("0.5"), "eval takes a time in s or a 1-D array of them"),
    "check with a dict": (lambda r: _resting_law(r).check(r, {"velocity": 1.0}), "limits must be a Limits, got dict"),
    "a finding not there": (lambda r: _resting_law(r).check(r)["zone"], "no check named 'zone': the findings are"),
    "replay of a path": (lambda r: zonetraj.inverse_replay(r, "law.csv"), "law must be a MotionLaw, got str"),
    "gains a string": (lambda r: zonetraj.TrackingGains(kp="100"), "kp = 100 (--kp) must be finite and ≥ 0"),
    "pair count a string": (lambda r: pairs_in_zone(r, None, "3", 0), "count must be an integer, got str '3'"),
    "toppra with dict limits": (lambda r: zonetraj.toppra_law(r, LINE, {"velocity": 1.0}),
                                "limits must be a Limits, got dict"),
    "toppra of a model name": (lambda r: zonetraj.toppra_law("rpr3", LINE, Limits.for_robot(r)),
                               "robot must be a Robot, got str 'rpr3'"),
    "ruckig with another arm's limits": (
        lambda r: zonetraj.ruckig_law(r, LINE, Limits.for_robot(load_robot("planar2r"))),
        "limits.velocity has shape (2,), rpr3 has 3 joints"),
    "track timestep a string": (lambda r: zonetraj.track_replay(r, _resting_law(r), timestep_s="1e-3"),
                                "timestep_s must be a number, got str '1e-3'"),
    "track gains a dict": (lambda r: zonetraj.track_replay(r, _resting_law(r), {"kp": 1.0}),
                           "gains must be a TrackingGains, got dict"),
    "law of a plan path": (lambda r: zonetraj.plan_law(r, "plan.json", "toppra"), "plan must be a Plan, got str"),
    "law file a number": (lambda r: load_law(123), "path must be a str or Path, got int 123"),
    "zone file a number": (lambda r: zonetraj.load_zone(123), "path must be a str or Path, got int 123"),
    "trajectory of a path": (lambda r: zonetraj.write_joint_trajectory("law.csv", "out.json"),
                             "law must be a MotionLaw, got str 'law.csv'"),
    "check on a model name": (lambda r: _resting_law(r).check("rpr3"), "robot must be a Robot, got str 'rpr3'"),
    "law to a number": (lambda r: _resting_law(r).to_csv(123), "path must be a str or Path, got int 123"),
    "samples a string": (lambda r: MotionLaw.from_samples(r, "samples", method="rest"),
                         "samples must be the 4 arrays (t, q, q̇, q̈), got str"),
    "analysis options a dict": (lambda r: analyze(r, {"grid": 5}), "options must be a ZoneOptions, got dict"),
    "limits of a model name": (lambda r: Limits.for_robot("rpr3"), "robot must be a Robot, got str"),
    "lock a list": (lambda r: load_robot("rpr3", lock=["q1"]), "lock must be a mapping joint name → value or None"),
    "chain a string": (lambda r: load_robot("rpr3", chain="a:b"), "chain must be a (base body, tip body) tuple"),
}


@pytest.mark.parametrize("case", STAGES_API)
def test_bad_arguments_of_the_other_stages_raise_an_input_error_naming_them(rpr3, case):
    call, message = STAGES_API[case]
    with pytest.raises(InputError) as error:
        call(rpr3)
    assert message in str(error.value)


GOOD = ([0.5, 0.0, 0.5], [2.5, 0.0, 2.0])
STUDY_API = {  # (a call of zonetraj.study given rpr3, its zone and its limits, the refusal)
    "duration of a 2-value start": (lambda r, z, lim: study.pair_duration(r, [0.5, 0.0], GOOD[1], lim),
                                    "start must have 3 values (q1, q2, q3), got shape (2,)"),
    "duration to a NaN goal": (lambda r, z, lim: study.pair_duration(r, GOOD[0], [2.5, math.nan, 2.0], lim),
                               "goal [2.5, nan, 2.0] contains NaN or inf"),
    "duration from an inf start": (lambda r, z, lim: study.pair_duration(r, [math.inf, 0.0, 0.5], GOOD[1], lim),
                                   "start [inf, 0.0, 0.5] contains NaN or inf"),
    "duration beyond the box": (lambda r, z, lim: study.pair_duration(r, GOOD[0], [2.5, 0.9, 2.0], lim),
                                "goal is outside the joint box: q2 = 0.9 not in [-0.5, 0.5]"),
    "duration with dict limits": (lambda r, z, lim: study.pair_duration(r, *GOOD, {"velocity": 1.0}),
                                  "limits must be a Limits, got dict"),
    "duration factor a string": (lambda r, z, lim: study.pair_duration(r, *GOOD, lim, "2"),
                                 "factor must be a number, got str '2'"),
    "compare on a model name": (lambda r, z, lim: study.compare_modes("rpr3", z, *GOOD),
                                "robot must be a Robot, got str 'rpr3'"),
    "compare in a zone path": (lambda r, z, lim: study.compare_modes(r, "zone.json", *GOOD),
                               "zone must be a Zone, got str 'zone.json'"),
    "compare with dict options": (lambda r, z, lim: study.compare_modes(r, z, *GOOD, options={"replay": False}),
                                  "options must be a StudyOptions, got dict"),
    "a mode not there": (lambda r, z, lim: study.run_mode(r, z, "sideways", *GOOD), "mode 'sideways' is not one of"),
    "free from a plan path": (lambda r, z, lim: study.free_plan(r, z, *GOOD, inside="plan.json"),
                              "inside must be a Plan, got str 'plan.json'"),
    "a study of tuples": (lambda r, z, lim: study.run_study(r, z, [GOOD], pairs_source="test"),
                          "pairs[0] must be a Pair, got tuple"),
    "a study pair of 2 values": (lambda r, z, lim: study.run_study(r, z, [study.Pair("p", [0.5, 0.0], GOOD[1])],
                                                                   pairs_source="test"),
                                 "pairs[0].start must have 3 values"),
    "a draw count a string": (lambda r, z, lim: study.draw_pairs(r, z, "3", 0), "count must be an integer, got str"),
    "a draw without a zone": (lambda r, z, lim: study.draw_pairs(r, None, 3, 0), "zone must be a Zone, got NoneType"),
    "endpoints of no zone": (lambda r, z, lim: study.default_endpoints(r, "zone.json"), "zone must be a Zone"),
    "names of a float": (lambda r, z, lim: study.pair_names(2.5), "count must be an integer, got float 2.5"),
    "pair count of a string": (lambda r, z, lim: study.default_pair_count("3"), "n must be an integer, got str"),
    "pairs of a number": (lambda r, z, lim: study.read_pairs(123, r), "path must be a str or Path, got int 123"),
    "pairs for a name": (lambda r, z, lim: study.read_pairs("pairs.csv", "rpr3"), "robot must be a Robot, got str"),
    "a pairs file of tuples": (lambda r, z, lim: study.pairs_csv([GOOD]), "pairs[0] must be a Pair, got tuple"),
}


@pytest.mark.parametrize("case", STUDY_API)
def test_bad_arguments_of_the_study_raise_an_input_error_naming_them(rpr3, inputs, case):
    call, message = STUDY_API[case]
    with pytest.raises(InputError) as error:
        call(rpr3, load_zone(inputs / "zone.json"), Limits.for_robot(rpr3))
    assert message in str(error.value)


def test_a_limits_of_another_arm_is_refused(rpr3):
    with pytest.raises(InputError, match=r"limits.velocity has shape \(2,\), rpr3 has 3 joints"):
        zonetraj.plan(rpr3, [0.5, 0.0, 0.5], [2.5, 0.0, 2.0], mode="free", duration_s=2.0,
                      options=PlanOptions(limits=Limits.for_robot(load_robot("planar2r"))))


# --- properties ----------------------------------------------------------------------------

READER_SETTINGS = settings(max_examples=examples(150), deadline=None,
                           suppress_health_check=[HealthCheck.function_scoped_fixture])


@READER_SETTINGS
@given(data=st.binary(max_size=400))
def test_any_bytes_as_a_law_csv_give_a_law_or_an_input_error(inputs, tmp_path, data):
    shutil.copy(inputs / "law.json", tmp_path / "law.json")
    (tmp_path / "law.csv").write_bytes(data)
    with pytest.raises(InputError):  # a valid 21-sample law in 400 random bytes is not on the cards
        load_law(tmp_path / "law.csv")


@READER_SETTINGS
@given(data=st.binary(max_size=300) | st.text(max_size=300).map(str.encode))
def test_any_bytes_as_a_sidecar_or_zone_file_give_an_input_error(inputs, tmp_path, data):
    shutil.copy(inputs / "law.csv", tmp_path / "law.csv")
    (tmp_path / "law.json").write_bytes(data)
    with pytest.raises(InputError):
        load_law(tmp_path / "law.csv")
    (tmp_path / "zone.json").write_bytes(data)
    with pytest.raises(InputError):
        load_zone_analysis(tmp_path / "zone.json")


JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
                    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=5), children,
                                                                                        max_size=3), max_leaves=6)


@READER_SETTINGS
@given(where=st.lists(st.integers(0, 30), min_size=1, max_size=3), value=JSON)
def test_a_zone_json_with_any_field_replaced_gives_a_zone_or_an_input_error(inputs, tmp_path, where, value):
    data = json.loads((inputs / "zone.json").read_text())
    node = data
    for index in where:  # walk down to some field and replace it by any JSON value
        keys = list(node) if isinstance(node, dict) else list(range(len(node)))
        key = keys[index % len(keys)]
        if not isinstance(node[key], (dict, list)) or not node[key] or index == where[-1]:
            break
        node = node[key]
    node[key] = value
    (tmp_path / "zone.json").write_text(json.dumps(data))
    with contextlib.suppress(InputError):
        load_zone_analysis(tmp_path / "zone.json")


FINITE = st.floats(allow_nan=False, allow_infinity=False)


@settings(max_examples=examples(300), deadline=None)
@given(values=st.lists(FINITE, min_size=1, max_size=8))
def test_parse_vector_round_trips_finite_floats(values):
    assert parse_vector(",".join(map(repr, values)), "--q").tolist() == values


@settings(max_examples=examples(100), deadline=None)
@given(values=st.lists(FINITE, min_size=1, max_size=4))
def test_vectors_with_a_leading_minus_are_read_as_option_values(values):
    text = ",".join(map(repr, values))
    args = build_parser("info").parse_args(join_negative_values(["info", "rpr3", "--q", text]))
    assert args.q == text
