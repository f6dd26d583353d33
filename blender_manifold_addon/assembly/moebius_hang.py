"""Hanging a wall from a Möbius rim (section 7; no bpy): the rows of faces
from a ring of the wall up to half of the rim's one edge loop.

A Möbius rim has one edge loop that runs round the ribbon twice (see
``attached_half``): the wall hangs from half of it, and where the two halves
meet the ribbon crosses over a notch in the wall's top row as a bridge, free
on both edges. The wall's columns there are Hermite curves that leave the
ribbon along its own surface, so the ribbon flows into the wall without a
crease (a crease would fold when thickened).
"""

from dataclasses import dataclass

import numpy as np


def matching_slots(points, loop):
    """The slot of ``loop`` to join to each of ``points`` (two loops of the
    same length): the cyclic shift and direction that keep them closest."""
    n = len(loop)
    best = None
    for order in (np.arange(n), -np.arange(n)):
        for shift in range(n):
            slots = (order + shift) % n
            cost = np.linalg.norm(points - loop[slots], axis=1).sum()
            if best is None or cost < best[0]:
                best = cost, slots
    return best[1]


def hermite(start, start_dir, end, end_dir, at):
    """Points of the cubic Hermite curves from ``start`` (rows of points,
    leaving along ``start_dir``) to ``end`` (arriving along ``end_dir``) at
    the parameters ``at``: an array (len(at), n, 3)."""
    s = np.asarray(at, dtype=np.float64)[:, None, None]
    return ((2 * s ** 3 - 3 * s ** 2 + 1) * start + (s ** 3 - 2 * s ** 2 + s) * start_dir
            + (-2 * s ** 3 + 3 * s ** 2) * end + (s ** 3 - s ** 2) * end_dir)


def attached_half(edge, bridge):
    """The half of a Möbius rim's edge loop that a wall from below hangs from.

    The edge port (``edge``, its 2n positions in port order) walks edge v0
    (slots 0..n-1, u = slot/n) and then edge v1 (slots n..2n-1). With the rim
    turned 90° about x its ribbon lies flat across at u = 1/2 and stands
    upright at u = 0, turning half a turn over the loop. A wall from below
    takes v0 from u = 1/2 + bridge/n round to v1 at u = 1/2 − bridge/n: there
    the ribbon curls inwards from v0, stands up from the wall, and flares
    outwards from v1, never folding back onto the wall. Between those ends
    (2·bridge segments) the ribbon is a bridge, free on both edges.

    Returns the slots, their positions and the directions in which a wall
    arriving from below continues into the ribbon (across it, from the
    attached edge to the free one)."""
    n = len(edge) // 2
    slots = (n // 2 + bridge + np.arange(n + 1 - 2 * bridge)) % (2 * n)
    across = edge[(slots + n) % (2 * n)] - edge[slots]
    return slots, edge[slots], across / np.linalg.norm(across, axis=1)[:, None]


@dataclass
class Hung:
    #: free rings, (rows - 1, n, 3), from the lowest up
    rings: np.ndarray
    #: the rim's edge slots the wall is attached to
    slots: np.ndarray
    #: faces over [the lower ring (n), the free rings row by row, the attached slots]
    faces: list


def hang(below, edge, bridge, rows, notch_depth, up=(0.0, 0.0, 1.0)):
    """Rows of free vertices from the ring ``below`` (positions of a wall ring
    heading ``up``) to a Möbius rim whose edge port is at ``edge``, and their
    faces. The ring's columns beyond the rim's attached half run up to the
    bridge's midline and stop ``notch_depth`` below it: the notch."""
    up = np.asarray(up, dtype=np.float64)
    up = up / np.linalg.norm(up)
    slots, arc, across = attached_half(edge, bridge)
    if len(below) <= len(arc):
        raise ValueError(f"a wall ring of {len(below)} vertices cannot hang from a Möbius rim "
                         f"whose attached half has {len(arc)}: give the rim fewer segments")
    notch = (np.arange(len(below) - len(arc)) + 1.0) / (len(below) - len(arc) + 1)
    top = np.vstack([arc, np.outer(1 - notch, arc[-1]) + np.outer(notch, arc[0])])
    order = matching_slots(below, top)
    top, arrive = top[order], np.vstack([across, np.tile(up, (len(notch), 1))])[order]
    reach = np.linalg.norm(top - below, axis=1)[:, None]
    ring = hermite(below, reach * up, top, reach * arrive, np.arange(1, rows) / rows)
    in_notch = order >= len(arc)
    ring[-1, in_notch] -= np.outer(notch_depth * np.sin(np.pi * notch[order[in_notch] - len(arc)]),
                                   up)
    n = len(below)
    index = [np.arange(n)] + [n * (r + 1) + np.arange(n) for r in range(rows - 1)]
    faces = [[int(a[j]), int(a[(j + 1) % n]), int(b[(j + 1) % n]), int(b[j])]
             for a, b in zip(index, index[1:]) for j in range(n)]
    last, attached = index[-1], n * rows + np.arange(len(arc))
    for j in range(n):
        k = (j + 1) % n
        if not (in_notch[j] or in_notch[k]) and abs(order[j] - order[k]) == 1:
            faces.append([int(last[j]), int(last[k]), int(attached[order[k]]),
                          int(attached[order[j]])])
    return Hung(ring, slots, faces)
