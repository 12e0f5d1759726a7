"""The pools answer like the command line, and survive programs that hang, die or babble."""

import sys
import textwrap
import threading

import pytest

from gp.evaluation.pool import ServerPool, close_all, make_pool
from gp.evaluation.programs import DIED, ProcessPool
from tests.processes import gone

FAKE = textwrap.dedent(
    """\
    #!{python}
    import os, sys, time
    import click
    from primitives.serve import serve

    @click.command()
    @click.argument("word", required=False)
    @click.option("--serve", "serving", is_flag=True)
    def main(word, serving):
        if serving:
            serve(main, sys.stdin, sys.stdout)
            if "FAKE_SLOW_EXIT" in os.environ:  # note when the input ended, then take 1 s
                with open(os.path.join(os.environ["FAKE_SLOW_EXIT"], str(os.getpid())), "w") as out:
                    out.write(repr(time.time()))
                time.sleep(1.0)
            return
        if word == "hang":
            time.sleep(60)
        if word == "die":
            os._exit(3)
        if word == "fail":
            raise click.ClickException("cannot fail")
        if word == "noise":
            os.write(1, b"pybullet build time: today\\n")
        if word == "rawnoise":  # a C library's printf without a newline
            os.write(1, b"no newline here")
        if word.startswith("spawn:"):  # a grandchild that would outlive a plain kill
            import subprocess
            child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
            with open(word[6:], "w") as out:
                out.write(str(child.pid))
            time.sleep(60)
        click.echo(f"{{word}} {{os.getpid()}}")

    main()
    """
)


@pytest.fixture(scope="module")
def fake(tmp_path_factory):
    path = tmp_path_factory.mktemp("bin") / "fake"
    path.write_text(FAKE.format(python=sys.executable))
    path.chmod(0o755)
    return str(path)


def word_and_pid(answer):
    word, pid = answer.stdout.split()
    return word, int(pid)


@pytest.mark.parametrize("kind", [ServerPool, ProcessPool])
@pytest.mark.parametrize(
    ("args", "exit_code", "text"),
    [(["hello"], 0, "hello"), (["fail"], 1, "cannot fail")],
)
def test_answer_fields_match_the_command_line(fake, kind, args, exit_code, text):
    with kind(fake, workers=1, timeout=20) as pool:
        answer = pool.run(args)
    assert answer.exit == exit_code
    assert answer.ok == (exit_code == 0)
    assert not answer.timed_out
    assert text in answer.stdout + answer.stderr
    assert answer.seconds > 0


def test_a_server_is_reused_between_calls(fake):
    with ServerPool(fake, workers=1, timeout=20) as pool:
        pids = {word_and_pid(pool.run([w]))[1] for w in ("a", "b", "c")}
    assert len(pids) == 1


@pytest.mark.parametrize("kind", [ServerPool, ProcessPool])
@pytest.mark.default_cases(1)
def test_a_hung_call_times_out_and_the_next_call_works(fake, kind):
    with kind(fake, workers=1, timeout=30) as pool:
        hung = pool.run(["hang"], timeout=1.5)
        after = pool.run(["after"])
    assert hung.timed_out and hung.exit == DIED and not hung.ok
    assert "no answer within 1.5 s" in hung.stderr
    assert 1.5 <= hung.seconds < 10
    assert after.ok and word_and_pid(after)[0] == "after"


def test_a_dead_server_is_replaced(fake):
    with ServerPool(fake, workers=1, timeout=20) as pool:
        before = word_and_pid(pool.run(["before"]))[1]
        died = pool.run(["die"])
        after = word_and_pid(pool.run(["after"]))[1]
    assert died.exit == DIED and not died.timed_out and "died" in died.stderr
    assert before != after


def test_noise_on_a_servers_stdout_is_skipped(fake):
    with ServerPool(fake, workers=1, timeout=20) as pool:
        answer = pool.run(["noise"])
    assert answer.ok and word_and_pid(answer)[0] == "noise"


def test_noise_without_a_newline_before_the_answer_does_not_hang_the_pool(fake):
    with ServerPool(fake, workers=1, timeout=20) as pool:
        answer = pool.run(["rawnoise"], timeout=5)
    assert answer.ok and word_and_pid(answer)[0] == "rawnoise" and answer.seconds < 4


def test_calls_from_threads_use_at_most_workers_servers(fake):
    results = []
    with make_pool(fake, workers=2, timeout=20, pipeline="serve") as pool:
        threads = [
            threading.Thread(target=lambda i=i: results.append(pool.run([f"w{i}"])))
            for i in range(6)
        ]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    assert sorted(word_and_pid(a)[0] for a in results) == [f"w{i}" for i in range(6)]
    assert 1 <= len({word_and_pid(a)[1] for a in results}) <= 2


@pytest.mark.parametrize("kind", [ServerPool, ProcessPool])
@pytest.mark.default_cases(1)
def test_a_time_out_kills_what_the_call_started_too(fake, kind, tmp_path):
    pidfile = tmp_path / "grandchild.pid"
    with kind(fake, workers=1, timeout=30) as pool:
        hung = pool.run([f"spawn:{pidfile}"], timeout=2.0)
    assert hung.timed_out
    grandchild = int(pidfile.read_text())
    assert gone(grandchild), f"process {grandchild}, started by the call, outlived its time-out"


def test_close_all_ends_every_server_before_waiting_for_any(fake, tmp_path, monkeypatch):
    """Servers that take 1 s to exit: all are told to end before the first has exited."""
    monkeypatch.setenv("FAKE_SLOW_EXIT", str(tmp_path))
    pools = [ServerPool(fake, workers=2, timeout=20) for _ in range(2)]
    for pool in pools:  # two servers each: two calls at once
        threads = [threading.Thread(target=pool.run, args=([w],)) for w in ("a", "b")]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    servers = sum(len(pool._all) for pool in pools)
    close_all(pools)
    ended = [float(path.read_text()) for path in tmp_path.iterdir() if path.name.isdigit()]
    assert servers >= 3 and len(ended) == servers
    assert max(ended) - min(ended) < 1.0  # one after the other, they would be 1 s apart
