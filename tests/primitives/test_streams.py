"""Standard output a program can trust: loud failures and a private fd 1."""

import subprocess
import sys
import textwrap

import pytest

from primitives.streams import write_stdout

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
