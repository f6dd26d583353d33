"""Sculptures in a Blender file: a collection holding features, one connecting
mesh and a result object, with the build settings on the collection.

``build`` is the one synchronous build: gather the evaluated features, the
anchored connector and the symmetry copies (``assembly.combine``), run the
core pipeline, and write the solid into the sculpture's result object. It
never changes the artist's objects; on any error the previous result stays
and the error says which object and which vertices are at fault.
"""

import hashlib
import json
import random
import time
from dataclasses import dataclass

import bpy
import numpy as np

from .. import names
from ..services import display
from . import features
from ..bl import units
from ..assembly.combine import AnchorError, Anchors, Part, combine
from ..assembly.symmetry import GROUPS, group
from ..bl.mesh import evaluated_feature, same_faces, to_polymesh, write_polymesh, write_positions
from ..services.check_wording import ObjectWording
from ..core import budget, labels, memo
from ..core.checks import MIN_WALL, finish
from ..core.errors import MeshError
from ..core.mesh import PolyMesh
from ..core.pipeline import Build, build as core_build
from .print_settings import PrintSettings

CONNECTOR_PROPERTY = "bma_connector"
RESULT_PROPERTY = "bma_result"
#: integer attributes of the result mesh, for display and scripts (``display``)
SHEET_ATTRIBUTE = display.SHEET_ATTRIBUTE
BORDER_ATTRIBUTE = display.BORDER_ATTRIBUTE
UID_PROPERTY = "bma_uid"
ANCHOR_FEATURE = "bma_anchor_feature"
ANCHOR_PORT = "bma_anchor_port"
ANCHOR_FRACTION = "bma_anchor_fraction"
#: connector face attribute: the id of the recorded band or tube that made the face (0: none)
CONNECTION_ATTRIBUTE = "bma_connection"
#: connector mesh property: the records of its bands and tubes (``connect.records``)
CONNECTIONS_PROPERTY = "bma_connections"


#: each sculpture's build plan (what its faces decide, kept for its next
#: build), by Collection.session_uid; dropped on file load (``live.on_load``)
#: and unregister
_plans = {}
#: bytes a plan may keep: two level-4 live sculptures' worth
PLAN_BYTES = 512 * 2 ** 20


def plan_of(collection):
    return _plans.setdefault(collection.session_uid, memo.Recent(2, PLAN_BYTES))


def forget_plans():
    _plans.clear()


#: the settings a build reads (the status properties it writes are left out)
BUILD_SETTINGS = ("levels", "thickness_mm", "mm_per_unit", "even", "keep_corners", "symmetry",
                  "symmetry_order", "weld_features")


#: called with the collection after every successful build, however started
#: (live rebuild notes what the build saw)
on_built = []


class BuildError(Exception):
    """A build that stopped; ``object`` and ``indices`` (of ``element``s) say
    where, so the offending region can be selected."""

    def __init__(self, message, object_name=None, element="vertex", indices=()):
        super().__init__(message)
        self.object_name, self.element, self.indices = object_name, element, list(indices)


#: the enum's stored numbers: a .blend keeps the number, so the first eight
#: (the modes of old files) keep theirs and new modes only ever go at the end
SYMMETRY_NUMBERS = ("NONE", "CYCLIC", "MIRROR", "DIHEDRAL", "CYCLIC_MIRROR", "TETRAHEDRAL",
                    "OCTAHEDRAL", "ICOSAHEDRAL", "INVERSION", "CYCLIC_HORIZONTAL",
                    "ROTOREFLECTION", "DIHEDRAL_HORIZONTAL", "DIHEDRAL_DIAGONAL",
                    "TETRAHEDRAL_FULL", "PYRITOHEDRAL", "OCTAHEDRAL_FULL", "ICOSAHEDRAL_FULL")
#: (identifier, Schönflies name, description, number), in the panel's order
SYMMETRY_ITEMS = [(k, name, f"{name}: {words}", SYMMETRY_NUMBERS.index(k))
                  for k, (name, words) in GROUPS.items()]


def levels_property(default=3):
    """A build's Levels, bounded and worded alike wherever it is set."""
    return bpy.props.IntProperty(name="Levels", default=default, min=0, soft_max=5, max=7,
                                 description="Catmull-Clark levels before thickening; each "
                                             "level quadruples the faces")


