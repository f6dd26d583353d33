"""Errors raised on bad input. Each kind of defect has its own class and carries
the offending indices, so callers (CLI, Blender operators) can both print a
clear message and select the culprits."""

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike


class MeshError(ValueError):
    """Base class: the input is not a mesh the pipeline can work on."""

    #: what the indices in ``indices`` refer to: 'vertex', 'edge', 'face'
    element = "vertex"
    #: the defect without the indices, for a caller that says where itself (on
    #: the objects the mesh was gathered from); None where the message has none
    what = None

    def __init__(self, message: str, indices: ArrayLike = ()):
        self.indices = np.asarray(indices, dtype=np.int64)
        super().__init__(message)


def listing(indices: Sequence | np.ndarray, limit: int = 8) -> str:
    items = [str(tuple(int(v) for v in np.atleast_1d(i))) if np.ndim(i) else str(int(i))
             for i in list(indices)[:limit]]
    more = len(indices) - limit
    return ", ".join(items) + (f" and {more} more" if more > 0 else "")


class NonFiniteVertexError(MeshError):
    element = "vertex"
    what = "vertex coordinates are not finite (NaN or inf)"

    def __init__(self, vertices: ArrayLike):
        super().__init__(f"vertex coordinates are not finite (NaN or inf) at vertices "
                         f"{listing(vertices)}", vertices)


class EmptyMeshError(MeshError):
    """A mesh without faces: nothing to build."""
    element = "face"

    def __init__(self, n_vertices: int):
        super().__init__(f"no faces ({n_vertices} vertices, 0 faces): nothing to build")


#: the largest coordinate (and wall) the pipeline accepts: far inside float32,
#: the STL's precision, so offsets, areas and volumes cannot overflow
MAX_COORDINATE = 1e30


class CoordinateRangeError(MeshError):
    element = "vertex"
    what = f"vertex coordinates beyond ±{MAX_COORDINATE:g}"

    def __init__(self, vertices: ArrayLike):
        super().__init__(f"vertex coordinates beyond ±{MAX_COORDINATE:g} at vertices "
                         f"{listing(vertices)}", vertices)


class BadFaceIndexError(MeshError):
    element = "face"
    what = "faces refer to vertices that do not exist"

    def __init__(self, faces: ArrayLike, vertex_count: int):
        super().__init__(f"faces {listing(faces)} refer to vertices outside 0..{vertex_count - 1}",
                         faces)


class DegenerateFaceError(MeshError):
    """A face with fewer than three corners."""
    element = "face"
    what = "faces have fewer than 3 vertices"

    def __init__(self, faces: ArrayLike):
        super().__init__(f"faces {listing(faces)} have fewer than 3 vertices", faces)


class RepeatedVertexError(MeshError):
    element = "face"
    what = "faces use the same vertex more than once"

    def __init__(self, faces: ArrayLike):
        super().__init__(f"faces {listing(faces)} use the same vertex more than once", faces)


class ZeroAreaFaceError(MeshError):
    element = "face"
    what = "faces have zero area"

    def __init__(self, faces: ArrayLike):
        super().__init__(f"faces {listing(faces)} have zero area", faces)


class DuplicateFaceError(MeshError):
    element = "face"
    what = "faces repeat another face on the same vertices"

    def __init__(self, face_pairs: ArrayLike):
        super().__init__(f"faces repeat another face on the same vertices: "
                         f"(face, duplicate of) {listing(face_pairs)}", face_pairs)


class NonManifoldEdgeError(MeshError):
    """An edge used by three or more faces (a 'book spine')."""
    element = "edge"
    what = "edges are shared by 3 or more faces"

    def __init__(self, edges: ArrayLike, counts: ArrayLike):
        self.counts = np.asarray(counts)
        pairs = ", ".join(f"{tuple(int(v) for v in e)} by {int(c)} faces"
                          for e, c in list(zip(edges, counts))[:8])
        more = len(edges) - 8
        super().__init__(f"edges shared by 3 or more faces (vertex pairs): {pairs}"
                         + (f" and {more} more" if more > 0 else ""), edges)


class NonManifoldVertexError(MeshError):
    """A vertex whose faces do not form a single fan (a 'bow-tie')."""
    element = "vertex"
    what = "non-manifold (bow-tie) vertices, where separate fans of faces touch"

    def __init__(self, vertices: ArrayLike):
        super().__init__(f"non-manifold (bow-tie) vertices, where separate fans of faces "
                         f"touch: {listing(vertices)}", vertices)


class UnreferencedVertexWarning(UserWarning):
    """Vertices used by no face; they are ignored, which is harmless."""

    def __init__(self, vertices: ArrayLike):
        self.indices = np.asarray(vertices, dtype=np.int64)
        super().__init__(f"{len(vertices)} vertices are used by no face and are ignored: "
                         f"{listing(vertices)}")
