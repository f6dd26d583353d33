"""Catmull-Clark subdivision that does not care how faces are wound.

Every rule used here (face, edge and vertex points; sharp borders and creases)
is symmetric in the direction of an edge, so the positions are the same
whatever the winding of each face, and an orientation seam stays smooth
instead of becoming a crease (unlike OpenSubdiv, which treats it as
non-manifold).

Refinement follows the halfedge scheme of Dupuy & Vanhoey: parent half-edge
``h`` becomes the child quad ``4h .. 4h+3`` with corners at
(vertex point, edge point of h, face point, edge point of prev h). Twins,
edges and corner sides of the children follow from the parent's by formula,
so no level after the first sorts anything.

Vertex numbering matches Blender's: vertex points, then edge points, then
face points.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from . import memo
from .mesh import HalfEdges, PolyMesh
from .stars import row_sums, stars


@dataclass
class Level:
    """One subdivision level: positions, connectivity, per-edge sharpness,
    the side (+1/-1) of each corner (see ``fans``) and the control face each
    face descends from."""
    positions: np.ndarray
    he: HalfEdges
    sharpness: np.ndarray
    sides: np.ndarray
    control_face: np.ndarray

    def mesh(self) -> PolyMesh:
        return PolyMesh(self.positions, self.he.vert, self.he.face_offsets())


def _sum_by(index, values, n):
    """Row sums of ``values`` (k, 3) grouped by ``index`` into ``n`` rows."""
    out = np.empty((n, 3))
    for k in range(3):
        out[:, k] = np.bincount(index, weights=values[:, k], minlength=n)
    return out


def _face_points(p, he, out):
    corners = np.take(p, he.vert, axis=0)
    if he.quads:
        np.einsum("ijk->ik", corners.reshape(-1, 4, 3), out=out)
        out *= 0.25
        return out
    size = np.bincount(he.face, minlength=he.n_faces)
    np.divide(_sum_by(he.face, corners, he.n_faces), size[:, None], out=out)
    return out


@dataclass
class _Stencil:
    """The index arrays of the edge and vertex rules, which connectivity
    alone decides: each edge's ends, its interior edges (all, or the
    indices of those not on a border) and the faces either side of them,
    and each vertex's valence."""
    ends: tuple
    inner: np.ndarray | slice
    faces: tuple
    valence: np.ndarray


def _stencil(he):
    def compute():
        ends = tuple(np.ascontiguousarray(he.edge_verts[:, k]) for k in range(2))
        inner = np.flatnonzero(~he.edge_border) if he.edge_border.any() else slice(None)
        c = he.edge_canon[inner]
        valence = np.bincount(ends[0], minlength=he.n_vertices) \
            + np.bincount(ends[1], minlength=he.n_vertices)
        return _Stencil(ends, inner, (he.face[c], he.face[he.twin[c]]), valence)
    return memo.cached(he, "stencil", (), compute)


def _edge_points(p, he, fp, sharp, out):
    st = _stencil(he)
    mid = np.add(np.take(p, st.ends[0], axis=0), np.take(p, st.ends[1], axis=0), out=out)
    mid *= 0.5
    inner = st.inner
    smooth = 0.5 * mid[inner] + 0.25 * (np.take(fp, st.faces[0], axis=0)
                                        + np.take(fp, st.faces[1], axis=0))
    if sharp.any():
        # semi-sharp creases blend the smooth and sharp rules; sharpness >= 1 is fully sharp
        w = np.clip(sharp[inner], 0.0, 1.0)[:, None]
        smooth = (1.0 - w) * smooth + w * mid[inner]
    out[inner] = smooth
    return out


def _rings(he):
    """Per ``stars.Star``: the points around each row's vertex, as indices
    into its level's vertex points followed by its face points, and their
    weights in the smooth vertex rule's sum of edge neighbours and face
    points. Each corner's face point counts once, and the neighbours before
    and after it half (a neighbour across an edge of two faces is met twice)
    or whole (across a border edge); the padding weighs nothing."""
    def compute():
        out = []
        for star in stars(he):
            c = np.maximum(star.corner, 0)
            pad = star.corner < 0
            before = he.prev[c]
            index = np.concatenate([he.vert[he.next[c]], he.vert[before],
                                    he.n_vertices + he.face[c]], axis=1)
            weight = np.concatenate([np.where(he.twin[c] < 0, 1.0, 0.5),
                                     np.where(he.twin[before] < 0, 1.0, 0.5),
                                     np.ones(c.shape)], axis=1)
            weight[np.tile(pad, 3)] = 0.0
            out.append((star.vertices, index, weight))
        return out
    return memo.cached(he, "rings", (), compute)