def thickness_property():
    """A build's Thickness, bounded and worded alike wherever it is set."""
    return bpy.props.FloatProperty(name="Thickness (mm)", default=2.0, min=0.01, soft_max=20.0,
                                   description="Printed wall thickness, in millimetres")


class SculptureSettings(bpy.types.PropertyGroup):
    is_sculpture: bpy.props.BoolProperty(default=False)
    levels: levels_property()
    thickness_mm: thickness_property()
    mm_per_unit: bpy.props.FloatProperty(
        name="Scale (mm per unit)", default=25.0, min=1e-3, soft_max=1000.0,
        description="Printed size of one Blender unit, for the wall thickness and exports")
    even: bpy.props.BoolProperty(name="Even Thickness", default=True,
                                 description="Keep the wall thickness measured across the wall")
    keep_corners: bpy.props.BoolProperty(name="Keep Corners", default=False,
                                         description="Border vertices with one face stay put")
    symmetry: bpy.props.EnumProperty(
        name="Symmetry", items=SYMMETRY_ITEMS,
        description="The group whose copies of the features and connector make the whole "
                    "sculpture from the part modelled")
    symmetry_order: bpy.props.IntProperty(name="Order", default=3, min=1, max=24,
                                          description="n of Cn, Cnv, Cnh, Dn, Dnh, Dnd, and of S2n (turns by 180°/n)")
    weld_features: bpy.props.BoolProperty(
        name="Merge Coinciding Borders", default=False,
        description="Weld feature border vertices that lie on top of each other")
    # set through the Display operator, which paints: an update callback here
    # made the bpy module of Blender 4.2 crash at exit
    display: bpy.props.EnumProperty(
        name="Display", items=display.MODES,
        description="What the result's colours show of its topology")
    live: bpy.props.BoolProperty(name="Live Rebuild", default=False,
                                 description="Rebuild when a feature or the connector changes")
    live_levels: bpy.props.IntProperty(
        name="Live Levels", default=3, min=0, soft_max=5, max=7,
        description="Catmull-Clark levels of a live rebuild, at most Levels: a quick draft "
                    "while you drag; Build and export use the full Levels")
    connector: bpy.props.PointerProperty(
        name="Connector", type=bpy.types.Object,
        description="The mesh of connecting faces between the features; its vertices on "
                    "ports are anchored and follow them")
    #: the connector's mesh, kept so that a deleted connector comes back with its anchors
    connector_mesh: bpy.props.PointerProperty(type=bpy.types.Mesh)
    result: bpy.props.PointerProperty(
        name="Result", type=bpy.types.Object,
        description="The printable solid of the last build (the build replaces its mesh)")
    last_build_ms: bpy.props.FloatProperty(name="Last Build (ms)", default=0.0)
    last_report: bpy.props.StringProperty(default="")
    last_error: bpy.props.StringProperty(default="")
    #: JSON {object, element, indices} of the last failed build, for Select Problem
    last_problem: bpy.props.StringProperty(default="")
    #: ``fingerprint`` of what the result was built from, to tell a stale one
    built_from: bpy.props.StringProperty(default="")
    printing: bpy.props.PointerProperty(type=PrintSettings, name="Print",
                                        description="Pose, scale, printer and print checks")


def settings(collection):
    return collection.manifold_sculpture


def is_sculpture(collection):
    return collection is not None and settings(collection).is_sculpture


def of_object(obj):
    """The sculpture an object belongs to, if any."""
    if obj is None:
        return None
    return next((c for c in obj.users_collection if is_sculpture(c)), None)


def new(name="Sculpture", parent=None):
    """A new sculpture collection with an empty connector; settings start
    from the add-on preferences when available."""
    coll = bpy.data.collections.new(name)
    (parent or bpy.context.scene.collection).children.link(coll)
    s = settings(coll)
    s.is_sculpture = True
    scale = units.scene_mm_per_unit(bpy.context.scene)
    if scale is not None:
        s.mm_per_unit = scale
    prefs = preferences()
    if prefs is not None:
        s.levels = prefs.subdivision_levels
        s.thickness_mm = prefs.thickness_mm
        s.live = prefs.live_rebuild
    ensure_connector(coll)
    return coll


