"""Topological classification of a 2-manifold mesh, per connected component:
V, E, F, Euler characteristic, border loops, sidedness and genus
(genus = (2 - χ - b) / s, the paper's equation 1)."""

from dataclasses import dataclass, field

import numpy as np

from .graph import components, relabel
from .mesh import HalfEdges


@dataclass
class Component:
    vertices: int
    edges: int
    faces: int
    borders: int
    sides: int
    #: vertex cycle of each border loop
    border_loops: list[list[int]] = field(default_factory=list)

    @property
    def euler(self) -> int:
        return self.vertices - self.edges + self.faces

    @property
    def genus(self) -> int:
        return (2 - self.euler - self.borders) // self.sides

    def as_dict(self) -> dict[str, int]:
        return {"vertices": self.vertices, "edges": self.edges, "faces": self.faces,
                "euler": self.euler, "borders": self.borders, "sides": self.sides,
                "genus": self.genus}


@dataclass
class Topology:
    components: list[Component]
    #: component index of every face
    face_component: np.ndarray
    #: faces wound against their two-sided component's orientation (see orientation_flips)
    face_flip: np.ndarray

    def summary(self) -> dict:
        """Whole-mesh figures for reports: sums over components, and sides = 1
        as soon as one component is single-sided."""
        cs = self.components
        return {
            "components": len(cs),
            "vertices": sum(c.vertices for c in cs),
            "edges": sum(c.edges for c in cs),
            "faces": sum(c.faces for c in cs),
            "euler": sum(c.euler for c in cs),
            "borders": sum(c.borders for c in cs),
            "sides": min((c.sides for c in cs), default=2),
            "genus": sum(c.genus for c in cs),
            "per_component": [c.as_dict() for c in cs],
        }


def face_components(he: HalfEdges) -> tuple[np.ndarray, int]:
    """Label faces by connected component (joined across shared edges)."""
    h = np.flatnonzero(he.twin > np.arange(he.n_halfedges))
    return relabel(components(he.n_faces, he.face[h], he.face[he.twin[h]]))


def orientation_cover(he: HalfEdges) -> np.ndarray:
    """Components of the orientation double cover of the faces: node ``2f + k``
    is face ``f`` wound as stored (k=0) or reversed (k=1). A component is
    single-sided exactly when both copies of its faces are connected."""
    h = np.flatnonzero(he.twin > np.arange(he.n_halfedges))
    f, g = he.face[h], he.face[he.twin[h]]
    flip = he.same_dir[h].astype(np.int64)
    a = np.concatenate([2 * f, 2 * f + 1])
    b = np.concatenate([2 * g + flip, 2 * g + 1 - flip])
    return components(2 * he.n_faces, a, b)


def orientation_flips(he: HalfEdges) -> np.ndarray:
    """Faces to flip so that every two-sided component is consistently wound
    (each keeps the winding of its lowest-numbered face). Single-sided
    components have no such winding and are left alone."""
    face_comp, _ = face_components(he)
    return _flips(face_comp, orientation_cover(he))


def _flips(face_comp, cover):
    sheet0 = cover[0::2]
    _, ref = np.unique(face_comp, return_index=True)
    two_sided = sheet0 != cover[1::2]
    return two_sided & (sheet0 != sheet0[ref[face_comp]])


def border_loops(he: HalfEdges) -> list[list[int]]:
    """Vertex cycles of the border loops. Each border vertex of a manifold has
    exactly two border edges, so walking from neighbour to neighbour closes
    every loop."""
    ev = he.edge_verts[he.edge_border]
    if not len(ev):
        return []
    ends = np.concatenate([ev, ev[:, ::-1]])
    ends = ends[np.lexsort((ends[:, 1], ends[:, 0]))]
    # ends[2i], ends[2i+1] are the two border edges at one vertex
    verts = ends[0::2, 0]
    nb = np.stack([ends[0::2, 1], ends[1::2, 1]], axis=1)
    slot = {int(v): i for i, v in enumerate(verts.tolist())}
    nb_list = nb.tolist()
    seen = np.zeros(len(verts), dtype=bool)
    loops = []
    for start in range(len(verts)):
        if seen[start]:
            continue
        loop, prev, cur = [], -1, int(verts[start])
        while True:
            i = slot[cur]
            if seen[i]:
                break
            seen[i] = True
            loop.append(cur)
            a, b = nb_list[i]
            prev, cur = cur, (b if a == prev else a)
        loops.append(loop)
    return loops


def classify(he: HalfEdges) -> "Topology":
    """Classify every connected component of a validated mesh."""
    face_comp, n_comp = face_components(he)
    cover = orientation_cover(he)
    single = np.zeros(n_comp, dtype=bool)
    single[face_comp[cover[0::2] == cover[1::2]]] = True

    vert_comp = np.full(he.n_vertices, -1, dtype=np.int64)
    vert_comp[he.vert] = face_comp[he.face]
    used = vert_comp >= 0
    n_v = np.bincount(vert_comp[used], minlength=n_comp)
    edge_comp = face_comp[he.face[he.edge_canon]]
    n_e = np.bincount(edge_comp, minlength=n_comp)
    n_f = np.bincount(face_comp, minlength=n_comp)

    loops_by_comp = [[] for _ in range(n_comp)]
    for loop in border_loops(he):
        loops_by_comp[vert_comp[loop[0]]].append(loop)

    comps = [Component(int(n_v[i]), int(n_e[i]), int(n_f[i]), len(loops_by_comp[i]),
                       1 if single[i] else 2, loops_by_comp[i]) for i in range(n_comp)]
    return Topology(comps, face_comp, _flips(face_comp, cover))
