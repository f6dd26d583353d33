"""Bridging two ports with a band of faces (no bpy).

The band's corners are port vertices, so every vertex of the band is
anchored: the band follows both features wherever they go. Equal counts give
quads only; different counts are zipped together with triangles where one
side advances alone. ``twist`` shifts where the second loop starts and
``reverse`` walks it the other way round, which is how a half-twisted
(Möbius) connection is made.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class Band:
    #: per band vertex: 0 = first port, 1 = second port; and the place on that port
    side: np.ndarray
    slot: np.ndarray
    faces: list


def arc(length, start=0, count=None):
    """Port slots ``start, start+1, ...`` (wrapping); the whole loop by default."""
    count = length if count is None else count
    return (start + np.arange(count)) % length


def bridge(slots_a, slots_b, *, closed=True, twist=0, reverse=False):
    """Faces joining the port slots ``slots_a`` to ``slots_b`` (arrays of port
    indices in walking order). ``closed`` joins the ends round a whole loop."""
    b = np.asarray(slots_b)
    if reverse:
        b = b[::-1]
    b = np.roll(b, -twist)
    a = np.asarray(slots_a)
    na, nb = len(a), len(b)
    if min(na, nb) < (3 if closed else 2):
        raise ValueError("a bridge needs at least 3 vertices per loop (2 per open arc)")
    side = np.r_[np.zeros(na, np.int64), np.ones(nb, np.int64)]
    slot = np.r_[a, b]
    steps_a, steps_b = (na, nb) if closed else (na - 1, nb - 1)
    faces, i, j = [], 0, 0
    while i < steps_a or j < steps_b:
        ia, jb = i % na, na + j % nb
        ia1, jb1 = (i + 1) % na, na + (j + 1) % nb
        # advance the side whose next vertex comes first along the way round
        ta, tb = (i + 1) / steps_a, (j + 1) / steps_b
        if i < steps_a and j < steps_b and abs(ta - tb) < 1e-9:
            faces.append([ia, ia1, jb1, jb])
            i, j = i + 1, j + 1
        elif j >= steps_b or (i < steps_a and ta < tb):
            faces.append([ia, ia1, jb])
            i += 1
        else:
            faces.append([ia, jb1, jb])
            j += 1
    return Band(side, slot, faces)
