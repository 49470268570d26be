"""The corpus of tests/cli/test_corpus.py, continued with what goes wrong around the inputs:
two commands into one --out, a symbolic link as --out, a full disk, an unwritable cache of
compiled code, an unreachable scheduler, paths that are not UTF-8 and a deep URDF tree. Each
case ends in one line `zonetraj: error: …` (status 2 for the user's input, 1 for a run the
machine failed) or in the work done, with the earlier output intact and no debris beside it."""

from __future__ import annotations

import errno
import os
import pathlib
import resource
import signal
import socket
import subprocess
import sys

import numpy as np
import pytest

from tests.cli.test_corpus import listing, refused
from tests.reference import mujoco_reference
from zonetraj._core.files import output_folder, write_atomically
from zonetraj.cli import main
from zonetraj.errors import InputError, ModelError
from zonetraj.model import load_robot


def command(argv: list[str], **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "zonetraj.cli", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)


def failed(argv: list[str], capsys, status: int, message: str) -> str:
    """Run ``argv`` in-process: ``status``, one line naming ``message``; returns the line."""
    assert main(argv) == status
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert lines[-1].startswith("zonetraj: error: ") and message in lines[-1], captured.err
    assert "Traceback" not in captured.err and not any(line.startswith("zonetraj: error") for line in lines[:-1])
    return lines[-1]


def contents(folder: pathlib.Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


ANALYZE = ["analyze", "planar2r", "--no-figures", "--grid", "21"]


@pytest.fixture(scope="module")
def earlier(tmp_path_factory):
    """An earlier `analyze` output: (folder, its files)."""
    out = tmp_path_factory.mktemp("earlier") / "out"
    assert main([*ANALYZE, "--out", str(out)]) == 0
    return out, contents(out)


# --- two commands into one --out -------------------------------------------------------------

def test_a_second_command_into_an_out_being_written_is_refused_and_the_first_keeps_its_result(tmp_path):
    # This process is the first command (it holds the staging folder); the second is a process of
    # its own, started once the first has staged a file, and ends before the first does.
    out = tmp_path / "out"
    with output_folder(out, "--out", "zone.json") as staging:
        write_atomically(staging / "zone.json", "first\n")
        second = command([*ANALYZE, "--out", str(out)])
        _, stderr = second.communicate(timeout=300)
        assert second.returncode == 2, stderr
        assert stderr.splitlines() == [f"zonetraj: error: --out {out} is being written by another zonetraj command "
                                       f"(pid {os.getpid()}); wait for it or choose another --out"]
        assert staging.is_dir()
    assert contents(out) == {"zone.json": b"first\n"}
    assert listing(tmp_path) == ["out", "out/zone.json"]


def test_a_killed_commands_lock_and_staging_are_no_obstacle_and_leave_no_debris(tmp_path):
    out = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", "import time\nfrom zonetraj._core.files import output_folder\n"
                               f"with output_folder({str(out)!r}, '--out', 'zone.json') as staging:\n"
                               "    (staging / 'zone.json').write_text('half')\n    print('held', flush=True)\n"
                               "    time.sleep(600)\n"], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "held\n"
        assert len(list(tmp_path.glob(".out.*.tmp"))) == 1 and (tmp_path / ".out.lock").is_file()
    finally:
        holder.kill()
        holder.wait()
    assert main([*ANALYZE, "--out", str(out)]) == 0
    assert listing(tmp_path) == ["out", "out/zone.json"]


# --- a symbolic link as --out ----------------------------------------------------------------

def test_a_symlinked_out_is_written_into_its_target_and_stays_a_link(tmp_path, earlier):
    (tmp_path / "empty").mkdir()
    (tmp_path / "l").symlink_to("empty")
    for _ in range(2):  # a new output, then one replacing it
        assert main([*ANALYZE, "--out", str(tmp_path / "l")]) == 0
        assert (tmp_path / "l").is_symlink() and os.readlink(tmp_path / "l") == "empty"
        assert contents(tmp_path / "empty") == earlier[1]
        assert listing(tmp_path) == ["empty", "empty/zone.json", "l"]


def test_a_dangling_link_as_out_makes_its_target(tmp_path, earlier):
    (tmp_path / "l").symlink_to(tmp_path / "new" / "out")
    assert main([*ANALYZE, "--out", str(tmp_path / "l")]) == 0
    assert contents(tmp_path / "new" / "out") == earlier[1]


def test_a_loop_of_links_as_out_is_refused_by_name(tmp_path, capsys):
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    refused([*ANALYZE, "--out", str(tmp_path / "a")], capsys, "is a symbolic link that loops")
    assert listing(tmp_path) == ["a", "b"]


# --- a full disk ------------------------------------------------------------------------------

