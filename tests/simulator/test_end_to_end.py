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


PRINTS = str(ROOT / "tests" / "simulator" / "controllers" / "prints.py")
EXITS = str(ROOT / "tests" / "simulator" / "controllers" / "exits.py")


def test_a_controller_that_prints_cannot_corrupt_the_json():
    done = subprocess.run(
        [program("simulate"), PRINTS, "--time", "0.5", "--json"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["controller"] == PRINTS  # one line of JSON, nothing else
    assert "a print at import" in done.stderr and "a raw write to fd 1" in done.stderr


def test_a_controller_that_prints_cannot_corrupt_the_serve_answers():
    request = json.dumps({"args": [PRINTS, "--time", "0.5", "--json"]}) + "\n"
    done = subprocess.run(
        [program("simulate"), "--serve"], input=request * 2, capture_output=True, text=True
    )
    answers = [json.loads(line) for line in done.stdout.splitlines()]
    assert [a["exit"] for a in answers] == [0, 0]
    assert json.loads(answers[1]["stdout"])["controller"] == PRINTS
    assert "a raw write to fd 1 without a newline" in done.stderr


def test_sys_exit_in_a_controller_is_an_error_and_writes_nothing(tmp_path):
    out = tmp_path / "fitness.json"
    args = [program("simulate"), EXITS, "--time", "0.5", "--out", str(out)]
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 1
    assert done.stderr == f"Error: controller {EXITS}: called sys.exit(0); a controller must " \
        "return, not exit\n"  # fmt: skip
    assert not out.exists()


@pytest.mark.parametrize(
    ("redirect", "message"),
    [
        (">/dev/full", "Error: cannot write standard output: No space left on device"),
        (">&-", "Error: cannot write standard output: it is closed"),
    ],
)
def test_standard_output_that_cannot_be_written_is_exit_1(redirect, message):
    command = f"{program('simulate')} handcoded --time 0.5 --json {redirect}"
    done = subprocess.run(command, shell=True, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert done.stderr.splitlines() == [message]


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("hard_exit", "called os._exit(0); a controller must return, not exit"),
        ("hard_exit_on_import", "loading the module called os._exit(0)"),
    ],
)
def test_a_controller_s_os_exit_is_an_error_not_a_silent_end(tmp_path, name, message):
    # a real process (in-process, the old behaviour would end the test run itself): it
    # exited 0 with nothing written
    report = tmp_path / "fitness.json"
    controller = ROOT / "tests" / "simulator" / "controllers" / f"{name}.py"
    args = [program("simulate"), str(controller), "--time", "1", "--out", str(report)]
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 1, done.stderr
    assert done.stderr.startswith("Error: ") and message in done.stderr
    assert not report.exists()


def test_a_server_answers_a_controller_s_os_exit_and_goes_on():
    controller = ROOT / "tests" / "simulator" / "controllers" / "hard_exit.py"
    lines = [
        json.dumps({"args": [str(controller), "--time", "1", "--json"]}),
        json.dumps({"args": ["handcoded", "--time", "1", "--json"]}),
    ]
    done = subprocess.run(
        [program("simulate"), "--serve"], input="\n".join(lines) + "\n",
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    answers = [json.loads(line) for line in done.stdout.splitlines()]
    assert [a["exit"] for a in answers] == [1, 0]
    assert "os._exit(0)" in answers[0]["stderr"]
