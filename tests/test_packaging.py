"""The package list of pyproject.toml: every folder is declared, so installing prints no
setuptools warnings, and the data the programs read is installed."""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SETUPTOOLS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def folders(top: str) -> set[str]:
    """Every folder under ``top`` that Python can import (a package or a namespace)."""
    found = {top}
    for path in (ROOT / top).rglob("*"):
        if path.is_dir() and path.name != "__pycache__" and not path.name.startswith("."):
            found.add(".".join(path.relative_to(ROOT).parts))
    return found


def test_every_folder_of_the_packages_is_declared():
    declared = set(SETUPTOOLS["packages"])
    roots = {name for name in declared if "." not in name}
    assert set().union(*(folders(root) for root in roots)) == declared


@pytest.mark.parametrize(
    ("package", "pattern"),
    [("simulator.maps", "*.toml"), ("gp.presets", "*.toml"), ("gp.experiments.presets", "*.toml")],
)
def test_data_files_are_package_data(package, pattern):
    assert pattern in SETUPTOOLS["package-data"][package]
    assert list((ROOT / package.replace(".", "/")).glob(pattern))


def test_building_prints_no_setuptools_warnings_and_installs_the_data(tmp_path):
    """setuptools' build_py, as an install runs it (about 180 lines of warnings before)."""
    build = [sys.executable, "-c", "from setuptools import setup; setup()"]
    done = subprocess.run([*build, "build_py", "--build-lib", str(tmp_path)], cwd=ROOT,
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "would be ignored" not in done.stdout + done.stderr
    for data in ("simulator/maps/baseline.toml", "simulator/controllers/handcoded.py",
                 "gp/presets/quick.toml", "gp/experiments/presets/thesis.toml"):  # fmt: skip
        assert (tmp_path / data).is_file(), data
