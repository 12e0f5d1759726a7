"""The numba cache guard drops a folder's cached kernels when any of its sources change,
in the folder numba itself caches them in."""

import numba.core.config

from primitives.numba_cache import STAMP, cache_folder, refresh


def test_a_changed_source_drops_the_cached_kernels_once(tmp_path):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("X = 1\n")
    b.write_text("Y = 2\n")
    cache = tmp_path / "__pycache__"
    assert refresh(cache, [a, b])  # no stamp yet: start clean
    (cache / "a.f-1.py311.nbi").write_text("index")
    (cache / "a.f-1.py311.1.nbc").write_text("code")
    (cache / "a.cpython-311.pyc").write_text("bytecode")
    assert not refresh(cache, [a, b])  # nothing changed: the cache stays
    assert len(list(cache.glob("*.nb?"))) == 2
    b.write_text("Y = 3\n")  # only the file the kernel calls into changed
    assert refresh(cache, [a, b])
    assert sorted(p.name for p in cache.iterdir()) == sorted([STAMP, "a.cpython-311.pyc"])


def test_an_unwritable_folder_is_left_alone(tmp_path):
    source = tmp_path / "a.py"
    source.write_text("X = 1\n")
    (tmp_path / "__pycache__").write_text("a file where the folder should be")
    assert refresh(tmp_path / "__pycache__", [source]) is False
    assert refresh(None, [source]) is False  # no folder numba could write


def test_the_cache_is_where_numba_keeps_it(tmp_path, monkeypatch):
    module = tmp_path / "kernels" / "step.py"
    module.parent.mkdir()
    module.write_text("X = 1\n")
    assert cache_folder(module) == module.parent / "__pycache__"  # numba's default
    monkeypatch.setattr(numba.core.config, "CACHE_DIR", str(tmp_path / "elsewhere"))
    chosen = cache_folder(module)  # NUMBA_CACHE_DIR: a folder of its own in there
    assert chosen is not None and chosen.parent == tmp_path / "elsewhere"
    assert chosen.name.startswith("kernels_") and chosen.is_dir()


def test_where_numba_can_write_no_cache_it_is_given_one(tmp_path, monkeypatch):
    # a read-only install and no writable home: numba's cache=True would refuse to compile
    import primitives.numba_cache as numba_cache

    module = tmp_path / "step.py"
    module.write_text("X = 1\n")
    monkeypatch.setattr(numba.core.config, "CACHE_DIR", "")
    # set first, so that monkeypatch restores the environment ensure_a_cache changes below:
    # a delenv of an unset name records nothing, and the worker's later programs inherited
    # the removed folder as their cache, compiling (and saying so) in other tests' time
    monkeypatch.setenv("NUMBA_CACHE_DIR", "")
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    assert numba_cache.ensure_a_cache(module) is None  # numba has __pycache__ here
    monkeypatch.setattr(numba_cache, "cache_folder", lambda module: None)
    made = numba_cache.ensure_a_cache(module)
    assert made is not None and made.is_dir()
    assert str(made) == numba.core.config.CACHE_DIR  # for this process's kernels
    import os

    assert os.environ["NUMBA_CACHE_DIR"] == str(made)  # and the programs it starts
    made.rmdir()
