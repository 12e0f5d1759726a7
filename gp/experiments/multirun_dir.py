"""Claiming a multirun directory: one multirun at a time, an existing one kept unless
``--force`` (which replaces only a multirun directory, and only when none of its runs is
being written), reopened as it is with ``--resume``."""

from __future__ import annotations

import shutil
from pathlib import Path

from gp.errors import GPError
from gp.lock import LOCK_NAME, DirectoryLock


def claim(multidir: Path, force: bool = False, resume: bool = False) -> DirectoryLock:
    """The held lock of ``multidir``, made ready for a new multirun (or a resumed one)."""
    if not resume:
        _refuse_to_replace(multidir, force)
    try:
        multidir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise GPError(f"cannot make {multidir}: {exc.strerror}") from None
    lock = DirectoryLock(multidir, "multirun directory")
    lock.acquire()
    if not resume and _occupied(multidir):
        try:
            _refuse_to_replace(multidir, force)
            _refuse_held_runs(multidir)
            _clear(multidir)
        except BaseException:
            lock.release()
            raise
    return lock


def _occupied(path: Path) -> bool:
    if not path.is_dir():
        return path.exists() or path.is_symlink()
    return any(entry.name != LOCK_NAME for entry in path.iterdir())


def _refuse_to_replace(multidir: Path, force: bool) -> None:
    if not _occupied(multidir):
        return
    if not multidir.is_dir():
        raise GPError(f"{multidir} is not a directory: choose another --out")
    if not force:
        raise GPError(
            f"{multidir} already exists: choose another --out, --resume {multidir} to go on "
            "with it, or --force to replace it"
        )
    if multidir.is_symlink() or not (multidir / "multirun.json").is_file():
        raise GPError(f"--force will not remove {multidir}: it is not a multirun directory")


def _refuse_held_runs(multidir: Path) -> None:
    for run in sorted(multidir.glob("run-*")):
        holder = DirectoryLock(run, "run").holder() if run.is_dir() else None
        if holder is not None:
            raise GPError(f"--force will not remove {run}: process {holder} is writing it")


def _clear(multidir: Path) -> None:
    for entry in multidir.iterdir():
        if entry.name == LOCK_NAME:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)
        else:
            entry.unlink()
