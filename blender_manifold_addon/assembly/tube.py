"""A curved tube between two port loops (no bpy): the connecting piece for
stubs that do not face each other, where a straight band would kink.

The tube's centre line is the cubic (Hermite) curve that leaves the first
loop along its outward direction and enters the second against its own,
with end tangents of the length that makes it a circular arc when the two
directions allow one. Each row of the tube is the first loop's shape
carried along the curve without turning about it (a rotation-minimising
frame), blended into the second loop's shape carried back from the other
end, with the loops' remaining twist spread evenly; the second loop is
walked from the slot, and in the direction, that matches the first best, so
the tube does not wring itself.
"""

from dataclasses import dataclass

import numpy as np

#: samples of the centre line, for its length and frames
SAMPLES = 64


@dataclass
class Tube:
    #: slots of the second loop, in the order matched to the first loop's
    order: np.ndarray
    #: free vertices, row by row (rows - 1 rows of n)
    inner: np.ndarray
    #: quads over [first loop (n), second loop in ``order`` (n), inner rows]
    faces: list


def _unit(v):
    return v / np.linalg.norm(v)


def _rotate(v, axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    return v * c + np.cross(axis, v) * s + np.outer(v @ axis, axis) * (1 - c)


def _turn(v, t1, t2):
    """Rows of ``v`` turned by the smallest rotation taking unit t1 to t2."""
    axis = np.cross(t1, t2)
    sin = np.linalg.norm(axis)
    return v if sin < 1e-12 else _rotate(v, axis / sin, np.arctan2(sin, t1 @ t2))


def _carried(offsets, tangents):
    """``offsets`` carried along the tangents without turning about them."""
    out = [offsets]
    for t1, t2 in zip(tangents[:-1], tangents[1:]):
        out.append(_turn(out[-1], t1, t2))
    return out


def reach(out_a, out_b, chord):
    """Hermite tangent length for a circular arc from direction ``out_a`` to
    ``-out_b`` over a chord: 2 tan(θ/4) / sin(θ/2) times the chord (θ the
    turn; a straight line's is the chord itself)."""
    turning = float(np.arccos(np.clip(out_a @ -out_b, -1.0, 1.0)))
    if turning < 1e-6:
        return chord
    return 2 * np.tan(turning / 4) / np.sin(turning / 2) * chord


def centre_line(ca, out_a, cb, out_b, samples=SAMPLES):
    """Points of the tube's centre line from ``ca`` to ``cb``."""
    pull = reach(out_a, out_b, np.linalg.norm(cb - ca))
    t = np.linspace(0.0, 1.0, samples)[:, None]
    h00, h10 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t
    h01, h11 = -2 * t**3 + 3 * t**2, t**3 - t**2
    return h00 * ca + h10 * pull * out_a + h01 * cb - h11 * pull * out_b


def tube(loop_a, out_a, loop_b, out_b, rows=None, row_length=1.0):
    """The tube from ``loop_a`` (n points, leaving along unit ``out_a``) to
    ``loop_b`` (n points, entered against unit ``out_b``). ``rows`` defaults
    to the curve's length over ``row_length`` times the loops' mean edge, so
    the quads come out about that long for their width."""
    n = len(loop_a)
    if len(loop_b) != n or n < 3:
        raise ValueError(f"a tube needs two loops of the same length (3 or more), got {n} "
                         f"and {len(loop_b)}")
    ca, cb = loop_a.mean(axis=0), loop_b.mean(axis=0)
    curve = centre_line(ca, out_a, cb, out_b)
    d = np.gradient(curve, axis=0)
    tangents = d / np.linalg.norm(d, axis=1)[:, None]
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))]
    if rows is None:
        edge = np.mean([np.linalg.norm(loop - np.roll(loop, 1, axis=0), axis=1).mean()
                        for loop in (loop_a, loop_b)])
        rows = max(2, round(arc[-1] / (row_length * edge)))
    from_a = _carried(loop_a - ca, tangents)
    offsets_b = loop_b - cb
    orders = [np.roll(idx, -k) for idx in (np.arange(n), np.arange(n)[::-1]) for k in range(n)]
    order = min(orders, key=lambda o: np.sum((from_a[-1] - offsets_b[o]) ** 2))
    from_b = _carried(offsets_b[order], tangents[::-1])[::-1]
    spin = np.arctan2(np.cross(from_a[-1], offsets_b[order]) @ tangents[-1],
                      np.einsum("ij,ij->i", from_a[-1], offsets_b[order]))
    spin = float(np.angle(np.exp(1j * spin).mean()))
    inner = []
    for r in range(1, rows):
        w = r / rows
        k = int(np.searchsorted(arc, w * arc[-1]))
        inner.append(curve[k] + (1 - w) * _rotate(from_a[k], tangents[k], w * spin)
                     + w * _rotate(from_b[k], tangents[k], (w - 1) * spin))
    grid = [np.arange(n)] + [2 * n + r * n + np.arange(n) for r in range(rows - 1)] \
        + [n + np.arange(n)]
    faces = [[int(lo[i]), int(lo[(i + 1) % n]), int(hi[(i + 1) % n]), int(hi[i])]
             for lo, hi in zip(grid[:-1], grid[1:]) for i in range(n)]
    return Tube(order, np.array(inner).reshape(-1, 3), faces)


def loop_normal(points):
    """Unit normal of a closed loop (Newell's method)."""
    return _unit(np.cross(points, np.roll(points, -1, axis=0)).sum(axis=0))


def outward(loop, middle):
    """The loop's normal, turned to point away from ``middle`` (the feature's
    middle: a stub's open end faces away from the disk it grows from)."""
    normal = loop_normal(loop)
    return normal if normal @ (loop.mean(axis=0) - middle) >= 0 else -normal
