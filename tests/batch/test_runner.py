"""Running a study: on a LocalCluster as in this process, row for row; a restart redoes nothing
that finished, also after a worker and then the whole command were killed; a failing task is
recorded and the rest complete. 2 variants × 3 motions × 2 modes on rpr3, 12 intervals."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from zonetraj.batch.runner import run_batch
from zonetraj.batch.spec import read_study
from zonetraj.batch.store import TaskStore
from zonetraj.batch.tasks import study_columns
from zonetraj.study import rows_csv

STUDY = """
[study]
modes = ["inside", "free"]
[arm]
model = "rpr3"
[variants]
grid = { m3 = [0.5, 2.0] }
[motions]
kind = "random"
count = 3
[planner]
intervals = 12
"""
TASKS = 2 * 3 * 2


def _csv(study, out: Path, run) -> str:
    return rows_csv(run.rows(out), study_columns(study.varied))


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The study run in this process: (study, folder, study.csv text)."""
    folder = tmp_path_factory.mktemp("serial")
    (folder / "s.toml").write_text(STUDY)
    study = read_study(folder / "s.toml")
    run = run_batch(study, folder / "out", workers=0)
    assert run.executed == TASKS and len(run.tasks) == TASKS
    return study, folder / "out", _csv(study, folder / "out", run)


def _attempts(out: Path) -> dict[str, int]:
    counts: dict[str, int] = {}
    for path in (out / "attempts").glob("*.json"):
        task = json.loads(path.read_text())["task"]
        counts[task] = counts.get(task, 0) + 1
    return counts


def test_a_local_cluster_gives_the_serial_rows_bit_for_bit(serial, tmp_path):
    study, _, expected = serial
    run = run_batch(study, tmp_path / "out", workers=2)
    assert run.executed == TASKS
    assert _csv(study, tmp_path / "out", run) == expected
    assert expected.count("\n") == 1 + TASKS * len(study.options.timings)


def test_a_restart_redoes_nothing_that_finished(serial):
    study, out, expected = serial
    before = _attempts(out)
    run = run_batch(study, out, workers=0)
    assert (run.executed, run.reused) == (0, TASKS)
    assert _attempts(out) == before and set(before.values()) == {1}
    assert _csv(study, out, run) == expected


def _wait_for(condition, timeout_s: float = 120.0) -> None:
    """Wait until ``condition()`` (a state of files) holds; every state waited for is one the
    command reaches whatever its speed, since the tasks it could race are held at the gate."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


# On the command's PYTHONPATH (it and its Dask workers run it at start-up): once
# zonetraj.batch.tasks is imported, every task waits, after its attempt record and before its
# work, until the test releases it with a file named after it, so the test decides which tasks
# finish before the kill. (Importing zonetraj from sitecustomize itself hangs the interpreter's
# start-up, hence the import hook.)
GATE = """
import importlib.abc, importlib.util, os, sys, time
from pathlib import Path