def _vertex_points(p, he, fp, sharp, keep_corners, out):
    n_v = len(p)
    st = _stencil(he)
    a, b = st.ends
    valence = st.valence
    around = np.empty((n_v, 3))  # the sum of edge neighbours and face points
    for k in range(3):
        both = np.concatenate([p[:, k], fp[:, k]])
        for vertices, index, weight in _rings(he):
            around[vertices, k] = row_sums(np.take(both, index) * weight)
    n = np.maximum(valence, 1)[:, None].astype(np.float64)
    around /= n
    np.multiply(n - 2.0, p, out=out)
    out += around
    out /= n

    # Edges count as sharp on borders and where a crease is set.
    is_sharp = he.edge_border | (sharp > 0)
    if not is_sharp.any():
        return out
    sa, sb = a[is_sharp], b[is_sharp]
    n_sharp = np.bincount(sa, minlength=n_v) + np.bincount(sb, minlength=n_v)
    s_nb = _sum_by(sa, p[sb], n_v) + _sum_by(sb, p[sa], n_v)
    edge_s = np.where(he.edge_border, np.inf, sharp)[is_sharp]
    s_sum = np.bincount(sa, weights=np.minimum(edge_s, 1.0), minlength=n_v) \
        + np.bincount(sb, weights=np.minimum(edge_s, 1.0), minlength=n_v)
    crease = n_sharp == 2
    corner = n_sharp > 2
    if keep_corners:
        faces_at = np.bincount(he.vert, minlength=n_v)
        on_border = np.bincount(a[he.edge_border], minlength=n_v) > 0
        corner |= on_border & (faces_at == 1)
        crease &= ~corner
    sharp_pos = p.copy()
    sharp_pos[crease] = (s_nb[crease] + 6.0 * p[crease]) / 8.0
    special = crease | corner
    # vertex sharpness: mean of its sharp edges' (capped) sharpness; borders are 1
    w = np.where(special, s_sum / np.maximum(n_sharp, 1), 0.0)
    w[corner & (n_sharp < 3)] = 1.0  # kept corners are fully sharp
    w = np.clip(w, 0.0, 1.0)[:, None]
    out[:] = np.where(special[:, None], (1.0 - w) * out + w * sharp_pos, out)
    return out


def _refine_topology(he):
    """Child connectivity of one Catmull-Clark step (all quads)."""
    n_v, n_e, n_h = he.n_vertices, he.n_edges, he.n_halfedges
    h = np.arange(n_h, dtype=np.int64)
    nxt, prv = he.next, he.prev
    child = HalfEdges()
    child.n_vertices = n_v + n_e + he.n_faces
    child.n_faces = n_h
    child.quads = True
    vert = np.empty((n_h, 4), dtype=np.int64)
    vert[:, 0] = he.vert
    vert[:, 1] = n_v + he.edge
    vert[:, 2] = n_v + n_e + he.face
    vert[:, 3] = n_v + he.edge[prv]
    child.vert = vert.ravel()
    child.next = (4 * h[:, None] + np.array([1, 2, 3, 0])).ravel()
    child.prev = (4 * h[:, None] + np.array([3, 0, 1, 2])).ravel()
    child.face = np.repeat(h, 4)

    twin = np.empty((n_h, 4), dtype=np.int64)
    twin[:, 1] = 4 * nxt + 2
    twin[:, 2] = 4 * prv + 1
    t = he.twin
    has = t >= 0
    ts = np.where(has, t, 0)
    # halves of a parent edge pair up end to end; across a seam they run alike
    twin[:, 0] = np.where(he.same_dir, 4 * ts, 4 * nxt[ts] + 3)
    # half-edge 4h+3 lies on edge prev[h] near vert[h]: it is the "+3" child of h,
    # i.e. the second half of parent half-edge prev[h]
    tp = ts[prv]
    twin[:, 3] = np.where(he.same_dir[prv], 4 * nxt[tp] + 3, 4 * tp)
    twin[~has, 0] = -1
    twin[~has[prv], 3] = -1
    child.twin = twin.ravel()

    # child edges: halves 2e (next to edge_verts[e, 0]) and 2e+1, then one
    # interior edge per parent half-edge
    near0 = he.vert == he.edge_verts[he.edge, 0]
    edge = np.empty((n_h, 4), dtype=np.int64)
    edge[:, 0] = 2 * he.edge + (~near0)
    edge[:, 1] = 2 * n_e + h
    edge[:, 2] = 2 * n_e + prv
    # 4h+3 is on edge prev[h], next to vert[h] = the end vertex of prev[h]
    near0_end = he.vert == he.edge_verts[he.edge[prv], 0]
    edge[:, 3] = 2 * he.edge[prv] + (~near0_end)
    child.edge = edge.ravel()
    c = he.edge_canon
    canon = np.empty(2 * n_e + n_h, dtype=np.int64)
    canon[0:2 * n_e:2] = 4 * c
    canon[1:2 * n_e:2] = 4 * nxt[c] + 3
    canon[2 * n_e:] = 4 * h + 1
    child.edge_canon = canon
    child._finish()
    return child


