"""Vertex fans: how the faces around each vertex hang together.

Around a manifold vertex the faces form one fan (a disk, or a half-disk on the
border), and a fan is always orientable even when the surface is not. Each
corner gets a *side*: +1 if its face, wound as stored, has its normal on the
vertex's reference side, -1 if on the other. Thickening offsets each corner
towards its own side; this is what lets one offset sheet pass smoothly across
an orientation seam.

Computed on the orientation double cover of the corners: node ``2c + k`` is
corner ``c`` on sheet ``k``. Neighbouring corners of a vertex are joined on the
same sheet across a consistently wound edge, and on opposite sheets across a
seam. A fan then shows up as exactly two cover components; more means a
bow-tie vertex.
"""

import numpy as np

from .errors import NonManifoldVertexError
from .graph import components
from .mesh import HalfEdges


def corner_links(he: HalfEdges) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of cover nodes joined across every interior edge, at both of its
    ends."""
    h = np.flatnonzero(he.twin >= 0)
    t = he.twin[h]
    same = he.same_dir[h]
    # The twin face's corner at vert[h]: the twin itself if it runs the same way,
    # else the corner after it. Handling each half-edge's start vertex covers
    # the far end of an opposite pair through the twin; a same-way pair starts
    # at one vertex, so its far end is linked explicitly (next to next).
    s = np.flatnonzero(same)
    c = np.concatenate([h, he.next[h[s]]])
    other = np.concatenate([np.where(same, t, he.next[t]), he.next[t[s]]])
    flip = np.concatenate([same, np.ones(len(s), dtype=bool)]).astype(np.int64)
    a = np.concatenate([2 * c, 2 * c + 1])
    b = np.concatenate([2 * other + flip, 2 * other + 1 - flip])
    return a, b


def corner_sides(he: HalfEdges) -> np.ndarray:
    """Return ``side`` (+1/-1 per corner). Raises ``NonManifoldVertexError``
    for vertices with more than one fan."""
    n = he.n_halfedges
    labels = components(2 * n, *corner_links(he))
    sheet0, sheet1 = labels[0::2], labels[1::2]
    verts = he.vert
    # fans per vertex = distinct cover components among its corners / 2
    keys = np.concatenate([verts * np.int64(2 * n) + sheet0, verts * np.int64(2 * n) + sheet1])
    uniq = np.unique(keys)
    count = np.bincount(uniq // (2 * n), minlength=he.n_vertices)
    bad = np.flatnonzero(count > 2)
    if bad.size:
        raise NonManifoldVertexError(bad)
    ref = np.full(he.n_vertices, np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(ref, verts, sheet0)
    return np.where(sheet0 == ref[verts], 1, -1).astype(np.int8)