@pytest.fixture
def full_disk(monkeypatch):
    """Every text file written into a folder named ``out`` (or its staging) fails as on a full
    disk: a write(2) with ENOSPC, whose OSError has no file name."""
    write_text = pathlib.Path.write_text

    def full(self, *args, **kwargs):
        if self.parent.name == "out" or self.parent.name.startswith(".out."):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return write_text(self, *args, **kwargs)

    monkeypatch.setattr(pathlib.Path, "write_text", full)


STUDY = """
[arm]
model = "rpr3"
[variants]
grid = { m3 = [0.5, 2.0] }
[motions]
kind = "random"
count = 1
"""


@pytest.mark.parametrize("argv", [ANALYZE, ["run", "planar2r", "--pairs", "1", "--grid", "21"],
                                  ["study", "STUDY", "--workers", "0"]], ids=["analyze", "run", "study"])
def test_a_full_disk_is_one_line_naming_the_file_and_the_earlier_output_stays(tmp_path, capsys, full_disk, argv):
    out = tmp_path / "out"
    out.mkdir()
    marker = {"analyze": "zone.json", "run": "study.json", "study": "batch.json"}[argv[0]]
    (out / marker).write_bytes(b"earlier\n")  # an earlier output, as far as the check goes
    (tmp_path / "s.toml").write_bytes(STUDY.encode())
    argv = [str(tmp_path / "s.toml") if a == "STUDY" else a for a in argv]
    line = failed([*argv, "--out", str(out)], capsys, 1, "No space left on device (ENOSPC): free some space")
    assert str(out) in line and ".tmp" not in line
    assert contents(out) == {marker: b"earlier\n"}
    assert listing(tmp_path) == ["out", f"out/{marker}", "s.toml"]


def test_a_file_size_limit_in_a_real_process_is_one_line_and_the_earlier_output_stays(tmp_path, earlier):
    # A real failing write(2), for any user: RLIMIT_FSIZE below zone.json's size (with SIGXFSZ
    # ignored, the write fails with EFBIG instead of killing the process).
    out = tmp_path / "out"
    assert main([*ANALYZE, "--out", str(out)]) == 0
    limit = len(earlier[1]["zone.json"]) // 2

    def limited() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    process = command([*ANALYZE, "--out", str(out)], preexec_fn=limited)
    _, stderr = process.communicate(timeout=300)
    assert process.returncode == 1, stderr
    assert stderr.splitlines()[-1] == (f"zonetraj: error: {out}/zone.json: File too large (EFBIG): free some space "
                                       "or write elsewhere")
    assert contents(out) == earlier[1]
    assert listing(tmp_path) == ["out", "out/zone.json"]


def test_an_oserror_of_the_code_keeps_its_traceback(tmp_path, monkeypatch):
    from zonetraj.cli import analyze

    def lost(*args, **kwargs):
        raise FileNotFoundError(errno.ENOENT, "a file of zonetraj's own", "somewhere")

    monkeypatch.setattr(analyze, "write_analysis", lost)
    with pytest.raises(FileNotFoundError):
        main([*ANALYZE, "--out", str(tmp_path / "out")])
    assert list(tmp_path.iterdir()) == []


# --- an unwritable cache of compiled code, an unreachable scheduler ---------------------------

def test_a_cache_under_a_file_gives_way_to_a_temporary_one_with_a_warning(tmp_path):
    # A read-only cache cannot be made by chmod for root: a path under a regular file fails the
    # same way for every user (ENOTDIR where EACCES or EROFS would be).
    (tmp_path / "file").write_text("")
    cache = tmp_path / "file" / "cache"
    process = command(["info", "planar2r"], env={**os.environ, "ZONETRAJ_CACHE_DIR": str(cache)})
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 0, stderr
    assert f"cannot write the cache of compiled code {cache} (Not a directory); compiling into" in stderr
    assert "M(q)" in stdout and "Traceback" not in stderr


def test_an_unreachable_scheduler_is_refused_before_anything_is_written(tmp_path, capsys):
    with socket.socket() as probe:  # a port nothing listens on: bound, then closed
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    (tmp_path / "s.toml").write_text(STUDY)
    refused(["study", str(tmp_path / "s.toml"), "--scheduler", f"tcp://127.0.0.1:{port}", "--out",
             str(tmp_path / "out")], capsys, f"--scheduler tcp://127.0.0.1:{port}: cannot connect (Connection refused)")
    assert listing(tmp_path) == ["s.toml"]


def test_a_scheduler_that_fails_dasks_handshake_after_the_check_is_an_input_error(monkeypatch):
    # Something else listening there, or a scheduler gone since the check: Dask's Client raises
    # an OSError (a reset connection, "Timed out trying to connect … after 30 s").
    import distributed

    from zonetraj.batch.runner import dask_client

    def unreachable(address, timeout):
        raise OSError(f"Timed out trying to connect to {address} after {timeout}")

    monkeypatch.setattr(distributed, "Client", unreachable)
    message = r"^--scheduler tcp://127.0.0.1:1: Timed out trying to connect to tcp://127.0.0.1:1 after 30s: start a"
    with pytest.raises(InputError, match=message), dask_client(0, "tcp://127.0.0.1:1"):
        pass


