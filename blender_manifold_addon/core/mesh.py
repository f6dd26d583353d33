"""The polygon mesh type and its half-edge connectivity.

``PolyMesh`` stores faces the way Blender does: a flat array of corner
vertices plus per-face offsets, so n-gons cost nothing extra and the arrays
can be copied straight from a Blender mesh.

``HalfEdges`` assumes no consistent orientation. Every face corner is a
half-edge running from its vertex to the next corner's vertex; the twin of a
half-edge may run the *same* way (``same_dir``), which marks an orientation
seam as on a Möbius band. That is the normal case here, not an error.
"""

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from .errors import NonManifoldEdgeError


def _flat(a):
    """``a`` as a flat int64 array; the array itself when it is one already,
    so connectivity cached on it is found again (see ``memo``)."""
    a = np.ascontiguousarray(a, dtype=np.int64)
    return a if a.ndim == 1 else a.ravel()


class PolyMesh:
    """Vertices ``(V, 3)`` float64 and n-gon faces.

    ``corner_verts[face_offsets[f]:face_offsets[f + 1]]`` are the vertices of
    face ``f`` in winding order."""

    __slots__ = ("vertices", "corner_verts", "face_offsets")

    def __init__(self, vertices: ArrayLike, corner_verts: ArrayLike, face_offsets: ArrayLike):
        self.vertices = np.ascontiguousarray(vertices, dtype=np.float64).reshape(-1, 3)
        self.corner_verts = _flat(corner_verts)
        self.face_offsets = _flat(face_offsets)

    @classmethod
    def from_faces(cls, vertices: ArrayLike,
                   faces: Sequence[Sequence[int]] | np.ndarray) -> "PolyMesh":
        """Build from a list of vertex-index sequences, or an ``(F, k)`` array."""
        if isinstance(faces, np.ndarray) and faces.ndim == 2:
            f, k = faces.shape
            return cls(vertices, faces.ravel(), np.arange(f + 1) * k)
        sizes = np.fromiter((len(face) for face in faces), dtype=np.int64, count=len(faces))
        offsets = np.zeros(len(faces) + 1, dtype=np.int64)
        np.cumsum(sizes, out=offsets[1:])
        corners = (np.fromiter((v for face in faces for v in face), dtype=np.int64,
                               count=int(offsets[-1])))
        return cls(vertices, corners, offsets)

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_faces(self) -> int:
        return len(self.face_offsets) - 1

    @property
    def n_corners(self) -> int:
        return len(self.corner_verts)

    @property
    def face_sizes(self) -> np.ndarray:
        return np.diff(self.face_offsets)

    @property
    def corner_faces(self) -> np.ndarray:
        """Face index of every corner."""
        return np.repeat(np.arange(self.n_faces, dtype=np.int64), self.face_sizes)

    def is_uniform(self, k: int) -> bool:
        """True if every face has exactly ``k`` corners."""
        return self.n_corners == k * self.n_faces and bool(np.all(self.face_sizes == k))

    def faces(self) -> list[list[int]]:
        """Faces as a list of lists (for I/O and tests; slow on huge meshes)."""
        if not self.n_faces:
            return []
        return [c.tolist() for c in np.split(self.corner_verts, self.face_offsets[1:-1])]

    def next_corner(self) -> np.ndarray:
        """Index of the next corner within its face, for every corner."""
        nxt = np.arange(1, self.n_corners + 1, dtype=np.int64)
        nxt[self.face_offsets[1:] - 1] = self.face_offsets[:-1]
        return nxt

    def triangles(self, dtype: DTypeLike = np.int64) -> np.ndarray:
        """Fan triangulation ``(T, 3)`` keeping each face's winding, as
        ``dtype`` (which must hold the vertex indices)."""
        if self.is_uniform(3):
            return self.corner_verts.reshape(-1, 3).astype(dtype, copy=False)
        if self.is_uniform(4):
            q = self.corner_verts.reshape(-1, 4)
            out = np.empty((len(q), 2, 3), dtype=dtype)
            out[:, 0] = q[:, :3]
            out[:, 1, 0] = q[:, 0]
            out[:, 1, 1:] = q[:, 2:]
            return out.reshape(-1, 3)
        sizes = self.face_sizes
        n_tri = sizes - 2
        first = np.repeat(self.face_offsets[:-1], n_tri)
        # position of each triangle inside its face's fan: 0 .. size-3
        step = np.arange(int(n_tri.sum()), dtype=np.int64) - np.repeat(
            np.cumsum(n_tri) - n_tri, n_tri)
        cv = self.corner_verts
        return np.stack([cv[first], cv[first + step + 1], cv[first + step + 2]],
                        axis=1).astype(dtype, copy=False)

    def quad_columns(self) -> list[np.ndarray]:
        """The four corners of every face of an all-quad mesh, as contiguous
        columns (what ``vector_areas`` gathers along)."""
        q = self.corner_verts.reshape(-1, 4)
        return [np.ascontiguousarray(q[:, j]) for j in range(4)]

    def vector_areas(self, columns: list[np.ndarray] | None = None) -> np.ndarray:
        """Vector area of every face: half the sum of corner cross products,
        well defined for non-planar n-gons; a quad fast path since subdivided
        meshes are all quads (``columns``: their ``quad_columns``, where the
        caller keeps them)."""
        p = self.vertices
        if columns is not None or self.is_uniform(4):
            # per coordinate: contiguous gathers, no (F, 4, 3) copy
            q = self.quad_columns() if columns is None else columns
            xyz = [np.ascontiguousarray(p[:, k]) for k in range(3)]
            d = [[np.take(x, q[a]) - np.take(x, q[b]) for x in xyz]
                 for a, b in ((2, 0), (3, 1))]
            out = np.empty((len(q[0]), 3))
            for k in range(3):
                i, j = (k + 1) % 3, (k + 2) % 3
                out[:, k] = 0.5 * (d[0][i] * d[1][j] - d[0][j] * d[1][i])
            return out
        cross = np.cross(p[self.corner_verts], p[self.corner_verts[self.next_corner()]])
        faces = self.corner_faces
        return 0.5 * np.stack([np.bincount(faces, weights=cross[:, k], minlength=self.n_faces)
                               for k in range(3)], axis=1)

    def reversed_corners(self) -> np.ndarray:
        """Corner permutation that reverses every face, keeping its first corner."""
        if self.is_uniform(4):
            return (4 * np.arange(self.n_faces, dtype=np.int64)[:, None] + [0, 3, 2, 1]).ravel()
        sizes = self.face_sizes
        start = np.repeat(self.face_offsets[:-1], sizes)
        size = np.repeat(sizes, sizes)
        return start + (size - (np.arange(self.n_corners, dtype=np.int64) - start)) % size

    def flipped(self, face_mask: ArrayLike) -> "PolyMesh":
        """A copy with the faces in ``face_mask`` wound the other way."""
        face_mask = np.asarray(face_mask, dtype=bool)
        pick = np.where(np.repeat(face_mask, self.face_sizes), self.reversed_corners(),
                        np.arange(self.n_corners, dtype=np.int64))
        return PolyMesh(self.vertices.copy(), self.corner_verts[pick], self.face_offsets.copy())

    def without_unused(self) -> "PolyMesh":
        """A copy without vertices that no face uses."""
        used = np.zeros(self.n_vertices, dtype=bool)
        used[self.corner_verts] = True
        new_index = np.cumsum(used) - 1
        return PolyMesh(self.vertices[used], new_index[self.corner_verts], self.face_offsets.copy())

    def copy(self) -> "PolyMesh":
        return PolyMesh(self.vertices.copy(), self.corner_verts.copy(), self.face_offsets.copy())

    def __repr__(self):
        return f"PolyMesh({self.n_vertices} vertices, {self.n_faces} faces)"


