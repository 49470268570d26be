"""Law files, format version 2: columns named by joint, the robot and joint names in the
sidecar; version-1 files (columns q1..qn, written by the code before version 2) still read."""

from __future__ import annotations

import csv
import json
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from zonetraj.errors import InputError
from zonetraj.laws import MotionLaw, load_law
from zonetraj.laws.law import FORMAT_VERSION, KINDS

# Written by zonetraj at commit 4796e17 (format version 1): a TOPPRA law of rpr3, 45 samples at 10 ms.
VERSION_1 = Path(__file__).parents[1] / "data" / "law_v1.csv"
AWKWARD = ("base_yaw", "elbow,2", 'tool "z"')  # an underscore, a comma, quotes


@pytest.fixture(scope="module")
def old():
    return load_law(VERSION_1)


def test_a_version_1_file_reads_as_its_numbers(rpr3, old):
    meta = json.loads(VERSION_1.with_suffix(".json").read_text())
    assert meta["version"] == 1 and "joint_names" not in meta
    table = np.loadtxt(VERSION_1, delimiter=",", skiprows=1)
    n = meta["joints"]
    for i, kind in enumerate(KINDS):
        assert np.array_equal(getattr(old, kind), table[:, 1 + i * n: 1 + (i + 1) * n]), kind
    assert np.array_equal(old.t, table[:, 0])
    assert (old.joint_names, old.robot_name, old.method, old.model_hash) == (None, None, "toppra", meta["model_hash"])
    # the numbers are rpr3's law: kinematically consistent, τ its inverse dynamics, within its limits
    # (the "model" finding compares the model file's hash, which any edit of rpr3's MJCF changes)
    failures = [f.name for f in old.check(rpr3).failures()]
    assert failures in ([], ["model"]), failures


def test_a_version_1_law_written_again_gets_the_new_format(rpr3, old, tmp_path):
    named = replace(old, joint_names=rpr3.joint_names, robot_name=rpr3.name)
    csv_path, sidecar = named.to_csv(tmp_path / "law.csv")
    assert csv_path.read_text().splitlines()[0] == "t," + ",".join(
        f"{kind}_{name}" for kind in KINDS for name in rpr3.joint_names)
    meta = json.loads(sidecar.read_text())
    assert (meta["version"], meta["robot"], meta["joint_names"]) == (FORMAT_VERSION, "rpr3", rpr3.joint_names)
    back = load_law(csv_path)
    assert back.joint_names == tuple(rpr3.joint_names) and back.robot_name == "rpr3"
    for kind in ("t", *KINDS):
        assert np.array_equal(getattr(back, kind), getattr(old, kind)), kind


def test_laws_made_for_a_robot_carry_its_name_joints_and_digest(rpr3, old):
    law = MotionLaw.from_samples(rpr3, (old.t, old.q, old.qd, old.qdd), method="test")
    meta = law.metadata()
    assert (meta["robot"], meta["joint_names"], meta["model_hash"]) == (rpr3.name, rpr3.joint_names,
                                                                        rpr3.model_hash)


def test_joint_names_with_underscores_commas_and_quotes_round_trip(old, tmp_path):
    csv_path, _ = replace(old, joint_names=AWKWARD).to_csv(tmp_path / "law.csv")
    with csv_path.open(newline="") as handle:
        header = next(csv.reader(handle))
    assert len(header) == 1 + 4 * len(AWKWARD)
    # each column splits at its first underscore into the kind and the joint's name
    assert [tuple(column.split("_", 1)) for column in header[1:]] == [(k, n) for k in KINDS for n in AWKWARD]
    back = load_law(csv_path)
    assert back.joint_names == AWKWARD and np.array_equal(back.tau, old.tau)


def test_a_header_that_does_not_name_the_sidecars_joints_is_refused(rpr3, old, tmp_path):
    csv_path, _ = replace(old, joint_names=rpr3.joint_names).to_csv(tmp_path / "law.csv")
    shutil.copy(VERSION_1, csv_path)  # q1..qn columns under a sidecar that names the joints
    with pytest.raises(InputError, match=r"line 1: missing columns \['q_q1'"):
        load_law(csv_path)


@pytest.mark.parametrize("names, match", [
    (("a", "b"), "must be 3 non-empty one-line strings"),
    (("a", "b", ""), "must be 3 non-empty one-line strings"),
    (("a", "b\nc", "d"), "must be 3 non-empty one-line strings"),
    (("a", "b", "a"), "repeat a name"),
])
def test_bad_joint_names_are_refused(old, names, match):
    with pytest.raises(InputError, match=match):
        replace(old, joint_names=names)


@pytest.mark.parametrize("edit, match", [
    ({"joint_names": "q1,q2,q3"}, "is not a list"),
    ({"joint_names": ["q1", "q2"]}, "must be 3 non-empty"),
    ({"joint_names": ["q1", "q1", "q3"]}, "repeat a name"),
    ({"robot": 5}, "robot is 5, not a string"),
    ({"version": FORMAT_VERSION + 1}, f"version {FORMAT_VERSION + 1} is not one this zonetraj reads"),
    ({"version": "2"}, "version '2' is not one"),
])
def test_a_malformed_sidecar_is_refused_by_name(rpr3, old, tmp_path, edit, match):
    csv_path, sidecar = replace(old, joint_names=rpr3.joint_names).to_csv(tmp_path / "law.csv")
    sidecar.write_text(json.dumps({**json.loads(sidecar.read_text()), **edit}))
    with pytest.raises(InputError, match=match) as raised:
        load_law(csv_path)
    assert str(raised.value).startswith(f"{sidecar}: ") and "\n" not in str(raised.value)
