"""convert then simulate, as the GP runs them: real programs, real files, real processes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent


def program(name: str) -> str:
    path = BIN / name
    if not path.exists():
        pytest.skip(f"console script {name} not installed in {BIN}")
    return str(path)


def test_convert_then_simulate_appendix_d(tmp_path):
    controller, report = tmp_path / "appendix-d.py", tmp_path / "fitness.json"
    sexpr = ROOT / "examples" / "appendix-d.sexpr"
    subprocess.run([program("convert"), str(sexpr), "-o", str(controller)], check=True)
    args = [program("simulate"), str(controller), "--map", "baseline", "--trials", "2"]
    args += ["--seed", "11", "--time", "5", "--out", str(report)]
    done = subprocess.run(args, capture_output=True, text=True, check=True)
    obj = json.loads(report.read_text())
    assert [t["seed"] for t in obj["trials"]] == [11, 12]
    assert "mean fitness" in done.stdout
    # the converted module flies exactly as the one made by hand from appendix-d.tvar
    by_hand = ROOT / "tests" / "simulator" / "controllers" / "appendix_d.py"
    args[1] = str(by_hand)
    again = subprocess.run([*args[:-2], "--json"], capture_output=True, text=True, check=True)
    assert json.loads(again.stdout)["trials"] == obj["trials"]


def test_simulate_serve_over_a_pipe():
    request = json.dumps({"args": ["handcoded", "--time", "1", "--json"]})
    done = subprocess.run(
        [program("simulate"), "--serve"], input=request + "\n", capture_output=True, text=True
    )
    (line,) = done.stdout.splitlines()
    answer = json.loads(line)
    assert answer["exit"] == 0 and json.loads(answer["stdout"])["trials"][0]["seed"] == 0
