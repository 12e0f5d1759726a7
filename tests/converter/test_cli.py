"""The `convert` command, through click's runner and as the installed program."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from converter import convert_text
from converter.cli import main

GOLDEN = Path(__file__).parent / "golden"
CONVERT = Path(sys.executable).parent / "convert"  # the console script of this environment


def run(*args: str, stdin: str | None = None):
    return CliRunner().invoke(main, list(args), input=stdin)


@pytest.mark.parametrize(
    ("text", "body_line"),
    [
        ("unitVector", "return np.array(s.unitVector, dtype=float)"),
        ("(vAdd unitVector\n  doubleVector)", "tVar0 = vAdd(s.unitVector, s.doubleVector)"),
        ("((normalize (myCurVelocity)))", "tVar0 = normalize(s.myCurVelocity)"),
        ("Evaluated: F\nTree 0:\n (vSub\n  unitVector unitVector)\n", "tVar0 = vSub("),
    ],
)
def test_good_input_from_stdin_gives_a_module_on_stdout(text, body_line):
    result = run("-", stdin=text)
    assert result.exit_code == 0, result.output
    assert "def control(s):" in result.stdout
    assert body_line in result.stdout


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "Error: <stdin>:1:1: expected '(' or a terminal name, got end of input"),
        ("(vAdd unitVector", "Error: <stdin>:1:17: expected '(' or a terminal name, got end"),
        ("(vAdd unitVector doubleVector", "Error: <stdin>:1:30: expected ')', got end of input"),
        ("(vAdd unitVector unitVector))", "Error: <stdin>:1:29: expected end of input, got ')'"),
        ("(vAdd __import__ os)", "Error: <stdin>:1:7: expected '(' or a terminal name, got '__"),
        ("(os.system x)", "Error: <stdin>:1:2: expected '(', a function name or a terminal"),
        ("(normalize unitVector\n unitVector)", "Error: <stdin>:2:2: normalize takes 1 argument"),
    ],
)
def test_bad_input_is_refused_with_exit_1_and_a_pointed_message(text, message):
    result = run("-", stdin=text)
    assert result.exit_code == 1
    assert result.stdout == ""
    first, _row, caret = result.stderr.splitlines()
    assert first.startswith(message)
    assert caret.strip() == "^"
    assert "Traceback" not in result.stderr


def test_input_from_a_file_names_the_file_in_errors(tmp_path):
    (tmp_path / "bad.sexpr").write_text("(vAdd\n  unitVector nope)")
    result = run(str(tmp_path / "bad.sexpr"))
    assert result.exit_code == 1
    assert result.stderr.startswith(f"Error: {tmp_path / 'bad.sexpr'}:2:14: ")


def test_output_file_holds_the_module_and_stdout_stays_empty(tmp_path):
    out = tmp_path / "controller.py"
    result = run(str(GOLDEN / "appendix-d.sexpr"), "-o", str(out))
    assert (result.exit_code, result.stdout) == (0, "")
    assert (GOLDEN / "appendix-d.tvar").read_text().splitlines()[-1] in out.read_text()


def test_a_failed_conversion_leaves_the_output_file_alone(tmp_path):
    out = tmp_path / "controller.py"
    out.write_text("previous")
    assert run("-", "-o", str(out), stdin="(vAdd").exit_code == 1
    assert out.read_text() == "previous"


@pytest.mark.parametrize(
    ("args", "exit_code", "message"),
    [
        (["missing.sexpr"], 1, "Error: cannot read missing.sexpr: No such file or directory"),
        ([], 2, "Missing argument 'INPUT'"),
        (
            ["-", "-o", "/nonexistent-dir/c.py"],
            1,
            "Error: cannot write /nonexistent-dir/c.py: No such file or directory\n",
        ),
        (
            ["-", "-o", "/dev/full"],
            1,
            "Error: cannot write /dev/full: expected a regular file or no file, found a character",
        ),
    ],
)
def test_unusable_paths_are_reported_without_a_traceback(args, exit_code, message):
    result = run(*args, stdin="unitVector")
    assert result.exit_code == exit_code
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_a_byte_order_mark_is_not_part_of_the_program(tmp_path):
    (tmp_path / "bom.sexpr").write_bytes(b"\xef\xbb\xbf(vAdd unitVector unitVector)")
    result = run(str(tmp_path / "bom.sexpr"))
    assert result.exit_code == 0, result.stderr


def test_a_byte_order_mark_on_stdin_is_not_part_of_the_program_either():
    result = run("-", stdin="\ufeff(vAdd unitVector unitVector)")
    assert result.exit_code == 0, result.stderr  # a file's was skipped, stdin's refused


def test_a_huge_unknown_token_is_quoted_clipped():
    word = "x" * 5_000_000
    result = run("-", stdin=f"(vAdd {word} unitVector)")
    assert result.exit_code == 1
    assert "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'… (5,000,000 characters)" in result.stderr
    assert len(result.stderr) < 1_000  # it was echoed whole, twice: 10 MB


def test_undecodable_input_is_refused(tmp_path):
    (tmp_path / "binary.sexpr").write_bytes(b"(vAdd \xff)")
    result = run(str(tmp_path / "binary.sexpr"))
    assert result.exit_code == 1
    assert "expected UTF-8 text, got byte 0xff at offset 6" in result.stderr


def test_the_installed_program_converts_a_file_to_a_file(tmp_path):
    out = tmp_path / "controller.py"
    done = subprocess.run(
        [CONVERT, GOLDEN / "appendix-d.sexpr", "-o", out], capture_output=True, text=True
    )
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")
    assert "def control(s):" in out.read_text()


def test_the_installed_program_reads_stdin_and_fails_with_exit_1():
    good = subprocess.run([CONVERT, "-"], input="(vAdd unitVector unitVector)", **TEXT)
    bad = subprocess.run([CONVERT, "-"], input="(vAdd unitVector)", **TEXT)
    assert good.returncode == 0 and "vAdd(s.unitVector, s.unitVector)" in good.stdout
    assert bad.returncode == 1
    assert bad.stderr.splitlines() == [
        "Error: <stdin>:1:17: vAdd takes 2 arguments, got 1: expected another argument, got ')'",
        "(vAdd unitVector)",
        "                ^",
    ]


TEXT = {"capture_output": True, "text": True, "timeout": 60}


def test_serve_answers_each_request_line_as_the_command_line_would(tmp_path):
    out = tmp_path / "c.py"
    requests = [
        {"args": [str(GOLDEN / "appendix-d.sexpr"), "-o", str(out)]},
        {"args": [str(tmp_path / "missing.sexpr")]},
        {"args": [str(GOLDEN / "appendix-d.sexpr")]},
    ]
    stdin = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run([CONVERT, "--serve"], input=stdin, **TEXT)
    assert done.returncode == 0
    answers = [json.loads(line) for line in done.stdout.splitlines()]
    assert [a["exit"] for a in answers] == [0, 1, 0]
    assert out.read_text() == answers[2]["stdout"]
    assert "cannot read" in answers[1]["stderr"]


@pytest.mark.parametrize(
    ("redirect", "message"),
    [
        (">/dev/full", "Error: cannot write standard output: No space left on device"),
        (">&-", "Error: cannot write standard output: it is closed"),
    ],
)
def test_standard_output_that_cannot_be_written_is_exit_1(redirect, message):
    command = f"{CONVERT} {GOLDEN / 'appendix-d.sexpr'} {redirect}"
    done = subprocess.run(command, shell=True, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert done.stderr.splitlines() == [message]


def test_closed_standard_input_is_refused():
    done = subprocess.run(f"{CONVERT} - <&-", shell=True, capture_output=True, text=True)
    assert done.returncode == 1
    assert done.stderr == "Error: cannot read standard input: it is closed\n"


def test_a_full_disk_keeps_the_old_module_and_names_the_file(tmp_path, monkeypatch):
    out = tmp_path / "c.py"
    out.write_text("# the good module\n")

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("os.fsync", full)
    result = run("-", "-o", str(out), stdin="unitVector")
    assert result.exit_code == 1
    assert result.stderr == f"Error: cannot write {out}: No space left on device\n"
    assert out.read_text() == "# the good module\n"
    assert [p.name for p in tmp_path.iterdir()] == ["c.py"]


def test_version():
    result = run("--version")
    assert result.exit_code == 0 and "version" in result.stdout


APPENDIX_D = (GOLDEN / "appendix-d.sexpr").read_text()
ECJ_FORMS = {  # each with its lines ended in \n
    "ECJ's form": f"Evaluated: T\nFitness: Standardized=12.5 Hits=3\nTree 0:\n{APPENDIX_D}",
    "two trees": f"Tree 0:\n{APPENDIX_D}Tree 1:\n (vAdd unitVector\n   doubleVector)\n",
    "bare": APPENDIX_D,
}


@pytest.mark.parametrize("ending", ["\r\n", "\r"])
@pytest.mark.parametrize("form", list(ECJ_FORMS))
def test_windows_and_old_mac_line_ends_convert_as_unix_ones(form, ending):
    """Standard input keeps a file's \\r\\n (a file read as text has them translated):
    ECJ's `Tree 0:\\r\\n` was refused where the bare s-expression was accepted."""
    unix = ECJ_FORMS[form]
    done = subprocess.run([CONVERT, "-"], input=unix.replace("\n", ending).encode(),
                          capture_output=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr.decode()
    assert done.stdout.decode() == convert_text(unix)  # the golden module, byte for byte
    golden = (GOLDEN / "appendix-d.tvar").read_text().splitlines()
    assert all(line in done.stdout.decode() for line in golden)
