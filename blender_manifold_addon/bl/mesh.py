"""Moving meshes between Blender and the core, with bulk array copies."""

import bpy
import numpy as np

from ..core.mesh import PolyMesh
from ..generators.feature import FeatureMesh
from ..names import PORT_ATTRIBUTE, PORT_INDEX_ATTRIBUTE


def _attribute(mesh, name, dtype, width=1):
    """Attribute ``name`` as an array (rows of ``width``), or None."""
    attr = mesh.attributes.get(name)
    if attr is None:
        return None
    out = np.empty(len(attr.data) * width, dtype=dtype)
    attr.data.foreach_get("vector" if dtype == np.float32 and width == 3 else "value", out)
    return out.reshape(-1, width) if width > 1 else out


def to_polymesh(mesh, matrix=None):
    """A Blender mesh as a PolyMesh; ``matrix`` (4×4) maps to world space."""
    pos = _attribute(mesh, "position", np.float32, 3).astype(np.float64)
    if matrix is not None:
        m = np.array(matrix, dtype=np.float64)
        pos = pos @ m[:3, :3].T + m[:3, 3]
    # the corner attribute reads ~100x faster than mesh.loops
    corners = _attribute(mesh, ".corner_vert", np.int32)
    if corners is None:  # a mesh of loose vertices (or none) has no corners at all
        corners = np.zeros(0, np.int32)
    starts = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    return PolyMesh(pos, corners, np.append(starts, len(corners)))


def evaluated_feature(obj, depsgraph=None):
    """The evaluated mesh of a feature object in world space, with its ports."""
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        poly = to_polymesh(mesh, evaluated.matrix_world)
        n = poly.n_vertices
        port = _attribute(mesh, PORT_ATTRIBUTE, np.int32)
        index = _attribute(mesh, PORT_INDEX_ATTRIBUTE, np.int32)
        return FeatureMesh(poly,
                           np.zeros(n, np.int64) if port is None else port.astype(np.int64),
                           np.full(n, -1, np.int64) if index is None else index.astype(np.int64))
    finally:
        evaluated.to_mesh_clear()


def _set_attribute(mesh, name, values, prop="value"):
    if len(values):  # a mesh without vertices (corners) has no such attribute
        mesh.attributes[name].data.foreach_set(prop, values)


def write_polymesh(poly, name):
    """A new Blender mesh holding ``poly`` (n-gons kept).

    Positions and corners go in through the attribute API: with
    ``vertices.foreach_set("co")`` and ``loops.foreach_set`` the whole write took
    about 4× as long (50k quads: 24 ms against 6 ms), and those two calls, not
    the edge calculation, were most of it."""
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(poly.n_vertices)
    mesh.loops.add(poly.n_corners)
    mesh.polygons.add(poly.n_faces)
    _set_attribute(mesh, "position", poly.vertices.astype(np.float32).ravel(), "vector")
    _set_attribute(mesh, ".corner_vert", poly.corner_verts.astype(np.int32))
    mesh.polygons.foreach_set("loop_start", poly.face_offsets[:-1].astype(np.int32))
    mesh.update(calc_edges=True)
    return mesh


def same_faces(mesh, poly):
    """Whether the Blender mesh has exactly the faces of ``poly``.

    Blender's face starts read about 100× slower than its attributes (5 ms
    for 192,000 faces), so the attributes decide where they can: with the
    same corners, a face of ``poly`` ends where one of Blender's does if the
    edge Blender keeps at its last corner runs back to its first vertex. A
    face going on would run to the next face's first vertex instead, another
    vertex wherever consecutive faces start at different ones (elsewhere the
    starts are read). Equal face counts leave Blender no other face ends."""
    if (len(mesh.vertices), len(mesh.loops), len(mesh.polygons)) != (
            poly.n_vertices, poly.n_corners, poly.n_faces):
        return False
    if not poly.n_faces:
        return True
    corners = poly.corner_verts
    # compared as int32, as Blender holds them (twice as fast as int32 against
    # int64): the vertex counts agree, so every corner of a valid mesh fits
    if not np.array_equal(_attribute(mesh, ".corner_vert", np.int32),
                          corners.astype(np.int32)):
        return False
    # an all-quad mesh (every solid of a subdivided surface) has its face ends at strides
    quads = poly.is_uniform(4)
    starts = poly.face_offsets[:-1]
    first = corners[0::4] if quads else np.take(corners, starts)
    if np.any(first[1:] == first[:-1]):
        read = np.empty(poly.n_faces, dtype=np.int32)
        mesh.polygons.foreach_get("loop_start", read)
        return bool(np.array_equal(read, starts))
    edge = _attribute(mesh, ".corner_edge", np.int32)
    if quads:
        there, edge = corners[3::4], edge[3::4]
    else:
        last = poly.face_offsets[1:] - 1
        there, edge = np.take(corners, last), np.take(edge, last)
    # an edge's two vertices (int32) as one int64; both orders are tried, so
    # the byte order does not matter (corners are int64: ``PolyMesh``)
    ends = np.take(_attribute(mesh, ".edge_verts", np.int32, 2).view(np.int64).ravel(), edge)
    return bool(np.all((ends == (there | first << 32)) | (ends == (first | there << 32))))


def write_positions(mesh, poly):
    """Move the vertices of a mesh with ``poly``'s faces to its positions:
    one bulk write, where a new mesh would also rebuild edges and faces."""
    _set_attribute(mesh, "position", poly.vertices.astype(np.float32).ravel(), "vector")
    mesh.update()
