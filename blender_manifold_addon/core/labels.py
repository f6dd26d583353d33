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


def sheet_labels(solid: Solid, he: HalfEdges) -> np.ndarray:
    """Per solid face: ``STORED``, ``REVERSED`` or ``RIM``, with the surface's
    two-sided components wound consistently first, so that each sheet of their
    wall is one label. A single-sided component has no such winding: its labels
    swap across its orientation seams (edges whose faces run the same way)."""
    side = solid.sheet * np.where(orientation_flips(he)[solid.source_face], -1, 1)
    return np.select([side > 0, side < 0], [STORED, REVERSED], RIM).astype(np.int64)


def solid_border_labels(solid: Solid, he: HalfEdges) -> np.ndarray:
    """Per solid point: the border label of the surface vertex it was offset
    from (points 2v and 2v + 1 come from vertex v)."""
    return border_labels(he)[np.arange(solid.mesh.n_vertices) // 2]
