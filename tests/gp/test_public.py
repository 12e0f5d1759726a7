"""The names gp gives to Python programs (gp/__init__.py), and gp/'s shape."""

import importlib
import subprocess
import sys
from pathlib import Path

import pytest

import gp

GP = Path(gp.__file__).parent


@pytest.mark.parametrize("name", sorted(gp.PUBLIC))
def test_each_public_name_is_the_object_of_its_module(name):
    assert getattr(gp, name) is getattr(importlib.import_module(gp.PUBLIC[name]), name)
    assert name in gp.__all__


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'evolve'"):
        gp.evolve  # noqa: B018


def test_importing_one_module_of_gp_does_not_import_the_rest():
    code = "import sys, gp.errors; print(sorted(m for m in sys.modules if m.startswith('gp.')))"
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert loaded.stdout.strip() == "['gp.errors']", loaded.stderr


def test_gp_is_subpackages_with_at_most_eight_modules_at_its_top():
    modules = sorted(p.name for p in GP.glob("*.py"))
    assert len(modules) <= 8, modules
    assert {"engine", "evaluation", "cluster", "run", "plots", "cli", "experiments"} <= {
        p.name for p in GP.iterdir() if (p / "__init__.py").is_file()
    }
