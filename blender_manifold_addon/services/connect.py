"""Editing a sculpture's connecting mesh: bands between ports, anchors,
facets. The operators in ``operators/sculpt.py`` are thin wrappers.

Bands and tubes are recorded on the connector's mesh: each face carries the
id of the connection that made it (``CONNECTION_ATTRIBUTE``) and the mesh
the connections' records (``CONNECTIONS_PROPERTY``, JSON of
``assembly.connection.Connection``), so moves and the topology explorer can
re-make them (``moves``)."""

import json
from dataclasses import dataclass, replace

import bmesh
import numpy as np

from ..model import features, sculpture
from ..assembly import tube as tubes
from ..assembly.bridge import arc
from ..assembly.combine import Anchors, AnchorError, port_vertices, with_faces
from ..assembly.connection import (BAND, TUBE, Connection, End, Piece, PortEnd, band_options,
                                   band_piece, tube_options, tube_piece)
from ..assembly.preview import Change, compare, shape
from ..core.mesh import PolyMesh
from ..bl.mesh import evaluated_feature
from .. import names
from . import build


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
    uid, port, fraction = anchors
    return edit_connector(connector, None, [(Piece(np.asarray(points_world, float), uid, port,
                                                   fraction, faces), 0)])


def edit_connector(connector, remove_faces, pieces):
    """Delete the connector faces in the mask ``remove_faces`` (and the
    vertices only they used), then add each (``Piece``, connection id) of
    ``pieces``: new vertices anchored as the piece says, faces tagged with
    the id. Returns the new vertices' indices."""
    mesh = connector.data
    to_local = np.array(connector.matrix_world.inverted(), dtype=np.float64)
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    layers = bm.verts.layers
    feature = layers.int.get(sculpture.ANCHOR_FEATURE) or layers.int.new(sculpture.ANCHOR_FEATURE)
    number = layers.int.get(sculpture.ANCHOR_PORT) or layers.int.new(sculpture.ANCHOR_PORT)
    fraction = layers.float.get(sculpture.ANCHOR_FRACTION) \
        or layers.float.new(sculpture.ANCHOR_FRACTION)
    tag = bm.faces.layers.int.get(names.CONNECTION_ATTRIBUTE) \
        or bm.faces.layers.int.new(names.CONNECTION_ATTRIBUTE)
    old = list(bm.verts)
    if remove_faces is not None and np.any(remove_faces):
        bmesh.ops.delete(bm, geom=[bm.faces[int(i)] for i in np.flatnonzero(remove_faces)],
                         context="FACES")
    added = []
    for piece, cid in pieces:
        local = piece.points @ to_local[:3, :3].T + to_local[:3, 3]
        verts = []
        for k, (p, e) in enumerate(zip(local.tolist(), piece.existing.tolist())):
            if e >= 0:
                verts.append(old[e])
                continue
            v = bm.verts.new(p)
            v[feature], v[number] = int(piece.uid[k]), int(piece.port[k])
            v[fraction] = float(piece.fraction[k])
            verts.append(v)
            added.append(v)
        for face in piece.faces:
            bm.faces.new([verts[i] for i in face])[tag] = int(cid)
    bm.verts.index_update()
    indices = np.array([v.index for v in added], dtype=np.int64)
    bm.to_mesh(mesh)
    bm.free()
    mesh.update()
    return indices


@dataclass
class Addition:
    """New connector vertices (world space) anchored as ``anchors`` (uid 0:
    free), and faces over them (indices into ``points``); ``connection``: the
    band or tube they make, recorded when added (its id given then)."""
    points: np.ndarray
    faces: list
    anchors: Anchors
    connection: Connection = None


def _port_end(obj, port, depsgraph):
    number = port_number(obj, port)
    loop, way = port_end(obj, number, depsgraph)
    return PortEnd(loop, way, obj[sculpture.UID_PROPERTY], number)


def _addition(kind, obj_a, port_a, obj_b, port_b, options, piece):
    return Addition(piece.points, piece.faces, Anchors(piece.uid, piece.port, piece.fraction),
                    Connection(0, kind, End(obj_a[sculpture.UID_PROPERTY], port_a),
                               End(obj_b[sculpture.UID_PROPERTY], port_b), options))


def band_addition(collection, obj_a, port_a, obj_b, port_b, *, twist=0, reverse=False,
                  arc_a=None, arc_b=None, rows=1, depsgraph=None):
    """The band ``add_band`` adds, without adding it."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    sculpture.ensure_uids(sculpture.feature_objects(collection))
    options = band_options(twist, reverse, arc_a, arc_b, rows)
    piece = band_piece(_port_end(obj_a, port_a, depsgraph), _port_end(obj_b, port_b, depsgraph),
                       **options)
    return _addition(BAND, obj_a, port_a, obj_b, port_b, options, piece)


def add(collection, addition):
    """Add ``addition`` to the sculpture's connector, recording its band or
    tube (``records``); returns the new vertices' indices."""
    connector, _ = sculpture.ensure_connector(collection)
    a = addition.anchors
    piece = Piece(np.asarray(addition.points, float), a.feature, a.port, a.fraction,
                  addition.faces)
    if addition.connection is None:
        return edit_connector(connector, None, [(piece, 0)])
    known = records(connector.data)
    cid = max([c.id for c in known] + [0]) + 1
    new = edit_connector(connector, None, [(piece, cid)])
    write_records(connector.data, known + [replace(addition.connection, id=cid)])
    return new


