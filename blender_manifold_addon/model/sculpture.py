"""Sculptures in a Blender file: a collection holding features, one connecting
mesh and a result object, with the build settings on the collection.

What a sculpture *is* lives here (its settings, its members, the connector's anchors);
building it is ``services.build``.
"""

import functools
import random

import bpy
import numpy as np

from .. import names
from ..assembly.combine import Anchors
from ..assembly.symmetry import GROUPS
from ..bl import units
from ..bl.mesh import to_polymesh
from ..names import ANCHOR_FEATURE, ANCHOR_FRACTION, ANCHOR_PORT, SCULPTURE_SETTINGS, UID_PROPERTY
from ..core.reports import BuildReport, Problem
from . import features
from .print_settings import PrintSettings
from .settings import SETTINGS



#: the enum's stored numbers: a .blend keeps the number, so the first eight
#: (the modes of old files) keep theirs and new modes only ever go at the end
SYMMETRY_NUMBERS = ("NONE", "CYCLIC", "MIRROR", "DIHEDRAL", "CYCLIC_MIRROR", "TETRAHEDRAL",
                    "OCTAHEDRAL", "ICOSAHEDRAL", "INVERSION", "CYCLIC_HORIZONTAL",
                    "ROTOREFLECTION", "DIHEDRAL_HORIZONTAL", "DIHEDRAL_DIAGONAL",
                    "TETRAHEDRAL_FULL", "PYRITOHEDRAL", "OCTAHEDRAL_FULL", "ICOSAHEDRAL_FULL")
#: (identifier, Schönflies name, description, number), in the panel's order
SYMMETRY_ITEMS = [(k, name, f"{name}: {words}", SYMMETRY_NUMBERS.index(k))
                  for k, (name, words) in GROUPS.items()]


def setting_property(name, **overrides):
    """The bpy property of build setting ``name`` (``settings.SETTINGS``), worded and bounded
    alike wherever it is set: the sculpture, Make Printable, the preferences."""
    spec = SETTINGS[name]
    kw = {"name": spec.label, "description": spec.description, "default": spec.default}
    kw.update((k, v) for k, v in (("min", spec.min), ("max", spec.max), ("soft_max", spec.soft_max))
              if v is not None)
    kw.update(overrides)
    default = kw["default"]
    if isinstance(default, bool):
        return bpy.props.BoolProperty(**kw)
    if isinstance(default, int):
        return bpy.props.IntProperty(**kw)
    if isinstance(default, float):
        return bpy.props.FloatProperty(**kw)
    return bpy.props.EnumProperty(items=SYMMETRY_ITEMS, **kw)


class SculptureSettings(bpy.types.PropertyGroup):
    is_sculpture: bpy.props.BoolProperty(default=False)
    levels: setting_property("levels")
    thickness_mm: setting_property("thickness_mm")
    mm_per_unit: setting_property("mm_per_unit")
    even: setting_property("even")
    keep_corners: setting_property("keep_corners")
    symmetry: setting_property("symmetry")
    symmetry_order: setting_property("symmetry_order")
    weld_features: setting_property("weld_features")
    # set through the Display operator, which paints: an update callback here
    # made the bpy module of Blender 4.2 crash at exit
    display: bpy.props.EnumProperty(
        name="Display", items=names.DISPLAY_MODES,
        description="What the result's colours show of its topology")
    live: bpy.props.BoolProperty(name="Live Rebuild", default=False,
                                 description="Rebuild when a feature or the connector changes")
    live_levels: bpy.props.IntProperty(
        name="Live Levels", default=names.LIVE_LEVELS, min=0, soft_max=5, max=names.MAX_LEVELS,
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
    return getattr(collection, SCULPTURE_SETTINGS)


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


@functools.lru_cache(maxsize=8)
def _report(text):
    return BuildReport.from_json(text)


def report_of(collection):
    """The sculpture's last build report (``core.reports.BuildReport``), or None before a
    build; parsed once per report (panels redraw often)."""
    return _report(settings(collection).last_report)


def problem_of(collection):
    """Where the sculpture's last build found its problem (``core.reports.Problem``), or None."""
    return Problem.from_json(settings(collection).last_problem)


def is_connector(obj):
    """Whether ``obj`` is the connecting mesh of its sculpture: the one New Sculpture made,
    or the artist's own mesh that Make Printable took in. The connector tools, the seam and
    live rebuild go by this alone."""
    coll = of_object(obj)
    return coll is not None and settings(coll).connector == obj


def missing_connector(collection):
    """The name of the sculpture's connector if the artist deleted it while it held faces
    (its mesh is kept, so Build can make it again), else None."""
    s = settings(collection)
    if connector_of(collection) is not None:
        return None
    mesh = s.connector_mesh
    if mesh is None or not len(mesh.polygons):
        return None
    return s.connector.name if s.connector is not None else f"{collection.name} Connector"


def has_parts(collection):
    """Whether the sculpture has anything to build: features, or connecting faces (a sculpture
    Make Printable made has no features; its connector is the whole surface)."""
    conn = connector_of(collection)
    return bool(feature_objects(collection)) or (conn is not None and len(conn.data.polygons) > 0)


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


classes = (PrintSettings, SculptureSettings)


def register():
    setattr(bpy.types.Collection, SCULPTURE_SETTINGS, bpy.props.PointerProperty(type=SculptureSettings))


def unregister():
    delattr(bpy.types.Collection, SCULPTURE_SETTINGS)
