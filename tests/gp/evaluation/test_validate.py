"""The best's validation: fresh trials, flown in chunks by the run's servers or at once by a
process, with the same fields either way."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gp.errors import GPError
from gp.evaluation.pool import ServerPool
from gp.evaluation.programs import Answer, command_name
from gp.evaluation.validate import _chunks, validate
from gp.params import Params
from simulator.loading import SHIPPED
from tests.processes import descendants, gone

TYPED_GP = command_name("gp")  # as the programs print it (.venv/bin/gp, not activated)


@pytest.mark.parametrize(
    ("seed", "count", "parts", "chunks"),
    [
        (10, 100, 2, [(10, 50), (60, 50)]),
        (10, 7, 3, [(10, 3), (13, 2), (15, 2)]),
        (0, 1, 4, [(0, 1)]),  # never more chunks than trials
        (5, 4, 1, [(5, 4)]),
    ],
)
def test_chunks_cover_the_seeds_in_order(seed, count, parts, chunks):
    assert _chunks(seed, count, parts) == chunks


PARAMS = Params(trials=2, validation_trials=6, workers=2, time=4.0, vehicles=6)


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_chunked_on_servers_and_at_once_in_a_process_give_the_same_fields():
    module = SHIPPED["handcoded-unit"]
    alone = validate(module, PARAMS, evaluations=10)
    calls = []
    with ServerPool("simulate", workers=2, timeout=60) as pool:

        def counted(args, timeout):
            calls.append(args)
            return pool.run(args, timeout)

        chunked = validate(module, PARAMS, evaluations=10, simulate=counted)
    assert alone["validated_fitness"] is not None and alone["validated_std"] > 0
    assert chunked == alone and len(calls) == 2


@pytest.mark.slow  # seconds of real programs; CI's slow pass runs it
def test_a_chunk_that_fails_is_the_validation_failure(tmp_path):
    broken = tmp_path / "broken.py"
    broken.write_text("def control(s):\n    raise RuntimeError('nope')\n")
    with ServerPool("simulate", workers=2, timeout=60) as pool:
        fields = validate(broken, PARAMS, evaluations=10, simulate=pool.run)
    assert fields["validated_fitness"] is None and "nope" in fields["validation_failure"]
    assert fields["validation_failure"].startswith(f"trials {fields['validation_seed']} .. ")


def test_a_cluster_that_goes_away_during_the_validation_is_its_failure():
    def lost(args, timeout):
        raise GPError("lost the Dask scheduler at tcp://127.0.0.1:1 (gone)")

    fields = validate(SHIPPED["handcoded"], PARAMS, evaluations=10, simulate=lost)
    assert fields["validated_fitness"] is None
    assert "lost the Dask scheduler" in fields["validation_failure"]


def test_a_failure_names_the_chunk_of_trials():
    def call(args, timeout):  # a simulate that answers NaN for each trial
        trials = [{"fitness": float("nan")}] * int(args[args.index("--trials") + 1])
        return Answer(0, json.dumps({"trials": trials}), "", False, 0.1)

    fields = validate(SHIPPED["handcoded"], PARAMS, evaluations=10, simulate=call)
    seed = fields["validation_seed"]
    assert (
        fields["validation_failure"] == f"trials {seed} .. {seed + 2}: expected 3 finite fitnesses"
    )


GP = str(Path(sys.executable).parent / "gp")


@pytest.mark.slow  # about 10 s: a run, then its validation interrupted
def test_sigterm_during_the_validation_stops_the_run_at_once(tmp_path):
    """The validation's chunks fly for a minute; the interrupted run kills them rather than
    waiting for them (it waited the whole validation out)."""
    run = tmp_path / "run"
    process = subprocess.Popen(
        [GP, "evolve", "--population", "4", "--evaluations", "8", "--trials", "1", "--set",
         "time=160", "--set", "validation_trials=4000", "--workers", "2", "--out", str(run)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while (
            not (run / "evolution.csv").is_file()
            or len((run / "evolution.csv").read_text().splitlines()) < 9
        ):
            assert process.poll() is None and time.monotonic() < deadline, "the run ended early"
            time.sleep(0.05)
        time.sleep(1.5)  # the validation is flying
        servers = descendants(process.pid)
        asked = time.monotonic()
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=120)
        stopped = time.monotonic() - asked
    finally:
        process.kill()
    assert process.returncode == 1 and f"go on with: {TYPED_GP} evolve --resume {run}" in stderr
    assert stopped < 10, f"the run took {stopped:.1f} s to stop"  # its validation: about 60 s
    assert len(servers) >= 2 and all(gone(pid) for pid in servers)
