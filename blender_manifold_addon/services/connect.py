"""Editing a sculpture's connecting mesh: bands between ports, anchors,
facets. The operators in ``operators/connect.py`` are thin wrappers."""

from dataclasses import dataclass

import bmesh
import numpy as np

from ..model import features, sculpture
from ..assembly import tube as tubes
from ..assembly.bridge import arc, bridge, inner_points
from ..assembly.combine import Anchors, AnchorError, port_vertices, with_faces
from ..assembly.preview import Change, compare, shape
from ..core.mesh import PolyMesh
from ..bl.mesh import evaluated_feature


def port_number(obj, name):
    kind = features.kind_of(obj)
    names = [p.name for p in kind.ports]
    if name not in names:
        raise ValueError(f"{obj.name} ({kind.label}) has no port {name!r}: it has "
                         f"{', '.join(names)}")
    return names.index(name) + 1


def port_edges_in_use(connector, uid, number, length):
    """The edges (slot pairs, smaller first) of port ``number`` of the feature
    with ``uid`` that a connector face already runs along: a port edge takes
    one connector face, the feature's face is on its other side."""
    mesh = connector.data
    anchors = sculpture.read_anchors(mesh)
    on = (anchors.feature == uid) & (anchors.port == number)
    slot = np.rint(anchors.fraction * length).astype(np.int64) % length
    used = set()
    for poly in mesh.polygons:
        ring = list(poly.vertices)
        for u, v in zip(ring, ring[1:] + ring[:1]):
            if on[u] and on[v] and (slot[u] - slot[v]) % length in (1, length - 1):
                used.add((min(slot[u], slot[v]), max(slot[u], slot[v])))
    return used


def _arc_edges(slots, closed):
    pairs = zip(slots, np.roll(slots, -1)) if closed else zip(slots[:-1], slots[1:])
    return {(min(a, b), max(a, b)) for a, b in pairs}


def check_bridge(collection, obj_a, port_a, obj_b, port_b, arc_a=None, arc_b=None,
                 depsgraph=None):
    """Raise ValueError, saying what to do, for a bridge that could never build:
    a port bridged to itself, an arc beyond its loop, or a port edge that
    already has a band."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    if obj_a == obj_b and port_a == port_b:
        raise ValueError(f"Port {port_a} of {obj_a.name} cannot be bridged to itself: "
                         f"pick another port")
    sculpture.ensure_uids({*sculpture.feature_objects(collection), obj_a, obj_b})
    connector = sculpture.settings(collection).connector
    closed = arc_a is None and arc_b is None
    for obj, port, part in ((obj_a, port_a, arc_a), (obj_b, port_b, arc_b)):
        number = port_number(obj, port)
        length = len(port_loop(obj, number, depsgraph))
        start, count = part or (0, length)
        if not 0 <= start < length or count > length:
            raise ValueError(f"Port {port} of {obj.name} has {length} vertices: an arc there "
                             f"starts below {length} and has at most {length}")
        taken = _arc_edges(arc(length, start, count).tolist(), closed) & port_edges_in_use(
            connector, obj[sculpture.UID_PROPERTY], number, length)
        if taken:
            raise ValueError(f"Port {port} of {obj.name} already has a band along "
                             f"{len(taken)} of these edges: delete those faces of "
                             f"{connector.name} first, or bridge another arc")


def port_loop(obj, number, depsgraph):
    """World positions of a feature's port vertices, in port order."""
    fm = evaluated_feature(obj, depsgraph)
    ring = port_vertices(fm, number)
    return fm.mesh.vertices[ring]


