"""Labels a solid's elements carry so the topology can be seen: which sheet
of the wall a face belongs to, which border loop (rim) a point lies on."""

import numpy as np

from .graph import components, relabel
from .mesh import HalfEdges
from .thicken import Solid
from .topology import orientation_flips

#: ``sheet_labels``: a face of the copy wound as stored, of the reversed
#: copy, or of the rim joining them along a border
STORED, REVERSED, RIM = 1, 2, 0


def border_labels(he: HalfEdges) -> np.ndarray:
    """Per vertex: 0 off the border, k on the k-th border loop (loops in the
    order of their smallest vertex)."""
    ev = he.edge_verts[he.edge_border]
    on = np.zeros(he.n_vertices, dtype=bool)
    on[ev.ravel()] = True
    # each border vertex has two border edges, so a loop is a component
    root = components(he.n_vertices, ev[:, 0], ev[:, 1])
    labels = np.zeros(he.n_vertices, dtype=np.int64)
    labels[on] = relabel(root[on])[0] + 1
    return labels


def sheet_labels(solid: Solid, he: HalfEdges, flips: np.ndarray | None = None) -> np.ndarray:
    """Per solid face: ``STORED``, ``REVERSED`` or ``RIM``, with the surface's
    faces flipped by ``flips`` first (default: ``orientation_flips``, which
    winds the two-sided components consistently), so that each sheet of their
    wall is one label. A single-sided component has no consistent winding: its
    labels swap across its seam (edges whose faces run the same way; ``seam``
    chooses a winding whose seam lies where the artist wants it)."""
    flips = orientation_flips(he) if flips is None else flips
    side = solid.sheet * np.where(flips[solid.source_face], -1, 1)
    return np.select([side > 0, side < 0], [STORED, REVERSED], RIM).astype(np.int64)


def solid_border_labels(solid: Solid, he: HalfEdges) -> np.ndarray:
    """Per solid point: the border label of the surface vertex it was offset
    from (points 2v and 2v + 1 come from vertex v)."""
    return border_labels(he)[np.arange(solid.mesh.n_vertices) // 2]


def border_lengths(he: HalfEdges, positions: np.ndarray) -> np.ndarray:
    """Length of each border loop, in the order of ``border_labels``."""
    ev = he.edge_verts[he.edge_border]
    if not len(ev):
        return np.zeros(0)
    step = np.linalg.norm(positions[ev[:, 0]] - positions[ev[:, 1]], axis=1)
    loop = border_labels(he)[ev[:, 0]]
    return np.bincount(loop - 1, weights=step)
