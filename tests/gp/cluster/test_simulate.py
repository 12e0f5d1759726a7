"""gp compare on a real local Dask cluster: byte-identical to the local servers' report."""

from pathlib import Path

import pytest

from tests.gp.experiments.test_compare import gp_compare

BASELINE = Path(__file__).parents[3] / "simulator" / "maps" / "baseline.toml"


def report_files(out):
    """Every file of a comparison but timing.json (wall time), by its path in ``out``."""
    files = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    return {name: data for name, data in files.items() if name.name != "timing.json"}


@pytest.mark.slow  # two comparisons and a local cluster, about 15 s
def test_a_comparison_on_a_local_cluster_is_the_local_one(tmp_path):
    arena = tmp_path / "arena.toml"  # a map file: it goes to the workers as text
    arena.write_text(BASELINE.read_text().replace('name = "baseline"', 'name = "arena"'))
    configs = ["--config", f"{arena}:6:15"]
    gp_compare(tmp_path / "local", "--workers", "2", *configs)
    done = gp_compare(tmp_path / "cluster", "--cluster", "local:2", *configs)
    assert "dask cluster tcp://127.0.0.1:" in done.stderr
    local, cluster = report_files(tmp_path / "local"), report_files(tmp_path / "cluster")
    assert len(local) >= 6 and cluster == local
