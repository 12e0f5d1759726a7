"""The numba cache guard drops a folder's cached kernels when any of its sources change."""

from primitives.numba_cache import STAMP, refresh


def test_a_changed_source_drops_the_cached_kernels_once(tmp_path):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("X = 1\n")
    b.write_text("Y = 2\n")
    cache = tmp_path / "__pycache__"
    assert refresh(tmp_path, [a, b])  # no stamp yet: start clean
    (cache / "a.f-1.py311.nbi").write_text("index")
    (cache / "a.f-1.py311.1.nbc").write_text("code")
    (cache / "a.cpython-311.pyc").write_text("bytecode")
    assert not refresh(tmp_path, [a, b])  # nothing changed: the cache stays
    assert len(list(cache.glob("*.nb?"))) == 2
    b.write_text("Y = 3\n")  # only the file the kernel calls into changed
    assert refresh(tmp_path, [a, b])
    assert sorted(p.name for p in cache.iterdir()) == sorted([STAMP, "a.cpython-311.pyc"])


def test_an_unwritable_folder_is_left_alone(tmp_path):
    source = tmp_path / "a.py"
    source.write_text("X = 1\n")
    (tmp_path / "__pycache__").write_text("a file where the folder should be")
    assert refresh(tmp_path, [source]) is False