def add_band(collection, obj_a, port_a, obj_b, port_b, **options):
    """Bridge port ``port_a`` of feature ``obj_a`` to ``port_b`` of ``obj_b``
    (names) with a band of faces anchored at both ends. ``arc_a``/``arc_b``
    = (start, count) bridge only part of a loop (then the band is open);
    ``twist``, ``reverse``, ``rows``: see ``assembly.bridge``. The band is
    recorded (``records``)."""
    return add(collection, band_addition(collection, obj_a, port_a, obj_b, port_b, **options))


def face_tags(mesh):
    """Per connector face, the id of the recorded connection that made it (0: none)."""
    out = np.zeros(len(mesh.polygons), np.int32)
    attr = mesh.attributes.get(names.CONNECTION_ATTRIBUTE)
    if attr is not None and attr.domain == "FACE" and len(attr.data) == len(out):
        attr.data.foreach_get("value", out)
    return out.astype(np.int64)


def records(mesh):
    """The connections recorded on a connector mesh (none on a mesh made
    before connections were recorded)."""
    text = mesh.get(names.CONNECTIONS_PROPERTY) if mesh is not None else None
    return [Connection.from_dict(d) for d in json.loads(text)] if text else []


def write_records(mesh, connections):
    mesh[names.CONNECTIONS_PROPERTY] = json.dumps([c.as_dict() for c in connections])


def preview(collection, sheet, before=False, depsgraph=None):
    """What replacing the connector's sheet by ``sheet`` (world-space
    PolyMesh, Anchors) does to the sculpture's topology (``preview.Change``),
    from the faces alone; ``before`` is the sheet to compare with (default:
    the connector's). Raises ``MeshError`` (a ValueError) where the sculpture
    before cannot be gathered or is no 2-manifold."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    # before anchoring, free vertices may lie unjoined on a feature's border
    before = build.gather(collection, depsgraph, sheet=before, gaps=True).mesh
    try:
        after = build.gather(collection, depsgraph, sheet=sheet).mesh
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
    options = tube_options(out_a, out_b, rows, row_length)
    piece = tube_piece(_port_end(obj_a, port_a, depsgraph), _port_end(obj_b, port_b, depsgraph),
                       **options)
    return _addition(TUBE, obj_a, port_a, obj_b, port_b, options, piece)


def add_tube(collection, obj_a, port_a, obj_b, port_b, **options):
    """A curved tube of quads from port ``port_a`` of ``obj_a`` to ``port_b``
    of ``obj_b`` (loops of equal length), leaving and entering each port along
    its way out (``out_a``/``out_b`` override it); ``rows``, ``row_length``:
    see ``assembly.tube``."""
    return add(collection, tube_addition(collection, obj_a, port_a, obj_b, port_b, **options))


def nearest_anchors(collection, sheet, vertices, max_distance, depsgraph=None):
    """Where ``vertices`` of the connector's ``sheet`` (world-space PolyMesh,
    Anchors) anchor: each to the nearest port vertex of any feature within
    ``max_distance``. Returns (the vertices that anchor, their Anchors)."""
    import bpy
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    feats = sculpture.feature_objects(collection)
    sculpture.ensure_uids(feats)
    pts = sheet[0].vertices[np.asarray(vertices, dtype=np.int64)]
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
    taken out, free vertices and faces added, then the edges and vertices
    that only the old faces used taken out too (as ``surgery.cut_sheet``
    does). Returns the new faces."""
    m = np.array(to_local, dtype=np.float64)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    old = list(bm.verts)
    gone = [bm.faces[int(f)] for f in cut.remove]
    edges = {e for f in gone for e in f.edges}
    corners = {v for f in gone for v in f.verts}
    # faces only: a rim vertex only these faces used is one the new faces take up
    bmesh.ops.delete(bm, geom=gone, context="FACES_ONLY")
    local = cut.points.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]
    verts = old + [bm.verts.new(p) for p in local.tolist()]
    faces = [bm.faces.new([verts[v] for v in f]) for f in cut.faces]
    bmesh.ops.delete(bm, geom=[e for e in edges if not e.link_faces], context="EDGES")
    bmesh.ops.delete(bm, geom=[v for v in corners if v.is_valid and not v.link_edges],
                     context="VERTS")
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
