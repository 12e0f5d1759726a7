"""examples/studies/run_study.py end to end on tiny runs (--smoke): the real gp multirun,
simulate and gp compare, and the generated part of a study's page."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "examples" / "studies" / "run_study.py"


def _study(name: str, root: Path, docs: Path) -> subprocess.CompletedProcess[str]:
    command = [sys.executable, str(SCRIPT), name, "--smoke", "--root", str(root),
               "--docs", str(docs)]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, timeout=600)


@pytest.mark.slow
def test_a_study_writes_its_page_and_keeps_the_text_around_the_generated_part(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    page = docs / "islands.md"
    page.write_text(
        "# islands\n\nhand-written before\n\n<!-- begin generated: run_study.py -->\nold\n"
        "<!-- end generated -->\n\nhand-written after\n"
    )
    done = _study("islands", tmp_path / "runs", docs)
    assert done.returncode == 0, done.stderr[-2000:]
    text = page.read_text()
    assert "hand-written before" in text and "hand-written after" in text and "\nold\n" not in text
    for heading in ("## What was run", "## Each run's best on 3 fresh trials",
                    "## The arms compared, runs as the unit", "## gp compare"):  # fmt: skip
        assert heading in text
    runs = [line for line in text.splitlines() if re.match(r"\| (default|islands) \| \d \|", line)]
    assert len(runs) == 4  # the runs table: two runs an arm (smoke)
    assert "on 3 trials from seed 0" in text  # the smoke's gp compare, as flown
    assert {p.name for p in (docs / "islands").iterdir()} >= {"runs.png", "compare-report.md"}
    again = _study("islands", tmp_path / "runs", docs)  # the arms are reused, not remade
    assert again.returncode == 0 and "(reused)" in again.stderr
    assert page.read_text() == text  # nothing of the machine's timing in the page


def test_a_failing_arm_is_a_message_not_a_traceback(tmp_path):
    root = tmp_path / "runs"
    (root / "default").mkdir(parents=True)
    (root / "default" / "in-the-way").write_text("not a multirun\n")
    done = _study("islands", root, tmp_path / "docs")
    assert done.returncode != 0
    assert "Traceback" not in done.stderr and "gp failed" in done.stderr