def append_faces(connector, points_world, faces, anchors):
    """Add vertices (world space) and faces to the connector; ``anchors`` is
    (uid, port, fraction) per new vertex, uid 0 for free ones. Returns the
    new vertices' indices."""
    mesh = connector.data
    to_local = np.array(connector.matrix_world.inverted(), dtype=np.float64)
    local = points_world @ to_local[:3, :3].T + to_local[:3, 3]
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.verts.ensure_lookup_table()
    first = len(bm.verts)
    new = [bm.verts.new(p) for p in local.tolist()]
    for face in faces:
        bm.faces.new([new[i] for i in face])
    bm.to_mesh(mesh)
    bm.free()
    indices = np.arange(first, first + len(new))
    uid, port, fraction = anchors
    sculpture.write_anchors(mesh, indices, uid, port, fraction)
    return indices


@dataclass
class Addition:
    """New connector vertices (world space) anchored as ``anchors`` (uid 0:
    free), and faces over them (indices into ``points``)."""
    points: np.ndarray
    faces: list
    anchors: Anchors


def band_addition(collection, obj_a, port_a, obj_b, port_b, *, twist=0, reverse=False,
                  arc_a=None, arc_b=None, rows=1, depsgraph=None):
    """The band ``add_band`` adds, without adding it."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    sculpture.ensure_uids(sculpture.feature_objects(collection))
    na_num, nb_num = port_number(obj_a, port_a), port_number(obj_b, port_b)
    loop_a, loop_b = port_loop(obj_a, na_num, depsgraph), port_loop(obj_b, nb_num, depsgraph)
    closed = arc_a is None and arc_b is None
    slots_a = arc(len(loop_a), *(arc_a or ()))
    slots_b = arc(len(loop_b), *(arc_b or ()))
    band = bridge(slots_a, slots_b, closed=closed, twist=twist, reverse=reverse, rows=rows)
    on_a = band.side == 0
    points = np.where(on_a[:, None], loop_a[band.slot % len(loop_a)],
                      loop_b[band.slot % len(loop_b)])
    uid = np.where(on_a, obj_a[sculpture.UID_PROPERTY], obj_b[sculpture.UID_PROPERTY])
    port = np.where(on_a, na_num, nb_num)
    fraction = np.where(on_a, band.slot / len(loop_a), band.slot / len(loop_b))
    if band.inner_t is not None:
        n = int(on_a.sum())
        inner = inner_points(points[:n], points[n:], band.inner_t, band.inner_pair)
        points = np.vstack([points, inner])
        uid, port = np.r_[uid, np.zeros(len(inner), np.int64)], np.r_[port, np.zeros(len(inner))]
        fraction = np.r_[fraction, np.zeros(len(inner))]
    return Addition(points, band.faces, Anchors(uid.astype(np.int64), port.astype(np.int64),
                                                fraction))


def add(collection, addition):
    """Add ``addition`` to the sculpture's connector; returns the new vertices' indices."""
    connector, _ = sculpture.ensure_connector(collection)
    a = addition.anchors
    return append_faces(connector, addition.points, addition.faces,
                        (a.feature, a.port, a.fraction))


def add_band(collection, obj_a, port_a, obj_b, port_b, **options):
    """Bridge port ``port_a`` of feature ``obj_a`` to ``port_b`` of ``obj_b``
    (names) with a band of faces anchored at both ends. ``arc_a``/``arc_b``
    = (start, count) bridge only part of a loop (then the band is open);
    ``twist``, ``reverse``, ``rows``: see ``assembly.bridge``."""
    return add(collection, band_addition(collection, obj_a, port_a, obj_b, port_b, **options))


def preview(collection, sheet, before=False, depsgraph=None):
    """What replacing the connector's sheet by ``sheet`` (world-space
    PolyMesh, Anchors) does to the sculpture's topology (``preview.Change``),
    from the faces alone; ``before`` is the sheet to compare with (default:
    the connector's). Raises ``MeshError`` (a ValueError) where the sculpture
    before cannot be gathered or is no 2-manifold."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    # before anchoring, free vertices may lie unjoined on a feature's border
    before = sculpture.gather(collection, depsgraph, sheet=before, gaps=True).mesh
    try:
        after = sculpture.gather(collection, depsgraph, sheet=sheet).mesh
    except AnchorError as err:
        return Change(shape(before), None, str(err))
    return compare(before, after)


def preview_addition(collection, addition, depsgraph=None):
    """What adding ``addition`` to the connector does (``preview``)."""
    sheet = sculpture.connector_sheet(collection)
    offset = 0 if sheet is None else sheet[0].n_vertices
    faces = [[v + offset for v in f] for f in addition.faces]
    return preview(collection, with_faces(sheet, addition.points, faces, addition.anchors),
                   depsgraph=depsgraph)


def without_last_faces(sheet, count):
    """The sheet (PolyMesh, Anchors) without its last ``count`` faces."""
    mesh, anchors = sheet
    keep = mesh.face_offsets[:len(mesh.face_offsets) - count]
    return PolyMesh(mesh.vertices, mesh.corner_verts[:keep[-1]], keep), anchors


def port_end(obj, number, depsgraph):
    """A port's loop (world positions, port order) and the way out of the
    feature through it: the loop's normal, turned away from the middle of all
    the feature's ports. One evaluation of the feature for both."""
    fm = evaluated_feature(obj, depsgraph)
    loop = fm.mesh.vertices[port_vertices(fm, number)]
    return loop, tubes.outward(loop, fm.mesh.vertices[fm.port > 0].mean(axis=0))


def tube_addition(collection, obj_a, port_a, obj_b, port_b, *, out_a=None, out_b=None,
                  rows=None, row_length=1.0, depsgraph=None):
    """The tube ``add_tube`` adds, without adding it."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    sculpture.ensure_uids(sculpture.feature_objects(collection))
    na, nb = port_number(obj_a, port_a), port_number(obj_b, port_b)
    (loop_a, way_a), (loop_b, way_b) = port_end(obj_a, na, depsgraph), port_end(obj_b, nb,
                                                                              depsgraph)
    out_a = way_a if out_a is None else np.asarray(out_a, float)
    out_b = way_b if out_b is None else np.asarray(out_b, float)
    t = tubes.tube(loop_a, out_a, loop_b, out_b, rows=rows, row_length=row_length)
    n, k = len(loop_a), len(t.inner)
    points = np.vstack([loop_a, loop_b[t.order], t.inner])
    uid = np.r_[np.full(n, obj_a[sculpture.UID_PROPERTY]), np.full(n, obj_b[sculpture.UID_PROPERTY]),
                np.zeros(k, np.int64)]
    port = np.r_[np.full(n, na), np.full(n, nb), np.zeros(k, np.int64)]
    fraction = np.r_[np.arange(n) / n, t.order / n, np.zeros(k)]
    return Addition(points, t.faces, Anchors(uid.astype(np.int64), port.astype(np.int64),
                                             fraction))


def add_tube(collection, obj_a, port_a, obj_b, port_b, **options):
    """A curved tube of quads from port ``port_a`` of ``obj_a`` to ``port_b``
    of ``obj_b`` (loops of equal length), leaving and entering each port along
    its way out (``out_a``/``out_b`` override it); ``rows``, ``row_length``:
    see ``assembly.tube``."""
    return add(collection, tube_addition(collection, obj_a, port_a, obj_b, port_b, **options))


def nearest_anchors(collection, vertices, max_distance, depsgraph=None):
    """Where connector ``vertices`` anchor: each to the nearest port vertex of
    any feature within ``max_distance``. Returns (the vertices that anchor,
    their Anchors)."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    feats = sculpture.feature_objects(collection)
    sculpture.ensure_uids(feats)
    connector = sculpture.settings(collection).connector
    world = np.array(connector.matrix_world, dtype=np.float64)
    co = np.empty(len(connector.data.vertices) * 3)
    connector.data.vertices.foreach_get("co", co)
    pts = co.reshape(-1, 3)[np.asarray(vertices, dtype=np.int64)] @ world[:3, :3].T + world[:3, 3]
    best = np.full(len(pts), np.inf)
    uid = np.zeros(len(pts), np.int64)
    port = np.zeros(len(pts), np.int64)
    frac = np.zeros(len(pts))
    for obj in feats:
        fm = evaluated_feature(obj, depsgraph)
        for number in range(1, len(features.kind_of(obj).ports) + 1):
            ring = port_vertices(fm, number)
            d = np.linalg.norm(pts[:, None, :] - fm.mesh.vertices[ring][None], axis=2)
            k = d.argmin(axis=1)
            dist = d[np.arange(len(pts)), k]
            better = dist < best
            best[better] = dist[better]
            uid[better], port[better] = obj[sculpture.UID_PROPERTY], number
            frac[better] = k[better] / len(ring)
    hit = best <= max_distance
    return np.asarray(vertices, dtype=np.int64)[hit], Anchors(uid[hit], port[hit], frac[hit])


def anchored(sheet, vertices, anchors):
    """The sheet (PolyMesh, Anchors) with ``vertices`` anchored as ``anchors``."""
    mesh, old = sheet
    new = Anchors(old.feature.copy(), old.port.copy(), old.fraction.copy())
    new.feature[vertices], new.port[vertices] = anchors.feature, anchors.port
    new.fraction[vertices] = anchors.fraction
    return mesh, new


def write_anchors(collection, vertices, anchors):
    """Anchor connector ``vertices`` as ``anchors`` say."""
    if len(vertices):
        connector = sculpture.settings(collection).connector
        sculpture.write_anchors(connector.data, vertices, anchors.feature, anchors.port,
                                anchors.fraction)



def apply_cut(bm, cut, to_local):
    """Make ``cut`` (``assembly.surgery.Cut``, world space) in the connector's
    bmesh ``bm`` (its Edit Mode mesh, or one loaded from it): its faces
    taken out with the vertices only they used, free vertices and faces
    added. Returns the new faces."""
    m = np.array(to_local, dtype=np.float64)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    old = list(bm.verts)
    bmesh.ops.delete(bm, geom=[bm.faces[int(f)] for f in cut.remove], context="FACES")
    local = cut.points.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    verts = old + [bm.verts.new(p) for p in local.tolist()]
    faces = [bm.faces.new([verts[v] for v in f]) for f in cut.faces]
    bm.verts.index_update()
    bm.faces.index_update()
    return faces


def cut_connector(collection, cut):
    """Make ``cut`` in the sculpture's connector (in Object Mode)."""
    connector = sculpture.settings(collection).connector
    bm = bmesh.new()
    bm.from_mesh(connector.data)
    apply_cut(bm, cut, connector.matrix_world.inverted())
    bm.to_mesh(connector.data)
    bm.free()
    connector.data.update()


def bmesh_sheet(bm, matrix):
    """The connector's sheet (world-space PolyMesh, Anchors) from its bmesh
    (its Edit Mode mesh, whose mesh data lags behind); ``matrix`` its
    placement."""
    bm.verts.index_update()
    m = np.array(matrix, dtype=np.float64)
    co = np.array([v.co for v in bm.verts], dtype=np.float64).reshape(-1, 3)
    faces = [[v.index for v in f.verts] for f in bm.faces]
    columns = []
    for name, layers, dtype in ((sculpture.ANCHOR_FEATURE, bm.verts.layers.int, np.int64),
                                (sculpture.ANCHOR_PORT, bm.verts.layers.int, np.int64),
                                (sculpture.ANCHOR_FRACTION, bm.verts.layers.float, np.float64)):
        layer = layers.get(name)
        columns.append(np.zeros(len(co), dtype) if layer is None else
                       np.array([v[layer] for v in bm.verts], dtype))
    return PolyMesh.from_faces(co @ m[:3, :3].T + m[:3, 3], faces), Anchors(*columns)
