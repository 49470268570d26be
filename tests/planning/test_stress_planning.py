"""scripts/stress_planning.py on planar2r: every pair ends in exactly one outcome, and a law
that breaks the model's limits, one that raises a clean error and one that raises anything
else are each counted as what they are; saved ranges combine to the run of them all on two
workers."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path

import pytest

from zonetraj.errors import SolverError
from zonetraj.laws import plan_law
from zonetraj.model import Limits
from zonetraj.planning import PlanOptions

ROOT = Path(__file__).resolve().parents[2]


def _stress_planning():
    spec = importlib.util.spec_from_file_location("stress_planning", ROOT / "scripts" / "stress_planning.py")
    module = sys.modules.setdefault(spec.name, importlib.util.module_from_spec(spec))
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def stress():
    return _stress_planning()


def _outcome(stress, robot, zone, case, make_law=plan_law):
    limits = Limits.for_robot(robot)
    return stress.run_case(robot, zone, limits, case, PlanOptions(limits=limits), make_law=make_law)


def test_every_pair_ends_in_exactly_one_outcome(stress, planar2r, planar2r_zone):
    drawn = stress.cases(planar2r, planar2r_zone, 6, seed=1)
    assert [(c.mode, c.objective) for c in drawn] == [(m, o) for m in stress.MODES for o in stress.OBJECTIVES]
    outcomes = [_outcome(stress, planar2r, planar2r_zone, case) for case in drawn]
    laws = [f"{timing} law" for timing in stress.DEFAULT_TIMINGS]
    for o in outcomes:
        assert o.kind in stress.KINDS
        # a pair is a success exactly when its plan and every law of it passed the dense checks
        assert (o.kind == "success") == (o.stages == dict.fromkeys(["plan", *laws], "ok"))
        assert o.stages.get("plan") in ("ok", "clean", "false", "unexpected")
        if o.stages["plan"] == "ok":
            assert set(o.stages) == {"plan", *laws}
    lines = stress.summary(outcomes)
    counted = {kind: int(line.rsplit(": ", 1)[1]) for kind, line in
               zip(("success", "clean", "unexpected", "false"),
                   [line for line in lines if not line.startswith(" ")][:4])}
    assert sum(counted.values()) == len(drawn)
    assert counted == {kind: sum(o.kind == kind for o in outcomes) for kind in counted}


def test_a_law_past_the_model_s_limits_is_a_false_success(stress, planar2r, planar2r_zone):
    case = stress.cases(planar2r, planar2r_zone, 2, seed=1)[1]  # inside, free T

    def faster(robot, plan, timing, **kwargs):
        # the law played 10 % faster, its τ from the inverse dynamics: consistent, and its own
        # recorded limits raised so that its own check would pass it
        law = plan_law(robot, plan, timing, **kwargs)
        scale = 1.1
        qd, qdd = law.qd * scale, law.qdd * scale ** 2
        limits = Limits(law.limits.velocity * 2, law.limits.acceleration * 2, law.limits.jerk, law.limits.effort * 2)
        return dataclasses.replace(law, t=law.t / scale, qd=qd, qdd=qdd, tau=robot.dynamics.inverse(law.q, qd, qdd),
                                   limits=limits)

    honest = _outcome(stress, planar2r, planar2r_zone, case)
    assert honest.kind == "success"
    planted = _outcome(stress, planar2r, planar2r_zone, case, make_law=faster)
    assert planted.kind == "false"
    assert planted.stages == {"plan": "ok", "nlp law": "false", "toppra law": "false"}
    assert any(detail.startswith("toppra law: ") and "beyond its limit" in detail for detail in planted.details)
    # the nlp law's duration is no longer the plan's, nor its period 1 ms
    nlp = next(detail for detail in planted.details if detail.startswith("nlp law: "))
    assert "duration" in nlp and "not every 0.001 s" in nlp


def test_a_law_maker_s_errors_are_counted_by_their_class(stress, planar2r, planar2r_zone):
    case = stress.cases(planar2r, planar2r_zone, 1, seed=1)[0]

    def failing(error):
        def make_law(robot, plan, timing, **kwargs):
            if timing == "toppra":
                raise error
            return plan_law(robot, plan, timing, **kwargs)
        return make_law

    clean = _outcome(stress, planar2r, planar2r_zone, case,
                     make_law=failing(SolverError("no", solver="toppra", status="ERR", violated="effort")))
    assert (clean.kind, clean.status) == ("clean", "toppra law: SolverError ERR (violates effort)")
    assert clean.stages == {"plan": "ok", "nlp law": "ok", "toppra law": "clean"}
    broken = _outcome(stress, planar2r, planar2r_zone, case, make_law=failing(ValueError("a bug")))
    assert (broken.kind, broken.details) == ("unexpected", ("toppra law: ValueError: a bug",))


def test_saved_ranges_combine_to_the_whole_run_on_two_workers(stress, tmp_path, monkeypatch, capsys):
    monkeypatch.syspath_prepend(str(ROOT / "scripts"))  # the spawned workers import the script by its name

    def run(*args: str) -> tuple[int, str]:
        monkeypatch.setattr(sys, "argv", ["stress_planning.py", "--model", "planar2r", *args])
        code = stress.main()
        return code, capsys.readouterr().out

    for part in ("0:1", "1:2"):
        assert run("--pairs", "2", "--seed", "2", "--range", part, "--save", str(tmp_path / f"{part[0]}.json"))[0] == 0
    code, whole = run("--pairs", "2", "--seed", "2", "--workers", "2")
    combined_code, combined = run("--combine", str(tmp_path / "0.json"), str(tmp_path / "1.json"))
    assert code == combined_code == 0

    def counts(out: str) -> list[str]:  # the summary but the CPU times, which differ run to run
        lines = out.splitlines()
        return [line for line in lines[next(i for i, line in enumerate(lines) if line.startswith("successes")):]
                if "CPU time" not in line]
    assert counts(whole) == counts(combined)
    assert counts(whole)[0].endswith(": 2")  # both planar2r pairs succeed
    assert combined.splitlines()[0] == "planar2r: 2 of the 2 pairs from seed 2 in 2 files"
