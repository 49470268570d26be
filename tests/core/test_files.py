"""Output files and folders: atomic, with the umask's permissions, no debris, replaced whole, one
command at a time."""

from __future__ import annotations

import os

import pytest

from zonetraj._core.files import atomic_path, output_folder, write_atomically
from zonetraj.cli import main
from zonetraj.errors import InputError


@pytest.fixture
def umask_027():
    old = os.umask(0o027)
    yield
    os.umask(old)


def test_files_and_folders_get_the_umasks_permissions(tmp_path, umask_027):
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "x")
    assert (tmp_path / "out").stat().st_mode & 0o777 == 0o750
    assert (tmp_path / "out" / "a.txt").stat().st_mode & 0o777 == 0o640


def test_leftovers_of_killed_writes_are_removed_by_the_next_write(tmp_path):
    (tmp_path / ".a.txt.dead.tmp").write_text("half")
    (tmp_path / ".out.dead.tmp").mkdir()
    write_atomically(tmp_path / "a.txt", "x")
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "y")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "out"]


def test_a_rerun_replaces_the_folder_whole_and_a_failed_one_leaves_it_alone(tmp_path):
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "first")
        write_atomically(out / "mode" / "stale.csv", "first")
    with pytest.raises(RuntimeError), output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "broken")
        raise RuntimeError("the run failed")
    assert (tmp_path / "out" / "a.txt").read_text() == "first" and (tmp_path / "out" / "mode" / "stale.csv").exists()
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "second")
    assert sorted(p.name for p in (tmp_path / "out").rglob("*")) == ["a.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_failed_command_leaves_no_folders_it_created(tmp_path):
    with pytest.raises(InputError), output_folder(tmp_path / "a" / "b" / "out", "--out", "x") as _:
        raise InputError("bad")
    assert list(tmp_path.iterdir()) == []


def test_make_model_leaves_nothing_when_the_model_does_not_load(tmp_path, capsys, monkeypatch):
    from zonetraj.cli import make_model

    monkeypatch.setattr(make_model, "rpr3_mjcf", lambda params: "<mujoco><broken")
    assert main(["make-model", "rpr3", "--out", str(tmp_path / "arm.xml")]) == 2
    assert "cannot read model" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_write_under_way_survives_the_clean_up_of_the_next_write_to_the_same_name(tmp_path):
    # Two processes writing one file (two studies' batch.json): the second's clean-up of killed
    # writes' leftovers must spare the first's temporary file (its lock says it is alive).
    target = tmp_path / "a.txt"
    with atomic_path(target) as tmp:
        tmp.write_text("first")
        write_atomically(target, "second")
        assert target.read_text() == "second" and tmp.read_text() == "first"
    assert target.read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_a_second_output_folder_into_one_being_written_is_refused_and_the_lock_goes_with_the_first(tmp_path):
    (tmp_path / ".out.lock").write_text(f"{'9' * 20}\n")  # the lock file a killed command left, unlocked
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:
        write_atomically(out / "a.txt", "first")
        busy = rf"is being written by another zonetraj command \(pid {os.getpid()}\)"
        with pytest.raises(InputError, match=busy), output_folder(tmp_path / "out", "--out", "a.txt"):
            pass
        assert (out / "a.txt").read_text() == "first"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    with output_folder(tmp_path / "out", "--out", "a.txt") as out:  # free again
        write_atomically(out / "a.txt", "second")
    assert (tmp_path / "out" / "a.txt").read_text() == "second"


def test_text_with_a_path_that_is_not_utf8_is_written_as_its_escape(tmp_path):
    path = os.fsdecode(b"p\xff.csv")  # how Python reads that file name: a lone surrogate
    write_atomically(tmp_path / "report.md", f"read from {path}\n")
    assert (tmp_path / "report.md").read_text(encoding="utf-8") == "read from p\\udcff.csv\n"
