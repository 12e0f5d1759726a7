"""Claiming an output directory: what a failed or interrupted command left, with and
without --force."""

import pytest

from gp.errors import GPError
from gp.run.outdir import claim

MARKER = ".comparison"
HALF_MADE = (".lock", MARKER, "controllers/")  # a comparison stopped before its report


def _is_old_comparison(directory):
    return (directory / "report.md").exists()


def make(directory, entries):
    directory.mkdir()
    for entry in entries:
        path = directory / entry.rstrip("/")
        path.mkdir() if entry.endswith("/") else path.write_text("x")


@pytest.mark.parametrize(
    ("left", "force", "refused"),
    [
        (None, False, None),  # no directory yet
        ((".lock", MARKER), False, None),  # claimed, then stopped: nothing blocks
        (HALF_MADE, True, None),  # half-made by our own command: --force replaces it
        (HALF_MADE, False, "already exists: choose another --out or --force"),
        (("report.md",), True, None),  # a comparison made before the marker was
        (("mine.txt",), True, "--force will not remove .*: it is not a comparison directory"),
        (("mine.txt",), False, "already exists"),
        ((".lock", "mine.txt"), True, "it is not a comparison directory"),
    ],
)
def test_a_claim_replaces_only_a_directory_of_its_kind(tmp_path, left, force, refused):
    out = tmp_path / "out"
    if left is not None:
        make(out, left)
    before = sorted(p.name for p in out.iterdir()) if out.exists() else None
    if refused:
        with pytest.raises(GPError, match=refused):
            claim(out, "comparison directory", MARKER, _is_old_comparison, force)
        assert sorted(p.name for p in out.iterdir()) == before  # left as it was
        return
    with claim(out, "comparison directory", MARKER, _is_old_comparison, force):
        assert sorted(p.name for p in out.iterdir()) == [MARKER, ".lock"]
        assert (out / MARKER).read_text() == "comparison directory\n"
