"""gp compare of run directories: each flies its champion when it has one, and says so."""

import shutil
from pathlib import Path

from click.testing import CliRunner

from gp.cli import main

APPENDIX_D = Path(__file__).parents[3] / "examples" / "appendix-d.sexpr"


def make_run(path: Path, champion: bool) -> None:
    path.mkdir()
    (path / "params.toml").write_text("")
    (path / "best.sexpr").write_text("getTargetPosition\n")
    if champion:
        shutil.copy(APPENDIX_D, path / "champion.sexpr")


def test_run_directories_fly_their_champion_else_their_best_and_say_which(tmp_path, monkeypatch):
    make_run(tmp_path / "new", champion=True)
    make_run(tmp_path / "old", champion=False)
    monkeypatch.chdir(tmp_path)
    args = ["compare", "new", "old", "new/best.sexpr", "--label", "new", "--label", "old"]
    args += ["--label", "new-best", "--config", "baseline:3:2", "--trials", "2"]
    result = CliRunner().invoke(main, [*args, "--workers", "1", "--out", "out"])
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines()[:3] == [
        "new flies the champion of the run new (its best of run: give new/best.sexpr)",
        "old flies the best of run of the run old",
        "new-best flies the best of run of the run new",
    ]
    report = (tmp_path / "out" / "report.md").read_text()
    assert "| new | `new` (champion) | default (2.0) |" in report
    assert "| old | `old` (best of run) | default (2.0) |" in report
    assert "| new-best | `new/best.sexpr` (best of run) | default (2.0) |" in report
    flown = {c: (tmp_path / "out" / "controllers" / f"{c}.py").read_text() for c in ("new", "old")}
    assert "vAdd" in flown["new"] and "vAdd" not in flown["old"]  # appendix D's, and not
