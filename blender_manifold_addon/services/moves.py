"""The paper's two-sided → single-sided moves and the topology explorer on a
sculpture in Blender: read it into an ``assembly.rewire.Scene``, let
``assembly.moves`` or ``assembly.explore`` plan the edit (and tell its
topology), apply the edit to the real objects. The operators in
``operators/moves.py`` and ``modeling.Sculpt`` are thin wrappers.
"""

import bpy
import numpy as np
from mathutils import Matrix, Vector

from ..assembly import explore as explorer
from ..assembly import moves as plans
from ..assembly.combine import Anchors, Part
from ..assembly.connection import piece
from ..assembly.rewire import Feature, Scene
from ..assembly.symmetry import group
from ..core.mesh import PolyMesh
from ..generators import KINDS
from ..model import features, rim_curve, sculpture
from . import build, connect

MoveError = plans.MoveError


def _recorded(scene, connector):
    """The connector's records whose faces are all there as made: a
    connection whose faces were deleted or edited by hand is left out."""
    out = []
    for c in connect.records(connector.data) if connector is not None else []:
        try:
            made = piece(c, scene.port_end(c.a), scene.port_end(c.b))
        except (KeyError, ValueError):
            continue  # a feature or port is gone
        if int((scene.tags == c.id).sum()) == len(made.faces):
            out.append(c)
    return out


def scene_of(collection, depsgraph=None) -> Scene:
    """The sculpture as plain data (its connector's edits must be in its mesh:
    not in Edit Mode)."""
    if sculpture.connector_in_edit_mode(collection):
        raise MoveError(f"{sculpture.settings(collection).connector.name} is in Edit Mode: "
                        f"leave it (Tab) first")
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    s = sculpture.settings(collection)
    parts, conn, anchors = build.parts_of(collection, depsgraph)
    feats = [Feature(part.uid, obj.name, features.kind_of(obj).name, features.get_params(obj),
                     np.array(obj.matrix_world, dtype=np.float64), part) for obj, part in parts]
    connector = sculpture.connector_of(collection)
    if conn is None:
        conn = Part(connector.name if connector else f"{collection.name} Connector",
                    PolyMesh(np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(1, np.int64)))
        anchors = Anchors.free(0)
    tags = connect.face_tags(connector.data) if connector is not None else np.zeros(0, np.int64)
    scene = Scene(feats, conn, anchors, tags, [], group(s.symmetry, s.symmetry_order),
                  s.weld_features)
    scene.connections = _recorded(scene, connector)
    return scene


def _object_of(collection, uid):
    return next(o for o in sculpture.feature_objects(collection)
                if o.get(sculpture.UID_PROPERTY) == uid)


def apply(collection, edit):
    """Make ``edit`` on the sculpture's objects: features in and out, connector
    faces out and in, the connection records as the edit leaves them."""
    for uid in edit.remove_features:
        obj = _object_of(collection, uid)
        for item in (rim_curve.curve_object(obj), obj):
            if item is not None:
                bpy.data.objects.remove(item)
    for new in edit.add_features:
        obj = features.create(KINDS[new.kind], new.params, collection=collection)
        obj.name = new.name
        obj.matrix_world = Matrix(np.asarray(new.matrix).tolist())
        obj[sculpture.UID_PROPERTY] = new.uid
    connector, _ = sculpture.ensure_connector(collection)
    connect.edit_connector(connector, edit.remove_faces, edit.pieces)
    if edit.connections is not None:
        connect.write_records(connector.data, edit.connections)
    bpy.context.view_layer.update()


def predict(collection, make):
    """(edit, change): the edit ``make(scene)`` plans and its topology change."""
    scene = scene_of(collection)
    edit = make(scene)
    return edit, plans.predict(scene, edit)


def view_direction(context):
    """Unit direction from the eye into the scene: the 3D view's, else the
    active camera's, else None (then the moves are not ordered by it)."""
    screen = getattr(context, "screen", None)
    for area in screen.areas if screen is not None else ():
        if area.type == "VIEW_3D" and area.spaces.active.region_3d is not None:
            return np.array(area.spaces.active.region_3d.view_rotation @ Vector((0, 0, -1)))
    cam = context.scene.camera
    if cam is not None:
        m = np.array(cam.matrix_world, dtype=np.float64)
        return -m[:3, 2] / np.linalg.norm(m[:3, 2])
    return None


def explore(collection, limit=explorer.LIMIT):
    """(scene, variants, groups) of the sculpture (``assembly.explore``)."""
    scene = scene_of(collection)
    found, groups = explorer.explore(scene, limit)
    return scene, found, groups


def apply_variant(collection, number, limit=explorer.LIMIT):
    """Make variant ``number`` of the explorer's list; returns its topology change."""
    scene = scene_of(collection)
    found = explorer.variants(scene, limit)
    if not 0 <= number < len(found):
        raise MoveError(f"{collection.name} has variants 0 to {len(found) - 1}, not {number}")
    edit = explorer.edit_of(scene, found[number])
    change = plans.predict(scene, edit)
    apply(collection, edit)
    return change


def connection_labels(collection, kinds=("band", "tube")):
    """(id, words) of the sculpture's recorded connections, read without
    evaluating anything (for menus)."""
    connector = sculpture.connector_of(collection)
    if connector is None:
        return []
    names = {o.get(sculpture.UID_PROPERTY): o.name for o in sculpture.feature_objects(collection)}
    return [(c.id, f"{c.kind.title()} {c.id}: {names.get(c.a.uid, '?')} {c.a.port} → "
                   f"{names.get(c.b.uid, '?')} {c.b.port}")
            for c in connect.records(connector.data) if c.kind in kinds]


def connection_at(collection, obj, port):
    """The id of the recorded connection with an end at ``obj``'s ``port``,
    and which end ("a" or "b")."""
    uid = obj.get(sculpture.UID_PROPERTY)
    connector = sculpture.connector_of(collection)
    for c in connect.records(connector.data) if connector is not None else []:
        for which in ("a", "b"):
            end = getattr(c, which)
            if end.uid == uid and end.port == port:
                return c.id, which
    raise MoveError(f"No recorded band or tube ends at {obj.name} {port}")


def rim_features(collection):
    return [o for o in sculpture.feature_objects(collection)
            if features.kind_of(o).name in plans.RIM_KINDS]


def other_side_ports(collection, cid, which):
    """The ports end ``which`` of connection ``cid`` can flip to (``assembly.moves.other_side``)."""
    try:
        scene = scene_of(collection)
        return plans.other_side(scene, getattr(scene.connection(cid), which))
    except (MoveError, KeyError):
        return []


def explore_table(collection):
    """The explorer's listing of a sculpture, JSON-ready (``assembly.explore.table``)."""
    scene, found, groups = explore(collection)
    return {"sculpture": collection.name, **explorer.table(scene, found, groups)}


def explore_text(table):
    """The listing in lines: the groups, then every variant's changes."""
    lines = [f"{table['sculpture']}: {len(table['variants'])} variants"]
    for g in table["groups"]:
        lines.append(f"  b {g['borders']}, s {g['sides']}, χ {g['euler']}, genus {g['genus']}: "
                     f"{g['count']} — variants {', '.join(map(str, g['variants']))}")
    for v in table["variants"]:
        lines.append(f"  {v['variant']}: " + ("; ".join(v["changes"]) or "as it is"))
    return "\n".join(lines) + "\n"
