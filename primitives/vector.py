"""The vector functions of the primitive set, vectorised over (n, 3) arrays.

Every function acts row by row, so one call serves a whole swarm. vAdd and vSub are one
numpy call each; vMult, vDiv, vCross and normalize are compiled row loops
(:mod:`primitives.compiled`) that give bit for bit the values of the numpy reference
(:mod:`primitives.vector_numpy`), their test oracle. Callers that may feed non-finite
values should wrap the call in ``np.errstate(all="ignore")``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from primitives.vector_numpy import EPS, norm, vAdd, vSub

if TYPE_CHECKING:  # the compiled loops have the reference's signatures
    from primitives.vector_numpy import normalize, vCross, vDiv, vMult
else:
    from primitives.compiled import normalize, vCross, vDiv, vMult

__all__ = ["EPS", "norm", "normalize", "vAdd", "vCross", "vDiv", "vMult", "vSub"]
