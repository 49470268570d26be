"""JointTrajectory export: the message's layout, its points the law's samples (times exact in
integer nanoseconds) or the law evaluated every dt, and the YAML and JSON files parsed back."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from zonetraj.errors import InputError
from zonetraj.laws import MotionLaw, joint_trajectory, load_law, write_joint_trajectory
from zonetraj.laws.export import NS_PER_S, placeholder_joint_names

VERSION_1 = Path(__file__).parents[1] / "data" / "law_v1.csv"  # samples at k · 10 ms
POINT_FIELDS = ["positions", "velocities", "accelerations", "effort", "time_from_start"]


@pytest.fixture(scope="module")
def law(rpr3):
    return replace(load_law(VERSION_1), joint_names=rpr3.joint_names, robot_name=rpr3.name)


@pytest.fixture(scope="module")
def millisecond_law(rpr3):
    """A law sampled at k · 1 ms for 2.5 s (times past 1 s test the seconds' field)."""
    t = np.arange(2501) * 1e-3
    s = t / t[-1]
    shape = np.array([1.0, 0.1, 0.5])
    q = np.outer(10 * s**3 - 15 * s**4 + 6 * s**5, shape) + 0.2
    qd = np.outer((30 * s**2 - 60 * s**3 + 30 * s**4) / t[-1], shape)
    qdd = np.outer((60 * s - 180 * s**2 + 120 * s**3) / t[-1] ** 2, shape)
    return MotionLaw.from_samples(rpr3, (t, q, qd, qdd), method="test")


def nanoseconds(message: dict) -> list[int]:
    return [p["time_from_start"]["sec"] * NS_PER_S + p["time_from_start"]["nanosec"] for p in message["points"]]


def columns(message: dict, field: str) -> np.ndarray:
    return np.array([p[field] for p in message["points"]])


def test_the_message_has_the_layout_of_ros_joint_trajectory(law):
    message = joint_trajectory(law)
    assert list(message) == ["header", "joint_names", "points"]
    assert message["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}
    assert message["joint_names"] == list(law.joint_names)
    assert all(list(p) == POINT_FIELDS for p in message["points"])
    for p in message["points"]:
        assert all(len(p[f]) == law.n and all(type(v) is float for v in p[f]) for f in POINT_FIELDS[:4])
        sec, nanosec = p["time_from_start"]["sec"], p["time_from_start"]["nanosec"]
        assert type(sec) is int and type(nanosec) is int and 0 <= nanosec < NS_PER_S and sec >= 0


@pytest.mark.parametrize("name, period_ns", [("law", 10_000_000), ("millisecond_law", 1_000_000)])
def test_the_points_are_the_samples_at_exact_integer_times(request, name, period_ns):
    law = request.getfixturevalue(name)
    message = joint_trajectory(law)
    for field, kind in zip(POINT_FIELDS, ("q", "qd", "qdd", "tau")):
        assert np.array_equal(columns(message, field), getattr(law, kind)), field
    assert nanoseconds(message) == [k * period_ns for k in range(law.t.size)]


def test_resampling_every_dt_is_eval_at_the_points_times(rpr3, law):
    dt = 0.003  # 0.44 s is not a whole number of periods: the last point is the law's end
    message = joint_trajectory(law, dt)
    ns = nanoseconds(message)
    end = round(law.duration_s * NS_PER_S)
    assert ns == [*range(0, end, 3_000_000), end]
    state = law.eval(np.minimum(np.array(ns) / NS_PER_S, law.t[-1]))
    for field, kind in zip(POINT_FIELDS, ("q", "qd", "qdd", "tau")):
        assert np.array_equal(columns(message, field), getattr(state, kind)), field
    assert np.array_equal(columns(message, "positions")[-1], law.q[-1])


@pytest.mark.parametrize("dt, match", [
    (0.0, r"dt = 0.0 s must be in \[1e-06, 1\] s"), (2.0, "must be in"), (float("nan"), "must be in"),
])
def test_a_bad_controller_period_is_refused(law, dt, match):
    with pytest.raises(InputError, match=match):
        joint_trajectory(law, dt)


def test_a_law_without_joint_names_gets_placeholders(law):
    message = joint_trajectory(replace(law, joint_names=None))
    assert message["joint_names"] == placeholder_joint_names(law.n) == ["joint1", "joint2", "joint3"]


@pytest.mark.parametrize("suffix, parse", [(".yaml", yaml.safe_load), (".yml", yaml.safe_load), (".json", json.loads)])
def test_the_files_parse_back_to_the_message(law, tmp_path, suffix, parse):
    odd = replace(law, joint_names=("yes", "1.5", "elbow: 2"))  # names YAML would read as a bool, a number, a map
    path = write_joint_trajectory(odd, tmp_path / f"trajectory{suffix}")
    assert parse(path.read_text(encoding="utf-8")) == joint_trajectory(odd)  # floats and ints exactly


def test_libyaml_and_python_emitters_write_the_same_bytes(law, tmp_path):
    if not hasattr(yaml, "CSafeDumper"):
        pytest.skip("PyYAML without libyaml: the Python emitter is the only one")
    written = write_joint_trajectory(law, tmp_path / "trajectory.yaml").read_text(encoding="utf-8")
    python = yaml.dump(joint_trajectory(law), Dumper=yaml.SafeDumper, sort_keys=False, default_flow_style=None,
                       allow_unicode=True, width=1 << 30)
    assert written == python


def test_another_extension_is_refused_and_nothing_is_written(law, tmp_path):
    with pytest.raises(InputError, match=r"must end in \.yaml, \.yml, \.json"):
        write_joint_trajectory(law, tmp_path / "trajectory.txt")
    assert list(tmp_path.iterdir()) == []
