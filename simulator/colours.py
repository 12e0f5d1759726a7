"""The colour of each vehicle in every picture: one rule for the PNG, the GIF and the live
window (pybullet's GUI), so a team is the same colour wherever it is drawn.

Role k of a swarm of roles (a guard mission's role 0 the raiders, role 1 the guards) draws
its trails in ROLE_TRAILS[k] and its flying vehicles in ROLE_FLYING[k], cycling past the
sixth; a swarm of one program is role 0. Colours are hex strings, which matplotlib, PIL and
:func:`rgba` (pybullet's form) all read.

>>> vehicle_colours(None, 2), vehicle_colours(np.array([0, 1, 1]))
(['#000080', '#000080'], ['#000080', '#006400', '#006400'])
>>> rgba("#006400")
(0.0, 0.39215686274509803, 0.0, 1.0)
"""

from __future__ import annotations

import numpy as np

# navy, darkgreen, darkgoldenrod, darkmagenta, saddlebrown, teal
ROLE_FLYING = ("#000080", "#006400", "#b8860b", "#8b008b", "#8b4513", "#008080")
# steelblue, mediumseagreen, goldenrod, orchid, sienna, cadetblue: lighter than the markers
ROLE_TRAILS = ("#4682b4", "#3cb371", "#daa520", "#da70d6", "#a0522d", "#5f9ea0")


# a guard mission's raiders that left the world (simulator.fitness's fates): darkorange for
# a strike, black for an interception, in the PNG, the GIF and the live window
LEFT_COLOURS = {"struck": "#ff8c00", "intercepted": "#000000"}


def role_colour(palette: tuple[str, ...], role: int) -> str:
    """Role ``role``'s colour of ``palette`` (ROLE_FLYING or ROLE_TRAILS)."""
    return palette[role % len(palette)]


def vehicle_colours(roles: np.ndarray | None, vehicles: int = 0) -> list[str]:
    """Each vehicle's flying colour: by its role (``roles``, one per vehicle), or of a
    swarm of one program (None) role 0's for all ``vehicles``."""
    if roles is None:
        return [ROLE_FLYING[0]] * vehicles
    return [role_colour(ROLE_FLYING, int(k)) for k in roles]


def rgba(colour: str, alpha: float = 1.0) -> tuple[float, float, float, float]:
    """A ``#rrggbb`` colour as pybullet's (r, g, b, a), each in [0, 1]."""
    if len(colour) != 7 or colour[0] != "#":
        raise ValueError(f"rgba: expected a colour #rrggbb, got {colour!r}")
    r, g, b = (int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5))
    return (r, g, b, alpha)