class HalfEdges:
    """Half-edge connectivity of a ``PolyMesh`` that allows orientation seams.

    Half-edge ``h`` is corner ``h``: it starts at ``vert[h]`` and ends at
    ``vert[next[h]]``, in face ``face[h]``. Arrays are indexed by half-edge
    unless named ``edge_*`` (indexed by edge)."""

    __slots__ = ("n_vertices", "n_faces", "vert", "next", "prev", "face", "edge", "twin",
                 "same_dir", "edge_verts", "edge_canon", "edge_border", "quads", "_memo")

    @classmethod
    def build(cls, mesh: PolyMesh) -> "HalfEdges":
        """Derive connectivity from face lists by sorting edge keys once.

        Raises ``NonManifoldEdgeError`` for edges with three or more faces."""
        self = cls()
        self.n_vertices = mesh.n_vertices
        self.n_faces = mesh.n_faces
        #: every face a quad (decided per face: 4F corners may be a triangle and a pentagon)
        self.quads = mesh.is_uniform(4)
        self.vert = mesh.corner_verts
        self.next = mesh.next_corner()
        self.prev = np.empty_like(self.next)
        self.prev[self.next] = np.arange(len(self.next), dtype=np.int64)
        self.face = mesh.corner_faces
        a, b = self.vert, self.vert[self.next]
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        keys = lo * np.int64(mesh.n_vertices) + hi
        order = np.argsort(keys, kind="stable")
        sk = keys[order]
        is_first = np.empty(len(sk), dtype=bool)
        is_first[:1] = True
        np.not_equal(sk[1:], sk[:-1], out=is_first[1:])
        starts = np.flatnonzero(is_first)
        counts = np.diff(np.append(starts, len(sk)))
        bad = np.flatnonzero(counts > 2)
        if bad.size:
            first = order[starts[bad]]
            raise NonManifoldEdgeError(np.stack([lo[first], hi[first]], axis=1), counts[bad])
        edge_sorted = np.cumsum(is_first) - 1
        self.edge = np.empty(len(sk), dtype=np.int64)
        self.edge[order] = edge_sorted
        self.twin = np.full(len(sk), -1, dtype=np.int64)
        pair = starts[counts == 2]
        h0, h1 = order[pair], order[pair + 1]
        self.twin[h0] = h1
        self.twin[h1] = h0
        self.edge_canon = order[starts]
        self._finish()
        return self

    def _finish(self):
        """Derived arrays shared by ``build`` and subdivision."""
        self.same_dir = (self.twin >= 0) & (np.take(self.vert, np.maximum(self.twin, 0))
                                            == self.vert)
        c = self.edge_canon
        self.edge_verts = np.stack([np.take(self.vert, c),
                                    np.take(self.vert, np.take(self.next, c))], axis=1)
        self.edge_border = self.twin[c] < 0

    @property
    def n_halfedges(self) -> int:
        return len(self.vert)

    @property
    def n_edges(self) -> int:
        return len(self.edge_canon)

    def face_offsets(self) -> np.ndarray:
        """Per-face corner offsets (corners of a face are contiguous)."""
        if self.quads:
            return np.arange(self.n_faces + 1, dtype=np.int64) * 4
        return np.searchsorted(self.face, np.arange(self.n_faces + 1)).astype(np.int64)

    @property
    def dest(self) -> np.ndarray:
        return self.vert[self.next]

    def check(self) -> None:
        """Raise ``ValueError`` naming the first broken invariant of the
        connectivity and half-edges where it breaks: next and prev are
        inverse cycles within each face, whose corners are contiguous; twins
        pair up on the same two vertices, with ``same_dir`` telling whether
        they run alike; every half-edge of an edge has that edge, whose
        canonical half-edge, ends and border flag agree."""
        h = np.arange(self.n_halfedges)
        t = np.maximum(self.twin, 0)
        paired = self.twin >= 0
        sizes = np.bincount(self.face, minlength=self.n_faces)
        e = self.edge
        c = self.edge_canon
        rules = [
            ("prev is not the inverse of next", self.prev[self.next] != h),
            ("next leaves its face", self.face[self.next] != self.face),
            ("a face's corners are not contiguous",
             np.r_[False, np.diff(self.face) < 0] | (np.diff(self.face, prepend=0) > 1)),
            ("twin of twin is not itself", paired & (self.twin[t] != h)),
            ("a half-edge is its own twin", self.twin == h),
            ("twins join other vertices", paired & (
                (np.minimum(self.vert, self.dest) != np.minimum(self.vert[t], self.dest[t]))
                | (np.maximum(self.vert, self.dest) != np.maximum(self.vert[t], self.dest[t])))),
            ("same_dir disagrees with the twins' starts",
             self.same_dir != (paired & (self.vert[t] == self.vert))),
            ("twins lie on different edges", paired & (e[t] != e)),
            ("an edge's canonical half-edge is not on it", e[c[e]] != e),
            ("edge_verts are not the canonical half-edge's ends",
             ((self.edge_verts[:, 0] != self.vert[c])
              | (self.edge_verts[:, 1] != self.dest[c]))[e]),
            ("edge_border disagrees with the twins", self.edge_border[e] != ~paired),
            ("quads flag is wrong", np.full(self.n_halfedges, self.quads != bool(
                np.all(sizes == 4)))),
        ]
        for what, broken in rules:
            where = np.flatnonzero(broken)
            if where.size:
                raise ValueError(f"half-edges: {what} at half-edges {where[:8].tolist()}")
