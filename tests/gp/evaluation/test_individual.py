"""One evaluation through files: every way convert or simulate can fail is a worst fitness."""

import json
import sys
import textwrap
import time
from pathlib import Path

import pytest

from gp.engine.jobs import Job
from gp.evaluation.individual import FileEvaluator, evaluation_args
from gp.params import Params

# A stand-in for both programs: `convert IN -o OUT` copies the file; `simulate CONTROLLER ...
# --out FILE` acts on the word in the controller.
FAKE = textwrap.dedent(
    """\
    #!{python}
    import json, sys, time
    import click
    from primitives.serve import serve

    @click.command(context_settings={{"ignore_unknown_options": True}})
    @click.argument("source", required=False)
    @click.option("-o", "--out")
    @click.option("--serve", "serving", is_flag=True)
    @click.argument("rest", nargs=-1)
    def main(source, out, serving, rest):
        if serving:
            return serve(main, sys.stdin, sys.stdout)
        word = open(source).read().strip()
        if "{role}" == "convert":
            if word == "badtree":
                raise click.ClickException("cannot convert badtree")
            open(out, "w").write(word)
            return
        if word == "hang":
            time.sleep(60)
        if word == "crash":
            raise click.ClickException("the swarm fell over")
        if word != "nofile":
            fitness = float("nan") if word == "nan" else float(len(word))
            report = {{"fitness": fitness, "seconds": 1000.0}}
            if word in ("flown", "badtrials"):  # as the real simulate: each trial's parts
                report["trials"] = [
                    {{"crashes": c, "center_dist": 10.0 * c, "target_dist": 100.0,
                      "targets_reached": 3}} for c in (2, 4)
                ]
                if word == "badtrials":
                    report["trials"][1]["center_dist"] = None
            open(out, "w").write(json.dumps(report))

    main()
    """
)


@pytest.fixture(scope="module")
def programs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bin")
    paths = []
    for role in ("convert", "simulate"):
        path = folder / f"fake-{role}"
        path.write_text(FAKE.format(python=sys.executable, role=role))
        path.chmod(0o755)
        paths.append(str(path))
    return tuple(paths)


@pytest.mark.parametrize("pipeline", ["serve", "process"])
@pytest.mark.parametrize(
    ("word", "fitness", "failure"),
    [
        ("unitVector", 10.0, ""),
        ("badtree", 1e12, "convert failed (exit 1):\nError: cannot convert badtree"),
        ("crash", 1e12, "simulate failed (exit 1):\nError: the swarm fell over"),
        ("nofile", 1e12, "simulate wrote no usable ind-000007.json"),
        ("nan", 1e12, "simulate reported a non-finite fitness nan"),
        ("hang", 1e12, "simulate failed (timed out):\nno answer within 3.5 s"),
    ],
)
@pytest.mark.default_cases(6)
def test_each_outcome(tmp_path, programs, pipeline, word, fitness, failure):
    # a loaded machine may start programs slowly: a fresh convert took 1.5 s on a busy one
    timeout = 3.5 if word == "hang" else 30.0
    params = Params(workers=1, timeout=timeout, pipeline=pipeline)
    evaluator = FileEvaluator(tmp_path, params, programs)
    try:
        result = evaluator.evaluate(Job(7, (word,), 123))
    finally:
        evaluator.close()
    assert result.fitness == fitness
    assert result.failure.startswith(failure)
    assert result.ok == (not failure)
    assert (tmp_path / "ind-000007.sexpr").read_text() == word + "\n"
    if result.ok:  # the simulate call's time, whatever keys the JSON holds
        assert 0 < result.sim_seconds <= result.seconds < 1000.0


@pytest.mark.parametrize(
    ("word", "objectives", "failure"),
    [
        ("flown", (3.0, 30.0, 100.0, 3.0), ""),  # crashes, C, D, targets: the trials' means
        ("unitVector", (), ""),  # a report of a fitness alone: no objectives
        ("badtrials", (), "simulate wrote no usable ind-000007.json"),
    ],
)
def test_the_objectives_are_the_means_of_the_reports_trials(tmp_path, programs, word,
                                                            objectives, failure):  # fmt: skip
    evaluator = FileEvaluator(tmp_path, Params(workers=1, timeout=30.0), programs)
    try:
        result = evaluator.evaluate(Job(7, (word,), 123))
    finally:
        evaluator.close()
    assert result.objectives == objectives
    assert result.failure.startswith(failure)


def test_a_stale_report_from_before_a_resume_is_not_read(tmp_path, programs):
    (tmp_path / "ind-000007.json").write_text('{"fitness": 1.0}')
    evaluator = FileEvaluator(tmp_path, Params(workers=1), programs)
    try:
        result = evaluator.evaluate(Job(7, ("nofile",), 123))
    finally:
        evaluator.close()
    assert not result.ok


def test_the_simulate_command_line_of_an_evaluation():
    params = Params(map="map2", trials=3, vehicles=40, time=80.0)
    args = evaluation_args("ind.py", params, 99, "ind.json")
    assert args == ["ind.py", "--map", "map2", "--trials", "3", "--seed", "99",
                    "--vehicles", "40", "--time", "80.0", "--out", "ind.json"]  # fmt: skip
    assert "--max-speed" not in args  # 0: the simulator's default
    with_speed = evaluation_args("ind.py", params.replace(max_speed=1.0), 99, None)
    assert with_speed[-2:] == ["--max-speed", "1.0"]


def test_simulator_settings_reach_simulate_as_set_options():
    params = Params(simulate_settings="sensor_noise=0.1, noise_scale=relative")
    args = evaluation_args("ind.py", params, 5, None)
    at = [i for i, a in enumerate(args) if a == "--set"]
    assert [args[i + 1] for i in at] == ["sensor_noise=0.1", "noise_scale=relative"]
    assert "--set" not in evaluation_args("ind.py", Params(), 5, None)


def test_an_evaluations_seconds_leave_out_its_waits_for_a_free_server(tmp_path):
    """Two evaluations a worker share its servers: the time one waits for a server is not
    its own (sim_seconds is the call's, seconds the whole evaluation's, both without it)."""
    from gp.engine.tree import parse
    from gp.evaluation.individual import evaluate_in
    from gp.evaluation.programs import Answer

    def busy_then(seconds, write=None):
        def call(args):
            time.sleep(0.4)  # waiting for a server another evaluation holds
            if write:
                write(args)
            time.sleep(seconds)
            return Answer(0, "", "", False, seconds)

        return call

    def report(args):
        out = args[args.index("--out") + 1]
        Path(out).write_text(json.dumps({"fitness": 3.0}))

    job = Job(7, (parse("(unitVector myCurVelocity)"),), seed=1)
    result = evaluate_in(tmp_path, job, Params(), busy_then(0.05), busy_then(0.1, report))
    assert result.ok and result.fitness == 3.0
    assert result.sim_seconds == 0.1
    assert 0.15 <= result.seconds < 0.5  # the two waits (0.8 s) aside
