"""Keep numba's on-disk cache honest for a folder of compiled code.

numba keys a cached kernel on its own file's time stamp only: a change to a function it
calls from another file, or to a module-level constant it reads, goes unnoticed and the
old machine code runs on (numba issue #1833). ``refresh(cache, sources)`` drops the
cached kernels whenever the digest of the given sources changes; call it before
importing the kernels. ``cache_folder(module)`` is where numba keeps them: its own choice
(``NUMBA_CACHE_DIR``, else ``__pycache__`` beside the module, else the user's cache
folder), so that the guard and the question "compiled yet?" look where numba writes.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import types
from pathlib import Path

from primitives.atomic_write import write_atomically

STAMP = "numba-sources.sha256"


def cache_folder(module: Path) -> Path | None:
    """The folder numba caches the kernels of the module file ``module`` in, chosen by
    numba's own locators; None if none can be written (numba then compiles in memory)."""
    from numba.core.caching import FunctionCache

    # a function whose source is ``module``: numba locates a cache by the function's file
    code = compile("def probe():\n    pass\n", str(module), "exec").co_consts[0]
    try:
        return Path(FunctionCache(types.FunctionType(code, {}))._cache_path)
    except (RuntimeError, OSError):
        return None


def ensure_a_cache(module: Path) -> Path | None:
    """Where numba can write no cache for ``module`` (a read-only install and no writable
    home), its ``cache=True`` refuses to compile at all ("no locator available"): give it
    a folder of this process's own, inherited by the programs it starts, so that they
    compile once between them. The folder made, or None if numba had one."""
    if cache_folder(module) is not None:
        return None
    import numba.core.config

    folder = tempfile.mkdtemp(prefix="swarm-gp-numba-")
    os.environ["NUMBA_CACHE_DIR"] = folder
    numba.core.config.CACHE_DIR = folder  # type: ignore[attr-defined]  # read at each locate
    return Path(folder)


def refresh(cache: Path | None, sources: list[Path]) -> bool:
    """Drop the cached kernels in ``cache`` if ``sources`` changed since the last call;
    True if it did."""
    if cache is None:
        return False
    digest = hashlib.sha256()
    for path in sorted(sources):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    stamp = cache / STAMP
    try:
        if stamp.read_text(encoding="ascii") == digest.hexdigest():
            return False
    except OSError:
        pass  # no stamp yet
    try:
        cache.mkdir(parents=True, exist_ok=True)
        for stale in [*cache.glob("*.nbi"), *cache.glob("*.nbc")]:
            stale.unlink(missing_ok=True)
        write_atomically(stamp, digest.hexdigest())
    except OSError:
        return False  # a read-only install: numba compiles in memory
    return True