def ensure_connector(collection):
    """The sculpture's connector, made again (from its kept mesh, anchors and
    all) if it was deleted, and linked into the sculpture if it was taken out.
    Returns (connector, what was done or "")."""
    s = settings(collection)
    conn = s.connector
    if connector_of(collection) is not None:
        return conn, ""
    if conn is None:
        name = f"{collection.name} Connector"
        mesh = s.connector_mesh or bpy.data.meshes.new(name)
        conn = bpy.data.objects.new(name, mesh)
        conn[CONNECTOR_PROPERTY] = True
        done = f"made {conn.name} again" + (" with its anchors" if len(mesh.vertices) else "")
    else:
        done = f"put {conn.name} back into {collection.name}"
    collection.objects.link(conn)
    s.connector, s.connector_mesh = conn, conn.data
    return conn, done


def preferences():
    """The add-on's preferences, or None where it is not enabled (a bare import)."""
    addon = bpy.context.preferences.addons.get(names.PACKAGE)
    return addon.preferences if addon is not None else None


def _member(collection, obj):
    """``obj`` if it is in the sculpture: one the artist deleted lives on unlinked
    while a setting points at it, and counts as gone."""
    return obj if obj is not None and obj.name in collection.all_objects else None


def connector_of(collection):
    """The sculpture's connector, or None if there is none (any more)."""
    return _member(collection, settings(collection).connector)


def result_of(collection):
    """The sculpture's result object, or None if there is none (any more)."""
    return _member(collection, settings(collection).result)


def connector_in_edit_mode(collection):
    """Whether the sculpture's connector is in Edit Mode, where its mesh data
    lags behind what the artist sees: nothing reads it then."""
    conn = connector_of(collection)
    return conn is not None and conn.mode == "EDIT"


def feature_objects(collection):
    return [o for o in collection.all_objects if features.kind_of(o) is not None]


def ensure_uids(objects):
    """Give every feature a stable id (anchors use it; names can change).
    A copied feature carries its original's id: the copy gets a new one."""
    seen = set()
    for obj in sorted(objects, key=lambda o: o.name):
        uid = obj.get(UID_PROPERTY, 0)
        if not uid or uid in seen:
            uid = random.randrange(1, 2 ** 31 - 1)
            while uid in seen:
                uid = random.randrange(1, 2 ** 31 - 1)
            obj[UID_PROPERTY] = uid
        seen.add(uid)


def _attribute(mesh, name, dtype, fill):
    attr = mesh.attributes.get(name)
    out = np.full(len(mesh.vertices), fill, dtype=dtype)
    if attr is not None and attr.domain == "POINT":
        attr.data.foreach_get("value", out)
    return out


def read_anchors(mesh):
    return Anchors(_attribute(mesh, ANCHOR_FEATURE, np.int32, 0).astype(np.int64),
                   _attribute(mesh, ANCHOR_PORT, np.int32, 0).astype(np.int64),
                   _attribute(mesh, ANCHOR_FRACTION, np.float32, 0.0).astype(np.float64))


def write_anchors(mesh, vertices, feature_uid, port, fraction):
    """Anchor connector ``vertices`` (indices) to a feature's port."""
    for name, kind, values in ((ANCHOR_FEATURE, "INT", feature_uid), (ANCHOR_PORT, "INT", port),
                               (ANCHOR_FRACTION, "FLOAT", fraction)):
        attr = mesh.attributes.get(name) or mesh.attributes.new(name, kind, "POINT")
        data = np.empty(len(mesh.vertices), dtype=np.int32 if kind == "INT" else np.float32)
        attr.data.foreach_get("value", data)
        data[np.asarray(vertices, dtype=np.int64)] = values
        attr.data.foreach_set("value", data)
    mesh.update()


def connector_sheet(collection):
    """The connector's mesh in world space and its anchors, or None for no
    connector (or one without vertices)."""
    connector = connector_of(collection)
    if connector is None or not len(connector.data.vertices):
        return None
    return to_polymesh(connector.data, connector.matrix_world), read_anchors(connector.data)


def parts_of(collection, depsgraph, sheet=False):
    """(features, connector, anchors): the sculpture's parts in world space,
    each feature a ``Part`` paired with its object; the connector and its
    anchors are None when it has no vertices. ``sheet`` as ``gather``'s."""
    feats = feature_objects(collection)
    ensure_uids(feats)
    parts = []
    for obj in feats:
        fm = evaluated_feature(obj, depsgraph)
        parts.append((obj, Part(obj.name, fm.mesh, obj[UID_PROPERTY], fm.port, fm.port_index)))
    conn, anchors = None, None
    sheet = connector_sheet(collection) if sheet is False else sheet
    if sheet is not None and sheet[0].n_vertices:
        name = getattr(connector_of(collection), "name", f"{collection.name} Connector")
        conn, anchors = Part(name, sheet[0]), sheet[1]
    return parts, conn, anchors