def _refine_sides(he, sides):
    """Corner sides of the children: a vertex point keeps its parent corner's
    side; an edge point takes the canonical face as reference, flipped across
    a seam; a face point has all its corners on one side."""
    edge_side = np.where(he.same_dir & (np.arange(he.n_halfedges) != he.edge_canon[he.edge]),
                         -1, 1).astype(np.int8)
    out = np.empty((he.n_halfedges, 4), dtype=np.int8)
    out[:, 0] = sides
    out[:, 1] = edge_side
    out[:, 2] = 1
    out[:, 3] = edge_side[he.prev]
    return out.ravel()


def refine(level: Level, keep_corners: bool = False) -> Level:
    """One Catmull-Clark step."""
    p, he, sharp = level.positions, level.he, level.sharpness
    # written in place into the child's positions: vertex points, edge points, face points
    n_v, n_e = he.n_vertices, he.n_edges
    points = np.empty((n_v + n_e + he.n_faces, 3))
    vp, ep, fp = points[:n_v], points[n_v:n_v + n_e], points[n_v + n_e:]
    _face_points(p, he, fp)
    _edge_points(p, he, fp, sharp, ep)
    _vertex_points(p, he, fp, sharp, keep_corners, vp)
    child_sharp = np.zeros(2 * he.n_edges + he.n_halfedges)
    child_sharp[:2 * he.n_edges] = np.repeat(np.maximum(sharp - 1.0, 0.0), 2)
    # child face h is the quad at parent half-edge h
    child, sides, control_face = memo.cached(
        he, "refine", (level.sides, level.control_face),
        lambda: (_refine_topology(he), _refine_sides(he, level.sides),
                 level.control_face[he.face]))
    return Level(points, child, child_sharp, sides, control_face)


def subdivide(mesh: PolyMesh, he: HalfEdges, sides: ArrayLike, levels: int, *,
              creases: ArrayLike | None = None, keep_corners: bool = False,
              progress: Callable[[str, float], None] | None = None) -> Level:
    """Subdivide ``levels`` times. ``creases`` maps edge index -> sharpness
    (array of length ``he.n_edges``; >= 1 fully sharp for one level, larger
    values stay sharp for more levels). Returns the last ``Level``."""
    sharp = np.zeros(he.n_edges) if creases is None else np.asarray(creases, dtype=np.float64)
    control_face = memo.cached(he, "control_face", (),
                               lambda: np.arange(mesh.n_faces, dtype=np.int64))
    level = Level(mesh.vertices, he, sharp, np.asarray(sides, dtype=np.int8), control_face)
    for i in range(levels):
        if progress:
            progress(f"subdividing level {i + 1}/{levels}", i / max(levels, 1))
        level = refine(level, keep_corners)
    return level
