"""Keep numba's on-disk cache honest for a folder of compiled code.

numba keys a cached kernel on its own file's time stamp only: a change to a function it
calls from another file, or to a module-level constant it reads, goes unnoticed and the
old machine code runs on (numba issue #1833). ``refresh(folder, sources)`` drops the
folder's cached kernels whenever the digest of the given sources changes; call it before
importing the kernels. A folder that cannot be written is left as it is.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from primitives.atomic_write import write_atomically

STAMP = "numba-sources.sha256"


def refresh(folder: Path, sources: list[Path]) -> bool:
    """Drop ``folder``'s cached kernels if ``sources`` changed since the last call; True if
    it did."""
    digest = hashlib.sha256()
    for path in sorted(sources):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    cache = folder / "__pycache__"
    stamp = cache / STAMP
    try:
        if stamp.read_text(encoding="ascii") == digest.hexdigest():
            return False
    except OSError:
        pass  # no stamp yet
    try:
        cache.mkdir(exist_ok=True)
        for stale in [*cache.glob("*.nbi"), *cache.glob("*.nbc")]:
            stale.unlink(missing_ok=True)
        write_atomically(stamp, digest.hexdigest())
    except OSError:
        return False  # a read-only install: numba compiles in memory
    return True