def gather(collection, depsgraph, weld=None, sheet=False, gaps=False):
    """The sculpture's parts as one control mesh (``assembly.Assembly``);
    ``weld`` overrides the sculpture's Merge Coinciding Borders, ``sheet``
    (world-space PolyMesh, Anchors) stands in for the connector's (None: no
    connector), to preview a change of it; ``gaps``: see ``combine``."""
    s = settings(collection)
    parts, conn, anchors = parts_of(collection, depsgraph, sheet)
    return combine([p for _, p in parts], conn, anchors, group(s.symmetry, s.symmetry_order),
                   weld_features=s.weld_features if weld is None else weld, gaps=gaps)


def _digest(h, poly):
    for array in (poly.vertices, poly.corner_verts, poly.face_offsets):
        h.update(np.ascontiguousarray(array).tobytes())


def connector_digest(obj):
    """A digest of what a build reads of the connector: placement, mesh, anchors
    (nothing of one without vertices). Not for a connector in Edit Mode, whose
    mesh data lags behind its edit data."""
    if obj is None or obj.type != "MESH" or not len(obj.data.vertices):
        return None
    h = hashlib.blake2b(np.array(obj.matrix_world, dtype=np.float64).tobytes())
    _digest(h, to_polymesh(obj.data))
    anchors = read_anchors(obj.data)
    for array in (anchors.feature, anchors.port, anchors.fraction):
        h.update(np.ascontiguousarray(array).tobytes())
    return h.digest()


def fingerprint(collection, depsgraph=None):
    """A digest of everything a build of the sculpture reads: its settings, its
    features' evaluated geometry in world space, its connector."""
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    s = settings(collection)
    h = hashlib.blake2b(repr([getattr(s, name) for name in BUILD_SETTINGS]).encode())
    for obj in sorted(feature_objects(collection), key=lambda o: o.name):
        h.update(obj.name.encode())
        _digest(h, evaluated_feature(obj, depsgraph).mesh)
    h.update(connector_digest(connector_of(collection)) or b"")
    return h.hexdigest()


@dataclass
class Outcome:
    report: dict
    seconds: float
    #: of a build that deferred its slow checks: the core's build, with the
    #: checks still to run (``pending``), for ``finish_checks``
    deferred: Build | None = None
    #: where its checks' messages point (``check_wording``), for ``finish_checks``
    wording: ObjectWording | None = None


