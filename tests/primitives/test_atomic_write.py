"""Atomic writes: modes as an ordinary write gives them, links written through, non-files
refused, and never a temporary file left, whatever fails."""

import errno
import os
import stat
import subprocess
from pathlib import Path

import pytest

from primitives import atomic_write
from primitives.atomic_write import NotARegularFileError, write_atomically


@pytest.fixture
def umask():
    """Set the process umask for one test, then restore it."""
    saved = os.umask(0o022)
    yield lambda mask: os.umask(mask)
    os.umask(saved)


def mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def names(folder):
    return sorted(p.name for p in Path(folder).iterdir())


@pytest.mark.parametrize(("mask", "expected"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_gets_the_mode_the_umask_gives_an_ordinary_file(tmp_path, umask, mask, expected):
    umask(mask)
    write_atomically(tmp_path / "new.txt", "x")
    with open(tmp_path / "ordinary.txt", "w") as out:
        out.write("x")
    assert mode(tmp_path / "new.txt") == expected == mode(tmp_path / "ordinary.txt")


def test_a_replaced_file_keeps_its_mode(tmp_path, umask):
    umask(0o022)
    path = tmp_path / "kept.txt"
    path.write_text("old")
    path.chmod(0o640)
    write_atomically(path, "new")
    assert (path.read_text(), mode(path)) == ("new", 0o640)


@pytest.mark.parametrize("data", ["text é\n", b"\x00\xffbytes"])
def test_text_and_bytes_are_written_and_no_temporary_is_left(tmp_path, data):
    path = tmp_path / "f"
    for _ in range(3):
        write_atomically(path, data)
    expected = data.encode() if isinstance(data, str) else data
    assert path.read_bytes() == expected
    assert names(tmp_path) == ["f"]


@pytest.mark.parametrize("dangling", [False, True])
def test_a_symbolic_link_is_written_through_to_its_target(tmp_path, dangling):
    target = tmp_path / "data" / "real.json"
    target.parent.mkdir()
    if not dangling:
        target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    write_atomically(link, "new")
    assert link.is_symlink() and link.resolve() == target
    assert target.read_text() == "new"
    assert names(target.parent) == ["real.json"]


def non_files(tmp_path):
    folder = tmp_path / "folder"
    folder.mkdir()
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    cases = [(folder, "a directory"), (fifo, "a FIFO")]
    if Path("/dev/full").exists():
        cases.append((Path("/dev/full"), "a character device"))
    return cases


def test_anything_but_a_regular_file_is_refused_with_what_it_is(tmp_path):
    for path, kind in non_files(tmp_path):
        with pytest.raises(NotARegularFileError) as caught:
            write_atomically(path, "x")
        assert caught.value.filename == str(path)
        assert caught.value.strerror == f"expected a regular file or no file, found {kind}"
    assert names(tmp_path) == ["fifo", "folder"]
    assert names(tmp_path / "folder") == []


def test_a_missing_directory_is_an_os_error_naming_the_path_asked_for(tmp_path):
    path = tmp_path / "missing" / "f.txt"
    with pytest.raises(FileNotFoundError) as caught:
        write_atomically(path, "x")
    assert caught.value.filename == str(path)


def fail(*args, **kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("step", ["fsync", "replace"])
def test_a_failure_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, step):
    path = tmp_path / "checkpoint.json"
    path.write_text("old")
    monkeypatch.setattr(atomic_write.os, step, fail)
    with pytest.raises(OSError, match="No space left") as caught:
        write_atomically(path, "new")
    monkeypatch.undo()
    assert caught.value.filename == str(path)
    assert path.read_text() == "old"
    assert names(tmp_path) == ["checkpoint.json"]


def test_an_interruption_leaves_no_temporary(tmp_path, monkeypatch):
    def interrupt(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic_write.os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt):
        write_atomically(tmp_path / "f", "new")
    monkeypatch.undo()
    assert names(tmp_path) == []


def dead_pid():
    """The pid of a process that has ended."""
    done = subprocess.Popen(["true"])
    done.wait()
    return done.pid


def test_a_killed_writers_temporary_is_removed_a_live_ones_and_other_files_kept(tmp_path):
    dead, live = dead_pid(), os.getpid()
    files = {
        f".ind-000025.json.{dead}.0.tmp": False,  # its writer was killed before renaming
        f".evolution.csv.{dead}.3.tmp": False,
        f".ind-000026.json.{live}.0.tmp": True,  # being written now
        ".notes.tmp": True,  # not one of ours
        f"ind-000025.json.{dead}.0.tmp": True,  # not hidden: not one of ours
        "ind-000025.json": True,
    }
    for name in files:
        (tmp_path / name).write_text("x")
    removed = atomic_write.remove_stale_temporaries(tmp_path)
    assert sorted(p.name for p in removed) == sorted(n for n, kept in files.items() if not kept)
    assert names(tmp_path) == sorted(n for n, kept in files.items() if kept)
    assert atomic_write.remove_stale_temporaries(tmp_path / "absent") == []
