"""The best's validation: fresh trials, flown in chunks by the run's servers or at once by a
process, with the same fields either way."""

import pytest

from gp.params import Params
from gp.pool import ServerPool
from gp.validate import _chunks, validate
from simulator.loading import SHIPPED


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


def test_a_chunk_that_fails_is_the_validation_failure(tmp_path):
    broken = tmp_path / "broken.py"
    broken.write_text("def control(s):\n    raise RuntimeError('nope')\n")
    with ServerPool("simulate", workers=2, timeout=60) as pool:
        fields = validate(broken, PARAMS, evaluations=10, simulate=pool.run)
    assert fields["validated_fitness"] is None and "nope" in fields["validation_failure"]