class Gate(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name != "zonetraj.batch.tasks":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        load = spec.loader.exec_module

        def exec_module(module):
            load(module)
            gate, run = Path(os.environ["ZONETRAJ_TEST_GATE"]), module._run

            def gated(task, store):
                while not (gate / task.id).exists():
                    time.sleep(0.01)
                return run(task, store)
            module._run = gated
        spec.loader.exec_module = exec_module
        return spec

if os.environ.get("ZONETRAJ_TEST_GATE"):
    sys.meta_path.insert(0, Gate())
"""


def test_killed_worker_then_killed_command_restart_loses_and_repeats_nothing(serial, tmp_path):
    _, _, expected = serial
    (tmp_path / "s.toml").write_text(STUDY)
    out, gate, hook = tmp_path / "out", tmp_path / "gate", tmp_path / "hook"
    gate.mkdir()
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(GATE)
    command = [sys.executable, "-m", "zonetraj.cli", "study", str(tmp_path / "s.toml"), "--out", str(out),
               "--workers", "2"]
    env = {**os.environ, "ZONETRAJ_TEST_GATE": str(gate),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(hook), os.environ.get("PYTHONPATH")]))}
    store = TaskStore(out)
    finish_before = TASKS // 2
    # In a session of its own, so that SIGKILL reaches the command and its worker processes.
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
                               env=env)
    try:
        def held() -> list[dict]:
            started = [json.loads(p.read_text()) for p in store.attempts.glob("*.json")]
            return [a for a in started if not store.result_path(a["task"]).exists()
                    and not (gate / a["task"]).exists()]

        _wait_for(lambda: held())
        victim = held()[0]
        os.kill(victim["pid"], signal.SIGKILL)  # a worker dies mid-task: Dask runs the task again elsewhere
        for _ in range(finish_before):  # release one held task at a time (the victim once it runs again)
            _wait_for(lambda: [a for a in held() if a["task"] != victim["task"]
                               or _attempts(out).get(victim["task"], 0) >= 2])
            task = next(a["task"] for a in held() if a["task"] != victim["task"]
                        or _attempts(out).get(victim["task"], 0) >= 2)
            (gate / task).touch()
            _wait_for(store.result_path(task).exists)
        os.killpg(process.pid, signal.SIGKILL)  # then the whole command, the other tasks held
        process.wait(30)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    done_before = {p.stem for p in store.tasks.glob("*.json")}
    attempts_before = _attempts(out)
    assert len(done_before) == finish_before
    restarted = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert restarted.returncode in (0, 1), restarted.stderr
    assert f"{TASKS - len(done_before)} run now, {len(done_before)} done before" in restarted.stdout
    attempts = _attempts(out)
    assert all(attempts[task] == attempts_before[task] for task in done_before)  # nothing finished ran again
    assert len(list(store.tasks.glob("*.json"))) == TASKS  # nothing lost
    assert attempts[victim["task"]] >= 2
    assert (out / "study.csv").read_text() == expected


def test_a_failing_task_is_recorded_with_its_error_and_the_rest_complete(tmp_path):
    """The first motion plans in every mode (pair p01 of m3 = 2 kg drawn from seed 0); the
    second one's endpoints lie outside the zone: its inside plan fails with the
    planner's reason (and its free plan, without an inside plan to start from, still runs)."""
    (tmp_path / "pairs.csv").write_text('pair,start,goal\n'
                                        'ok,"2.111887353649888,-0.34972053310516094,-0.2340197753892328",'
                                        '"5.0034566918264245,-0.26935779100625257,-2.1110458612900973"\n'
                                        'far,"0.1,0.1,0.1","0.2,0.2,0.2"\n')
    (tmp_path / "s.toml").write_text(STUDY.replace('kind = "random"\ncount = 3', 'kind = "file"\nfile = "pairs.csv"')
                                     .replace("m3 = [0.5, 2.0]", "m3 = [2.0]"))
    study = read_study(tmp_path / "s.toml")
    run = run_batch(study, tmp_path / "out", workers=0)
    rows = {(r["pair"], r["mode"], r["timing"]): r for r in run.rows(tmp_path / "out")}
    assert len(rows) == 2 * 2 * 2 and run.executed == 4
    failed = rows[("far", "inside", "nlp")]
    assert failed["failed_stage"] == "planning" and failed["error"] and failed["energy_J"] is None
    assert run.failed >= 1
    assert all(r["error"] is None and r["energy_J"] > 0 for (pair, _, _), r in rows.items() if pair == "ok")


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (dead, not yet reaped)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_ctrl_c_with_a_task_under_way_stops_the_command_and_its_worker(tmp_path):
    # Promptness as events: SIGINT while the one worker runs a task that would never end by
    # itself (held at the gate) stops the command with status 130 and kills the worker, rather
    # than waiting for the task (distributed's graceful close waits 4 s, then kills).
    (tmp_path / "s.toml").write_text(STUDY)
    out, gate, hook = tmp_path / "out", tmp_path / "gate", tmp_path / "hook"
    gate.mkdir()
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(GATE)
    env = {**os.environ, "ZONETRAJ_TEST_GATE": str(gate),
           "PYTHONPATH": os.pathsep.join(filter(None, [str(hook), os.environ.get("PYTHONPATH")]))}
    process = subprocess.Popen([sys.executable, "-m", "zonetraj.cli", "study", str(tmp_path / "s.toml"), "--out",
                                str(out), "--workers", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True, start_new_session=True, env=env)
    store = TaskStore(out)
    try:
        _wait_for(lambda: store.attempts.is_dir() and any(store.attempts.glob("*.json")))
        held = json.loads(next(store.attempts.glob("*.json")).read_text())
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 130, stderr
    assert stderr.splitlines()[-1] == "zonetraj: interrupted" and "Traceback" not in stderr
    assert not _running(held["pid"])
    assert not store.result_path(held["task"]).exists()  # stopped, not finished
