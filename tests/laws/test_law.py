"""MotionLaw: the checks catch what they claim to, and the CSV + JSON files round-trip exactly
and reject bad input with the line at fault."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from tests.laws.ellipse_zone import EllipseZone
from zonetraj.errors import InputError
from zonetraj.laws import MotionLaw, csv_header, load_law, toppra_law
from zonetraj.model import Limits

DT = 1e-3


def bang_bang(rpr3, distance=1.3, accel=5.0, dt=DT):
    """q1 rest to rest over ``distance`` rad at ±accel, switching between samples (exact samples)."""
    half = np.sqrt(distance / accel)
    t = np.linspace(0, 2 * half, round(2 * half / dt / 0.999) + 1)
    assert np.abs(t - half).min() > 0.1 * dt  # the switch falls between samples
    first = t <= half
    q1 = np.where(first, 0.5 * accel * t ** 2, distance - 0.5 * accel * (2 * half - t) ** 2)
    qd1 = np.where(first, accel * t, accel * (2 * half - t))
    qdd1 = np.where(first, accel, -accel)
    q = np.column_stack([0.5 + q1, np.full_like(t, 0.1), np.full_like(t, 0.3)])
    zeros = np.zeros_like(q)
    qd, qdd = zeros.copy(), zeros.copy()
    qd[:, 0], qdd[:, 0] = qd1, qdd1
    return MotionLaw.from_samples(rpr3, (t, q, qd, qdd), method="test")


@pytest.fixture(scope="module")
def law(rpr3):
    s = np.linspace(0, 1, 12)
    path = np.column_stack([0.5 + 2 * s, 0.2 * np.sin(np.pi * s), 1.0 * np.cos(np.pi * s)])
    return toppra_law(rpr3, path, Limits.for_robot(rpr3), zone=EllipseZone())


def test_exact_analytic_law_passes_every_check_despite_acceleration_jumps(rpr3):
    law = bang_bang(rpr3)
    limits = Limits.for_robot(rpr3, acceleration=5.0 * (1 + 1e-9))
    report = law.check(rpr3, limits, check_jerk=False)
    assert report.ok, report.summary()
    assert report["acceleration limits"].worst == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("corrupt, failing", [
    (lambda law: (law.qd * 1.005, law.qdd), "qd consistent with q"),
    (lambda law: (law.qd + 0.01, law.qdd), "qd consistent with q"),
    (lambda law: (law.qd, law.qdd * 0.95), "qdd consistent with qd"),
    (lambda law: (law.qd, np.roll(law.qdd, 3, axis=0)), "qdd consistent with qd"),
])
def test_checks_catch_kinematically_inconsistent_laws(rpr3, law, corrupt, failing):
    assert law.check(rpr3).ok
    qd, qdd = corrupt(law)
    report = MotionLaw.from_samples(rpr3, (law.t, law.q, qd, qdd), method=law.method, limits=law.limits).check(rpr3)
    assert [f.name for f in report.failures()] == [failing], report.summary()


@pytest.mark.parametrize("corrupt, failing", [
    (lambda law: replace(law, tau=law.tau + 1e-3), "tau = inverse dynamics"),
    (lambda law: replace(law, model_hash="0" * 64), "model"),
])
def test_checks_catch_wrong_efforts_and_models(rpr3, law, corrupt, failing):
    report = corrupt(law).check(rpr3)
    assert [f.name for f in report.failures()] == [failing], report.summary()


def test_limit_zone_and_range_checks_report_where(rpr3, law):
    tight = replace(law.limits, velocity=law.limits.velocity * 0.5)
    finding = law.check(rpr3, tight)["velocity limits"]
    peak = np.abs(law.qd) / tight.velocity
    k, j = np.unravel_index(np.argmax(peak), peak.shape)
    assert not finding.ok and finding.worst == pytest.approx(peak.max())
    assert f"t = {law.t[k]:.4f} s, joint {j + 1}" in finding.detail

    small = EllipseZone(radii=(0.1, 0.5))
    zone = law.check(rpr3, zone=small)["zone"]
    assert not zone.ok and zone.worst == pytest.approx(small.distance_outside(law.q).max())

    shifted = replace(law, q=law.q + np.array([0.0, 0.35, 0.0]))
    assert not shifted.check(rpr3)["joint ranges"].ok


def test_a_finding_that_is_not_there_is_an_input_error_naming_those_that_are(rpr3, law):
    report = law.check(rpr3)
    with pytest.raises(InputError, match=r"no check named 'zone': the findings are 'model', 'joint ranges', "):
        report["zone"]  # no zone given: no zone finding


def test_jerk_is_checked_for_jerk_limited_methods_only(rpr3, law):
    assert "jerk limits" not in [f.name for f in law.check(rpr3).findings]
    forced = law.check(rpr3, check_jerk=True)["jerk limits"]
    assert not forced.ok  # TOPPRA's accelerations jump


def test_csv_round_trip_is_exact(rpr3, law, tmp_path):
    csv_path, sidecar = law.to_csv(tmp_path / "law.csv")
    assert sidecar == tmp_path / "law.json"
    assert csv_path.read_text().splitlines()[0] == ",".join(csv_header(3, rpr3.joint_names))
    back = load_law(csv_path)
    for name in ("t", "q", "qd", "qdd", "tau"):
        assert np.array_equal(getattr(back, name), getattr(law, name)), name
    assert back.limits.to_dict() == law.limits.to_dict()
    assert (back.method, back.model_hash, back.zone, back.info) == (law.method, law.model_hash, law.zone, law.info)
    assert (back.robot_name, back.joint_names) == (rpr3.name, tuple(rpr3.joint_names))
    meta = json.loads(sidecar.read_text())
    assert meta["duration"] == law.duration_s and meta["zone"]["alpha"] == EllipseZone.alpha
    assert back.check(rpr3, zone=EllipseZone()).ok


def _rewrite(path, line_number, edit):
    lines = path.read_text().splitlines()
    lines[line_number - 1] = edit(lines[line_number - 1])
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("line, edit, message", [
    (1, lambda h: h.rsplit(",", 1)[0], "line 1: missing columns ['tau_q3']"),
    (7, lambda row: ",".join(["0.001"] + row.split(",")[1:]), "line 7: t = 0.001 does not increase"),
    (9, lambda row: ",".join(row.split(",")[:4] + ["nan"] + row.split(",")[5:]), "line 9: column qd_q1 is nan"),
    (12, lambda row: row.rsplit(",", 1)[0], "line 12: 12 values, expected 13"),
    (15, lambda row: ",".join(row.split(",")[:2] + ["abc"] + row.split(",")[3:]), "line 15: 'abc' is not a number"),
])
def test_bad_csv_is_rejected_with_the_line(law, tmp_path, line, edit, message):
    csv_path, _ = law.to_csv(tmp_path / "law.csv")
    _rewrite(csv_path, line, edit)
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]").replace("(", r"\(")):
        load_law(csv_path)


def test_missing_or_foreign_sidecar_is_rejected(law, tmp_path):
    csv_path, sidecar = law.to_csv(tmp_path / "law.csv")
    sidecar.write_text(json.dumps({"hello": 1}))
    with pytest.raises(InputError, match="not a zonetraj motion-law sidecar"):
        load_law(csv_path)
    sidecar.unlink()
    with pytest.raises(InputError, match=r"sidecar .* not found"):
        load_law(csv_path)


def test_law_construction_rejects_nan_and_unordered_times(rpr3, law):
    with pytest.raises(InputError, match="finite"):
        replace(law, q=np.where(law.q > 1, np.nan, law.q))
    with pytest.raises(InputError, match=r"t\[5\]"):
        replace(law, t=np.where(np.arange(law.t.size) == 5, 0.0, law.t))