def build(collection, depsgraph=None, progress=None, max_faces=None, min_wall=MIN_WALL,
          memory=None, levels=None, defer_checks=False):
    """Build the sculpture into its result object; raises ``BuildError``, also
    for a solid of more than ``max_faces`` faces (before building it).
    ``min_wall`` and ``memory`` are the core's (``core.pipeline.build``).
    ``levels`` under the sculpture's makes a draft (live rebuild's Live
    Levels), which export refuses. With ``defer_checks`` the result and its
    quick checks are written at once, marked pending: the caller runs the
    slow checks of ``Outcome.deferred`` and writes them with ``finish_checks``."""
    start = time.perf_counter()
    s = settings(collection)
    levels = s.levels if levels is None else min(levels, s.levels)
    if connector_in_edit_mode(collection):
        _fail(s, BuildError(f"{s.connector.name} is in Edit Mode: leave it (Tab) to build "
                            f"{collection.name}", s.connector.name))
    depsgraph = depsgraph or bpy.context.evaluated_depsgraph_get()
    for obj in feature_objects(collection):
        found = features.errors(obj)
        if found:
            _fail(s, BuildError("; ".join(found), obj.name))
    try:
        assembly = gather(collection, depsgraph)
    except AnchorError as err:
        _fail(s, BuildError(str(err), err.object, "vertex", err.indices.tolist()))
    if not assembly.mesh.n_faces:
        _fail(s, BuildError(f"{collection.name} has nothing to build: add features first"))
    faces = int(2 * budget.surface_faces(assembly.mesh, levels))  # both sides of the wall
    if max_faces is not None and faces > max_faces:
        _fail(s, BuildError(f"{collection.name} would have about {faces:,} faces, more than "
                            f"live rebuild makes ({max_faces:,}, an add-on preference): "
                            f"press Build, or lower its levels"))
    say = ObjectWording(assembly, s.mm_per_unit)  # problems on the artist's objects
    try:
        result = core_build(assembly.mesh, levels, s.thickness_mm / s.mm_per_unit,
                            even=s.even, keep_corners=s.keep_corners, min_wall=min_wall,
                            memory=memory, plan=plan_of(collection), defer_checks=defer_checks,
                            progress=progress, say=say)
    except MeshError as err:
        _fail(s, _locate(err, assembly))
    report = result.as_dict()
    # a feature that builds but is not what the artist sees (a rim held back
    # from its curve): said, not fatal
    report["warnings"] = [w for obj in feature_objects(collection)
                          for w in features.problems(obj)]
    report["levels"], report["draft"] = levels, levels < s.levels
    if assembly.connector_positions is not None:
        _move_connector(s.connector, assembly.connector_positions)
    report["border_lengths"] = labels.border_lengths(result.surface.he,
                                                     result.surface.positions).tolist()
    _write_result(collection, result, assembly)
    problem = say.problem()
    seconds = time.perf_counter() - start
    s.last_build_ms = 1e3 * seconds
    s.last_report = json.dumps(report)
    s.last_error = ""
    s.last_problem = json.dumps(problem) if problem else ""
    s.built_from = fingerprint(collection, depsgraph)
    for fn in on_built:
        fn(collection)
    if result.pending is None:
        return Outcome(report, seconds)
    return Outcome(report, seconds, result, say)


def finish_checks(collection, outcome, verdict):
    """Write the slow checks' ``verdict`` (``core.checks.Verdict``) into the
    report of the deferred build ``outcome``, the sculpture's result."""
    s = settings(collection)
    result = outcome.deferred
    result.report = finish(result.report, verdict)
    outcome.report["solid"].update(result.report.as_dict())
    s.last_report = json.dumps(outcome.report)
    if not s.last_error:  # a later failed build's problem stays the one to select
        problem = outcome.wording.problem()
        s.last_problem = json.dumps(problem) if problem else ""


class ExportError(Exception):
    pass


def printable_mesh(collection):
    """The sculpture's result in millimetres: mesh coordinates × mm per unit. The
    result object's own transform is left out, since the wall thickness was set
    in those coordinates."""
    s = settings(collection)
    obj = result_of(collection)
    if obj is None or obj.type != "MESH" or not len(obj.data.polygons):
        raise ExportError(f"{collection.name} has no printable result yet: build it first")
    mesh = to_polymesh(obj.data)
    return PolyMesh(mesh.vertices * s.mm_per_unit, mesh.corner_verts, mesh.face_offsets)


def export_refusals(collection, depsgraph=None):
    """Why the sculpture's result is not the truth to print, in sentences naming
    the sculpture and what to do; empty when it is current and passed its checks."""
    s = settings(collection)
    if result_of(collection) is None or not s.last_report:
        return []  # printable_mesh says: build it first
    if s.last_error:
        return [f"The last build of {collection.name} failed ({s.last_error}); the result "
                f"is from an earlier build: fix the problem and build again"]
    out = []
    if s.built_from != fingerprint(collection, depsgraph):
        out.append(f"{collection.name} changed since its result was built: build it again")
    report = json.loads(s.last_report)
    if report.get("draft"):
        out.append(f"The result of {collection.name} is a live draft at level "
                   f"{report['levels']} of {s.levels}: press Build for the full levels")
    solid = report.get("solid", {})
    if solid.get("pending"):
        out.append(f"The print checks of {collection.name} are still running: wait for them")
    elif not solid.get("valid"):
        out.append(f"The result of {collection.name} failed its print checks: "
                   + "; ".join(solid.get("problems", [])))
    return out


def _fail(s, error):
    s.last_error = str(error)
    s.last_problem = json.dumps({"object": error.object_name, "element": error.element,
                                 "indices": [int(i) for i in error.indices]})
    raise error


