"""Standard output a program can trust: loud failures and a private fd 1."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from gp.run.runner import execute, new_run
from primitives.streams import write_stdout
from tests.gp.fakes import CountingEvaluator, small_params

PRIVATE = textwrap.dedent(
    """\
    import os
    from primitives.streams import private_stdout
    answers = private_stdout()
    print("a print")
    os.write(1, b"a raw write to fd 1\\n")
    answers.write("the answer\\n")
    """
)


def test_only_the_private_stream_reaches_standard_output():
    done = subprocess.run([sys.executable, "-c", PRIVATE], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "the answer\n"
    assert done.stderr == "a print\na raw write to fd 1\n"


class Broken:
    def write(self, text):
        raise OSError(28, "No space left on device")

    def flush(self):
        pass

    def fileno(self):
        raise OSError(9, "no descriptor")


@pytest.mark.parametrize(
    ("stream", "reason"), [(Broken(), "No space left on device"), (None, "it is closed")]
)
def test_a_failed_write_names_standard_output(monkeypatch, stream, reason):
    monkeypatch.setattr(sys, "stdout", stream)
    with pytest.raises(OSError) as caught:
        write_stdout("text")
    assert (caught.value.filename, caught.value.strerror) == ("standard output", reason)


class ShortWrites:
    """A binary stream that takes at most ``most`` bytes a write (a pipe's short write),
    then, once ``fail_after`` bytes are in, fails as a pipe whose reader has gone."""

    def __init__(self, most, fail_after=None):
        self.most, self.fail_after, self.taken = most, fail_after, bytearray()

    def write(self, data):
        if self.fail_after is not None and len(self.taken) >= self.fail_after:
            raise BrokenPipeError(32, "Broken pipe")
        chunk = bytes(data[: self.most])
        self.taken += chunk
        return len(chunk)

    def flush(self):
        pass


class Text:
    """A text stream on ``binary`` that, as Python's, drops what a short write left."""

    encoding, errors = "utf-8", "strict"

    def __init__(self, binary):
        self.buffer = binary

    def write(self, text):
        self.buffer.write(text.encode())
        return len(text)

    def flush(self):
        pass

    def fileno(self):
        raise OSError(9, "no descriptor")


def test_a_short_write_is_written_on_to_the_end(monkeypatch):
    binary = ShortWrites(most=7)
    monkeypatch.setattr(sys, "stdout", Text(binary))
    write_stdout("ä module of many lines\n" * 50)
    assert binary.taken.decode() == "ä module of many lines\n" * 50


def test_a_reader_gone_after_a_short_write_is_an_error_not_silence(monkeypatch):
    """Python's buffered write to a pipe whose reader goes mid-write returns short and
    says nothing: `convert big.sexpr | head -c 10` exited 0 with the module cut."""
    monkeypatch.setattr(sys, "stdout", Text(ShortWrites(most=65536, fail_after=65536)))
    with pytest.raises(OSError) as caught:
        write_stdout("x" * 900_000)
    assert (caught.value.errno, caught.value.filename) == (32, "standard output")


BIN = Path(sys.executable).parent
EXAMPLE = Path(__file__).parents[2] / "examples" / "appendix-d.sexpr"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    params = small_params()
    run_dir, state = new_run(tmp_path_factory.mktemp("report") / "run", params)
    execute(run_dir, params, state, CountingEvaluator(), show_progress=False)
    return run_dir.path


@pytest.mark.parametrize(
    "command",
    [
        ["gp", "report", "RUN"],
        ["gp", "evolve", "--preset", "quick", "--dry-run"],
        ["simulate", "handcoded", "--time", "0.5", "--trials", "3"],
        ["simulate", "handcoded", "--time", "0.5", "--json"],
        ["simulate", "--describe"],
        ["convert", str(EXAMPLE)],
    ],
)
@pytest.mark.default_cases(1)
def test_a_reader_that_has_gone_ends_a_program_quietly(run_dir, command):
    """`gp report DIR | head`: no `Error: Broken pipe`, as a Unix tool (exit 1, click's)."""
    read, write = os.pipe()
    os.close(read)  # the reader gone before the first line: every write is EPIPE
    try:
        args = [str(BIN / command[0]), *(str(run_dir) if a == "RUN" else a for a in command[1:])]
        done = subprocess.run(args, stdout=write, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write)
    assert (done.returncode, done.stderr) == (1, "")


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_full_disk_is_still_an_error_for_gp(run_dir):
    with open("/dev/full", "w") as full:
        done = subprocess.run([str(BIN / "gp"), "report", str(run_dir)], stdout=full,
                              stderr=subprocess.PIPE, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 1
    assert done.stderr == "Error: standard output: No space left on device\n"
