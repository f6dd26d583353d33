"""Bridging two ports with a band of faces (no bpy).

The band's corners are port vertices, so every vertex of the band is
anchored: the band follows both features wherever they go. Equal counts give
quads only; different counts are zipped together with triangles where one
side advances alone. ``twist`` shifts where the second loop starts and
``reverse`` walks it the other way round, which is how a half-twisted
(Möbius) connection is made.

With ``rows`` > 1 (equal counts only) the band gets free vertices in between,
placed by ``inner_points``: the cross-section turns about the band's axis
from one loop's shape to the other's, so a half-twisted band does not pinch
through one point as a single row of ruled quads would.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class Band:
    #: per anchored band vertex: 0 = first port, 1 = second port; and its place on that port
    side: np.ndarray
    slot: np.ndarray
    faces: list
    #: free vertices (numbered after the anchored ones), row by row: their
    #: fraction of the way across, and which vertex of each loop they lie between
    inner_t: np.ndarray = None
    inner_pair: np.ndarray = None


def arc(length, start=0, count=None):
    """Port slots ``start, start+1, ...`` (wrapping); the whole loop by default."""
    count = length if count is None else count
    return (start + np.arange(count)) % length


def bridge(slots_a, slots_b, *, closed=True, twist=0, reverse=False, rows=1):
    """Faces joining the port slots ``slots_a`` to ``slots_b`` (arrays of port
    indices in walking order). ``closed`` joins the ends round a whole loop."""
    if rows > 1:
        return _rows_band(slots_a, slots_b, closed, twist, reverse, rows)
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


def _ordered(slots_b, twist, reverse):
    b = np.asarray(slots_b)
    return np.roll(b[::-1] if reverse else b, -twist)


def _rows_band(slots_a, slots_b, closed, twist, reverse, rows):
    a, b = np.asarray(slots_a), _ordered(slots_b, twist, reverse)
    n = len(a)
    if len(b) != n:
        raise ValueError(f"a band of {rows} rows needs loops of equal length, got {n} and "
                         f"{len(b)}")
    # vertex grid: row 0 = loop a, row `rows` = loop b, free rows in between
    grid = np.empty((rows + 1, n), dtype=np.int64)
    grid[0] = np.arange(n)
    grid[rows] = n + np.arange(n)
    grid[1:rows] = 2 * n + np.arange((rows - 1) * n).reshape(rows - 1, n)
    cols = n if closed else n - 1
    faces = [[grid[r, i], grid[r, (i + 1) % n], grid[r + 1, (i + 1) % n], grid[r + 1, i]]
             for r in range(rows) for i in range(cols)]
    t = np.repeat(np.arange(1, rows) / rows, n)
    pair = np.tile(np.arange(n), rows - 1)
    return Band(np.r_[np.zeros(n, np.int64), np.ones(n, np.int64)], np.r_[a, b],
                [list(map(int, f)) for f in faces], t, pair)


def _rotate(v, axis, angle):
    """Rotate rows of ``v`` about the unit ``axis`` by ``angle`` (per row)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return v * c + np.cross(axis, v) * s + axis * (v @ axis)[:, None] * (1 - c)


def inner_points(points_a, points_b, t, pair):
    """Positions of a band's free vertices between matched loop points
    ``points_a[k]`` and ``points_b[k]``: the centre moves straight across while
    each offset from it turns by the loops' mean twist about the axis and
    blends from one loop's shape to the other's."""
    ca, cb = points_a.mean(axis=0), points_b.mean(axis=0)
    axis = cb - ca
    axis = axis / max(np.linalg.norm(axis), 1e-300)
    oa, ob = points_a - ca, points_b - cb
    flat_a = oa - np.outer(oa @ axis, axis)
    flat_b = ob - np.outer(ob @ axis, axis)
    angle = np.arctan2(np.cross(flat_a, flat_b) @ axis, np.einsum("ij,ij->i", flat_a, flat_b))
    # the mean of the angles on the circle, unwrapped near the first one's
    twist = np.angle(np.exp(1j * angle).mean())
    ta = t[:, None]
    turn = np.full(len(t), twist)
    offset = (1 - ta) * _rotate(oa[pair], axis, t * turn) + ta * _rotate(ob[pair], axis,
                                                                          (t - 1) * turn)
    return ca + np.outer(t, cb - ca) + offset