def select_elements(obj, element, indices):
    """Select exactly the given vertices or faces of a mesh object (object mode);
    a feature's generated geometry cannot be selected, so only the object is."""
    if features.kind_of(obj) is not None or obj.type != "MESH":
        return
    mesh = obj.data
    # No edge selected is no edge selection layer. Writing edge "select" through
    # foreach_set crashes Blender 5.0.1 on meshes whose layer it typed INT32_2D.
    edges = mesh.attributes.get(".select_edge")
    if edges is not None:
        mesh.attributes.remove(edges)
    for items in (mesh.vertices, mesh.polygons):
        items.foreach_set("select", np.zeros(len(items), dtype=bool))
    items = mesh.polygons if element == "face" else mesh.vertices
    flags = np.zeros(len(items), dtype=bool)
    flags[[i for i in indices if i < len(items)]] = True
    items.foreach_set("select", flags)
    mesh.update()


def _locate(err, assembly):
    """A core error about the combined mesh, restated on the artist's objects."""
    indices = np.atleast_1d(err.indices)
    if err.element == "face":
        flat = indices.ravel()
        where = assembly.describe_faces(flat[:6])
        part = assembly.face_origin[flat, 0]
        local = assembly.face_origin[flat, 1]
    else:
        if err.element == "edge":
            indices = indices.reshape(-1, 2)
        flat = indices.ravel()
        where = assembly.describe_vertices(flat[:6])
        part = assembly.vertex_origin[flat, 0]
        local = assembly.vertex_origin[flat, 1]
    first = int(part[0]) if len(part) else None
    name = assembly.parts[first].name if first is not None else None
    mine = local[part == first] if first is not None else local[:0]
    # an error about the whole mesh (its size, the memory it needs) names no element;
    # one that does is said at the objects' elements, not the combined mesh's indices
    said = f"{err.what or err} — at {', '.join(where)}" if where else str(err)
    return BuildError(f"{type(err).__name__.replace('Error', '')}: {said}",
                      name, "face" if err.element == "face" else "vertex", mine.tolist())


def _move_connector(connector, positions_world):
    """The rubber sheet: anchored connector vertices go where their feature
    vertices are now, free ones where the sheet stretched them to."""
    # only vertices that moved: the round trip to local space must not nudge
    # the others (nor touch a connector nothing moved, such as Make Printable's)
    moved = (positions_world != to_polymesh(connector.data, connector.matrix_world).vertices)
    if not moved.any():
        return
    to_local = np.array(connector.matrix_world.inverted(), dtype=np.float64)
    local = positions_world @ to_local[:3, :3].T + to_local[:3, 3]
    co = np.empty(local.size, np.float32)
    connector.data.vertices.foreach_get("co", co)
    co = np.where(moved.any(axis=1)[:, None], local, co.reshape(-1, 3))
    connector.data.vertices.foreach_set("co", co.astype(np.float32).ravel())
    connector.data.update()


def _write_result(collection, result, assembly):
    """The solid into the result object, with its labels (``display.label``)
    and colours in the sculpture's display mode."""
    s = settings(collection)
    mesh = result.solid.mesh
    if s.result is not None and result_of(collection) is None:
        collection.objects.link(s.result)  # deleted by the artist: back in view
    obj = s.result
    if obj is not None and obj.name in bpy.data.objects and obj.data.users == 1 \
            and same_faces(obj.data, mesh):
        # a live rebuild after a move: the faces are the ones already there
        write_positions(obj.data, mesh)
    else:
        _new_result_mesh(collection, write_polymesh(mesh, f"{collection.name} Result"))
    if display.label(s.result.data, result, display.kind_codes(assembly),
                     display.preferred_faces(connector_of(collection), assembly)):
        # a plain result leaves the artist's shading alone
        display.paint(s.result, s.display, shading=s.display != "PLAIN")


def _new_result_mesh(collection, data):
    s = settings(collection)
    obj = s.result
    if obj is None or obj.name not in bpy.data.objects:
        obj = bpy.data.objects.new(f"{collection.name} Result", data)
        obj[RESULT_PROPERTY] = True
        collection.objects.link(obj)
        s.result = obj
    else:
        old = obj.data
        obj.data = data
        if old.users == 0:
            bpy.data.meshes.remove(old)


classes = (PrintSettings, SculptureSettings)


def register():
    bpy.types.Collection.manifold_sculpture = bpy.props.PointerProperty(type=SculptureSettings)


def unregister():
    forget_plans()
    del bpy.types.Collection.manifold_sculpture
