"""Where a single-sided surface's two sheets swap: the orientation seam.

No winding of a single-sided surface is consistent, so a colouring of its
wall's two sheets must swap somewhere. We choose a winding (which faces to
flip) by growing a spanning tree over the faces and winding each face like
the tree neighbour it was reached from; the *seam* is then the edges whose
two faces still run the same way. At every interior vertex an even number of
seam edges meet (a vertex's fan is orientable), so the seam is a set of
closed curves and of paths ending on the border; it is empty exactly on
two-sided surfaces.

The tree is a maximum spanning tree for the faces' distance from the
``prefer`` faces, so the tree closes (and the seam lies) as near them as the
topology allows: wherever the surface without the ``prefer`` faces is
orientable, the seam runs along them (section 10 of the paper: hide the
non-orientable part where it is least seen).
"""

import heapq

import numpy as np

from .mesh import HalfEdges, PolyMesh
from .topology import face_components

#: edge keys of ``winding``: edges between two preferred faces are taken
#: into the tree before those leaving them, so the seam runs along one side
#: of a strip of preferred faces rather than zig-zagging across it
_INSIDE, _LEAVING = 0.5, 0.0


def _interior(he: HalfEdges):
    """Canonical half-edges of interior edges, with the faces either side."""
    h = np.flatnonzero(he.twin > np.arange(he.n_halfedges))
    return h, he.face[h], he.face[he.twin[h]]


def face_distance(he: HalfEdges, prefer: np.ndarray) -> np.ndarray:
    """Steps across edges from each face to the nearest ``prefer`` face (a
    face mask); faces of components without one get a large value."""
    _, f, g = _interior(he)
    far = np.iinfo(np.int64).max // 4
    dist = np.where(prefer, 0, far).astype(np.int64)
    frontier = prefer.copy()
    step = 0
    while frontier.any():
        step += 1
        reach = np.zeros(he.n_faces, dtype=bool)
        reach[g[frontier[f]]] = True
        reach[f[frontier[g]]] = True
        frontier = reach & (dist == far)
        dist[frontier] = step
    return dist


def winding(he: HalfEdges, prefer: np.ndarray | None = None) -> np.ndarray:
    """Per face: whether to flip it, so that the seam (``seam_halfedges``)
    passes near the ``prefer`` faces (a face mask; None for no preference).
    Each component's lowest-numbered face keeps its winding, so on two-sided
    components this is ``topology.orientation_flips``."""
    h, f, g = _interior(he)
    prefer = np.zeros(he.n_faces, dtype=bool) if prefer is None else np.asarray(prefer, bool)
    dist = face_distance(he, prefer)
    key = np.minimum(dist[f], dist[g]).astype(np.float64)
    key[prefer[f] & prefer[g]] = _INSIDE
    key[prefer[f] != prefer[g]] = _LEAVING
    flip_across = he.same_dir[h]
    # adjacency as CSR: each interior edge from both of its faces
    src = np.concatenate([f, g])
    order = np.argsort(src, kind="stable")
    nbr = np.concatenate([g, f])[order].tolist()
    ekey = np.concatenate([key, key])[order].tolist()
    eflip = np.concatenate([flip_across, flip_across])[order].tolist()
    start = np.searchsorted(src[order], np.arange(he.n_faces + 1)).tolist()
    flips = np.zeros(he.n_faces, dtype=bool)
    seen = np.zeros(he.n_faces, dtype=bool)
    flip_list, seen_list = flips.tolist(), seen.tolist()
    # Prim's algorithm from each component's face farthest from ``prefer``
    roots = np.lexsort((np.arange(he.n_faces), -dist))
    for root in roots.tolist():
        if seen_list[root]:
            continue
        seen_list[root] = True
        heap = []
        face = root
        while True:
            for j in range(start[face], start[face + 1]):
                other = nbr[j]
                if not seen_list[other]:
                    heapq.heappush(heap, (-ekey[j], j, face, other))
            while heap and seen_list[heap[0][3]]:
                heapq.heappop(heap)
            if not heap:
                break
            _, j, parent, face = heapq.heappop(heap)
            seen_list[face] = True
            # a neighbour across an edge both run the same way is wound the other way
            flip_list[face] = flip_list[parent] != eflip[j]
    flips = np.array(flip_list, dtype=bool)
    comp, _ = face_components(he)
    _, lowest = np.unique(comp, return_index=True)
    return flips ^ flips[lowest][comp]


def seam_halfedges(he: HalfEdges, flips: np.ndarray) -> np.ndarray:
    """Canonical half-edges of the seam: interior edges whose two faces run
    the same way once ``flips`` are applied."""
    h, f, g = _interior(he)
    return h[he.same_dir[h] ^ flips[f] ^ flips[g]]


def seam_edges(he: HalfEdges, flips: np.ndarray) -> np.ndarray:
    """Vertex pairs (k, 2) of the seam's edges."""
    h = seam_halfedges(he, flips)
    return np.stack([he.vert[h], he.vert[he.next[h]]], axis=1)


def chains(edges: np.ndarray) -> list[np.ndarray]:
    """Edges (k, 2) as vertex paths, each as long as can be: a closed curve
    repeats its first vertex at the end; where curves cross (four edges at a
    vertex) a path goes straight on through any pair."""
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    at = {}
    for i, (a, b) in enumerate(edges.tolist()):
        at.setdefault(a, []).append(i)
        at.setdefault(b, []).append(i)
    used = [False] * len(edges)
    ends = edges.tolist()

    def walk(v, path):
        while True:
            nxt = next((i for i in at[v] if not used[i]), None)
            if nxt is None:
                return path
            used[nxt] = True
            a, b = ends[nxt]
            v = b if a == v else a
            path.append(v)

    paths = []
    # paths with an end (odd degree: on the border) first, then closed curves
    starts = sorted(at, key=lambda v: (len(at[v]) % 2 == 0, v))
    for v in starts:
        while any(not used[i] for i in at[v]):
            paths.append(np.array(walk(v, [v]), dtype=np.int64))
    return paths


def solid_seam_edges(mesh: PolyMesh, sheet: np.ndarray) -> np.ndarray:
    """Vertex pairs (k, 2) of a solid's edges where faces of the two sheets
    meet (``sheet`` per face as ``labels.sheet_labels``: 1 or 2, 0 on rims)."""
    corners = mesh.corner_verts
    nxt = corners[mesh.next_corner()]
    lo, hi = np.minimum(corners, nxt), np.maximum(corners, nxt)
    key = lo * np.int64(mesh.n_vertices) + hi
    order = np.argsort(key, kind="stable")
    face_sheet = sheet[mesh.corner_faces][order]
    k = key[order]
    # a closed solid: each edge has exactly two corners, adjacent once sorted
    first, second = face_sheet[0::2], face_sheet[1::2]
    keep = (first != second) & (first > 0) & (second > 0) & (k[0::2] == k[1::2])
    pairs = k[0::2][keep]
    return np.stack([pairs // mesh.n_vertices, pairs % mesh.n_vertices], axis=1)

