"""examples/env/fly_policies.py runs as its docstring says, and its controller's episode is
simulate's trial."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("pettingzoo")

SCRIPT = Path(__file__).resolve().parents[2] / "examples" / "env" / "fly_policies.py"


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_the_example_flies_both_policies_and_matches_simulate():
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--seed", "2"], capture_output=True, text=True, check=True
    )
    random_line, controller_line, simulate_line = done.stdout.strip().splitlines()
    assert random_line.startswith("random policy: return -")
    figures = re.compile(r"fitness ([\d,.]+), (\d+) targets reached, (\d+) crashes")
    assert figures.search(controller_line).groups() == figures.search(simulate_line).groups()
