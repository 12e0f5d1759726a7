"""Names for the types the kernels pass around (for readers and the type checker; numba
infers its own)."""

from __future__ import annotations

import numpy as np

Vec3 = tuple[float, float, float]  # a point or a direction, kept in registers
Simplex = tuple[Vec3, Vec3, Vec3, Vec3, int, Vec3]  # GJK: up to 4 points, their count, the nearest
Array = np.ndarray