# --- paths that are not UTF-8 ----------------------------------------------------------------

NOT_UTF8 = os.fsdecode(b"\xff")  # how Python reads the byte 0xff of a path: a lone surrogate


def test_an_mjcf_path_that_is_not_utf8_is_refused_before_any_work(tmp_path, capsys):
    model = tmp_path / f"arm{NOT_UTF8}.xml"
    model.write_bytes(pathlib.Path(load_robot("planar2r").path).read_bytes())
    refused(["analyze", str(model), "--out", str(tmp_path / "out")], capsys, "is not UTF-8, which MuJoCo needs")
    assert listing(tmp_path) == [model.name]


def test_a_study_out_that_is_not_utf8_is_refused_before_anything_is_written(tmp_path, capsys):
    (tmp_path / "s.toml").write_text(STUDY)  # rpr3 variants: MJCF files MuJoCo opens from --out
    refused(["study", str(tmp_path / "s.toml"), "--workers", "0", "--out", str(tmp_path / f"out{NOT_UTF8}")], capsys,
            "is not UTF-8, which MuJoCo needs to open the variants' models")
    assert listing(tmp_path) == ["s.toml"]


def test_a_urdf_path_that_is_not_utf8_loads_as_python_reads_it():
    source = pathlib.Path(__file__).parents[1] / "data" / "two_link.urdf"
    copy = pathlib.Path(os.fsdecode(os.fsencode(source.with_name(f"arm{NOT_UTF8}.urdf"))))
    try:
        copy.write_bytes(source.read_bytes())
        q = np.array([0.3, -0.4])
        assert np.array_equal(load_robot(copy).dynamics.M(q), load_robot(source).dynamics.M(q))
    finally:
        copy.unlink(missing_ok=True)


def test_a_pairs_file_path_that_is_not_utf8_is_written_into_the_report_and_printed(tmp_path):
    # In a process of its own: the path comes in as bytes, and stdout is strict UTF-8, as under a
    # locale other than C.
    pairs = tmp_path / f"p{NOT_UTF8}.csv"
    pairs.write_text('start,goal\n"0.5,0.3","1.5,0.8"\n')
    argv = ["run", "planar2r", "--pairs-file", os.fsencode(pairs), "--grid", "21", "--intervals", "12", "--timing",
            "nlp", "--out", str(tmp_path / "out")]
    process = subprocess.run([sys.executable, "-m", "zonetraj.cli", *argv], capture_output=True, timeout=600,
                             env={**os.environ, "PYTHONIOENCODING": "utf-8:strict"})
    assert process.returncode in (0, 1), process.stderr.decode()  # 1: a step failed, listed in the report
    assert b"1 pairs, read from " + os.fsencode(pairs) in process.stdout  # its own bytes
    escaped = str(pairs).encode("utf-8", "backslashreplace").decode()
    assert f"read from {escaped}" in (tmp_path / "out" / "report.md").read_text(encoding="utf-8")


# --- a deep URDF tree ------------------------------------------------------------------------

def _chain_urdf(links: int, loop: bool = False) -> str:
    inertial = ('<inertial><mass value="0.1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/>'
                "</inertial>")
    parts = [f'<link name="l{i}">{inertial}</link>' for i in range(links + 1)]
    parts.append('<joint name="j0" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/>'
                 '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>')
    parts += [f'<joint name="f{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/>'
              '<origin xyz="0.01 0 0"/></joint>' for i in range(1, links)]
    if loop:  # two more links welded to each other both ways, each with one parent
        parts += [f'<link name="x">{inertial}</link><link name="y">{inertial}</link>',
                  '<joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>',
                  '<joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint>']
    return f'<robot name="deep">{"".join(parts)}</robot>'


def test_a_urdf_of_a_1500_link_fixed_chain_loads_as_mujoco_compiles_it(tmp_path, capsys):
    path = tmp_path / "deep.urdf"
    path.write_text(_chain_urdf(1500))
    robot = load_robot(path)
    assert [link.mass for link in robot.links] == [pytest.approx(1500 * 0.1, rel=1e-12)]  # every link fused on j0
    q = np.array([[0.4]])
    masses, _ = mujoco_reference(robot, q, 0 * q, 0 * q)
    assert robot.dynamics.M(q[0]) == pytest.approx(masses[0], rel=1e-9)
    assert main(["info", str(path)]) == 0
    assert "robot 'deep': 1 joints" in capsys.readouterr().out


def test_a_loop_of_fixed_urdf_joints_is_refused_by_name(tmp_path, capsys):
    path = tmp_path / "loop.urdf"
    path.write_text(_chain_urdf(1500, loop=True))
    with pytest.raises(ModelError, match="is its own ancestor: the joints form a loop"):
        load_robot(path)
